//! The reference path: eq. (8) integrated by DOP853 (ode_solvers) at
//! rtol = atol = 1e-12.
//!
//! DOP853 is restarted at every sample time and at every two-step switch,
//! which lies on the step grid ([`models::Schedule`]).
//! ode_solvers' dense output reports on a grid built by repeated addition
//! from the start, which cannot land exactly on an arbitrary switch or final
//! time; restarting gives exact output times and puts every discontinuity of
//! the control on an integration boundary. It caps the step at the sample
//! interval, which can only make the reference more accurate.
//!
//! Time is carried as an eighth state variable and the right-hand side never
//! reads the solver's own time argument: ode_solvers 0.6.2's DOP853 has the
//! node c₁₂ = 0 instead of 1 (ode-solvers PR #42, open), which evaluates the
//! twelfth stage at the step's start and silently corrupts any
//! time-dependent system. Measured here: the `sine` run was off by 6e-7 in x
//! at t = 20 s against RK4 at dt = 1e-3 (itself converged to 1e-13), and the
//! full-coordinate check stopped with a spurious `StiffnessDetected`. An
//! autonomous system is immune, since the nodes only enter through time.

use models::{Engine, EngineError, Scenario, Schedule, Simulation, State};
use nalgebra::SVector;
use ode_solvers::dop853::Dop853;
use ode_solvers::System;

use crate::reduced::{pack, unpack, Reduced, ReducedSystem};

/// Tolerances of the reference path.
pub const REFERENCE_TOLERANCE: f64 = 1e-12;

/// `--engine analytic-adaptive`: DOP853 on eq. (8), independent of dt except
/// for the output times.
#[derive(Debug, Clone, Copy)]
pub struct AdaptiveEngine {
    pub rtol: f64,
    pub atol: f64,
}

impl Default for AdaptiveEngine {
    fn default() -> Self {
        AdaptiveEngine {
            rtol: REFERENCE_TOLERANCE,
            atol: REFERENCE_TOLERANCE,
        }
    }
}

impl AdaptiveEngine {
    /// The reference's name.
    pub const NAME: &'static str = "analytic-adaptive";
}

impl Engine for AdaptiveEngine {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError> {
        let params = scenario.params;
        Ok(Box::new(AdaptiveSimulation {
            system: ReducedSystem::new(params, scenario.schedule().law_at(0)),
            schedule: scenario.schedule(),
            tolerances: *self,
            dt: scenario.dt,
            steps_done: 0,
            t: 0.0,
            y: pack(&params, &scenario.initial.state(&params)),
        }))
    }
}

struct AdaptiveSimulation {
    system: ReducedSystem,
    schedule: Schedule,
    tolerances: AdaptiveEngine,
    dt: f64,
    steps_done: u64,
    t: f64,
    y: Reduced,
}

/// [x, y, θ, φ, α, J_LT, J_RW, t]: the reduced state with time appended,
/// so that the system DOP853 sees is autonomous (see the module notes).
type Autonomous = SVector<f64, 8>;

/// Borrows the system for one DOP853 run.
struct Rhs<'a>(&'a ReducedSystem);

impl System<f64, Autonomous> for Rhs<'_> {
    fn system(&self, _solver_time: f64, z: &Autonomous, dz: &mut Autonomous) {
        let y: Reduced = z.fixed_rows::<7>(0).into_owned();
        let dy = self.0.derivative(z[7], &y);
        dz.fixed_rows_mut::<7>(0).copy_from(&dy);
        dz[7] = 1.0;
    }
}

impl AdaptiveSimulation {
    /// Integrates from the current step to step `end`, which must not lie
    /// beyond the next switch, under the law of the current step.
    fn integrate_to(&mut self, end: u64) -> Result<(), EngineError> {
        let t_end = end as f64 * self.dt;
        self.system.law = self.schedule.law_at(self.steps_done);
        let mut solver = Dop853::new(
            Rhs(&self.system),
            self.t,
            t_end,
            0.0,
            self.y.push(self.t),
            self.tolerances.rtol,
            self.tolerances.atol,
        );
        solver.set_output(ode_solvers::dop_shared::OutputType::Sparse);
        solver.integrate().map_err(|e| EngineError::Failed {
            engine: "analytic-adaptive".to_string(),
            reason: self.runaway(t_end, &e.to_string()),
        })?;
        let z = solver
            .y_out()
            .last()
            .expect("DOP853 outputs its final state");
        self.y = z.fixed_rows::<7>(0).into_owned();
        self.t = t_end;
        self.steps_done = end;
        Ok(())
    }
}

impl AdaptiveSimulation {
    /// What the landfish did where DOP853 could not go on to `t_end`: the
    /// state at the last time reached, in the model's terms, then the
    /// integrator's own reason.
    fn runaway(&self, t_end: f64, solver: &str) -> String {
        let state = unpack(&self.system.params, self.t, &self.y);
        format!(
            "the landfish runs away between t = {:.4} s and {t_end:.4} s: at {:.4} s |α| = {:.3e} rad/s, |θ̇| = {:.3e} rad/s, |J_LT| = {:.3e} kg·m/s, |J_RW| = {:.3e} kg·m²/s, and the reduced equations could not be integrated on at 1e-12 (DOP853: {solver})",
            self.t,
            self.t,
            state.alpha.abs(),
            state.theta_dot.abs(),
            self.y[5].abs(),
            self.y[6].abs(),
        )
    }
}

impl Simulation for AdaptiveSimulation {
    fn advance(&mut self, steps: u64) -> Result<(), EngineError> {
        if steps == 0 {
            return Ok(());
        }
        let end = self.steps_done + steps;
        while self.steps_done < end {
            // While a stage that ends when settled is in force, one step at
            // a time, each to the solver's tolerance, so that the heading is
            // checked at every grid time.
            if self.schedule.watching(self.steps_done) {
                let state = self.state();
                self.schedule
                    .observe(self.steps_done, state.theta, state.theta_dot);
                if self.schedule.watching(self.steps_done) {
                    self.integrate_to(self.steps_done + 1)?;
                    continue;
                }
            }
            let next = self
                .schedule
                .switch_steps()
                .find(|&s| s > self.steps_done && s < end)
                .unwrap_or(end);
            self.integrate_to(next)?;
        }
        Ok(())
    }

    fn state(&self) -> State {
        unpack(&self.system.params, self.t, &self.y)
    }

    fn switches(&self) -> Vec<models::Switch> {
        self.schedule.switches().to_vec()
    }

    fn hinge_torque(&self) -> Option<f64> {
        let state = self.state();
        Some(models::sample_torque(
            &self.system.params,
            &self.schedule,
            self.dt,
            &state,
        ))
    }
}
