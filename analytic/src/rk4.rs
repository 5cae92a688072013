//! Fixed-step classical RK4 at the scenario's dt: the analytic model in lock
//! step with the engines.
//!
//! Hand-written rather than ode_solvers' `Rk4`, which integrates a whole
//! interval and stores every step; the engine interface needs one step at a
//! time with no allocation. Each step takes the law its step index belongs
//! to ([`models::Schedule`]); a two-step switch lies on a step boundary, so
//! the discontinuous control never sits inside one RK4 step.

use models::{Accuracy, Engine, EngineError, Measured, Scenario, Schedule, Simulation, State};

use crate::reduced::{pack, unpack, Reduced, ReducedSystem};

/// RK4's accuracy at dt = 1e-3 against the DOP853 reference on the same
/// equations: measured 1.5e-14 (locked), 3.3e-14 (sine), 5.0e-14
/// (locked-c1-negative), fourth order (error ratio 16 per halving of dt).
/// The bound, 1e-9, is what the reference's own 1e-12 tolerance leaves room
/// for over a run's thousands of steps; RK4 itself sits five orders below.
pub const RK4_ACCURACY: Accuracy = Accuracy {
    stated_dt: Some(models::STATED_DT),
    measured_on_scenario: false,
    // Absolute: RK4's error is at rounding level (≤ 5e-14 open loop), not a
    // first-order engine's per-step defect.
    agreement_relative: None,
    agreement: Measured::new(
        1e-9,
        "RK4 at dt = 1e-3: ≤ 5e-14 measured on the open-loop built-ins",
    ),
    position: Some(Measured::new(1e-6, "RK4 at dt = 1e-3: ≤ 3e-11 measured")),
    slip_relative: None,
    // The engine reports the very torque the check computes, at its own
    // state: zero for the right parameters, whatever the scenario, so the
    // check is listed as not judged (a mutant's wrong parameters show in
    // the agreement at rounding level).
    torque: Some(Measured::new(
        1e-6,
        "the reduced model's own torque: 0 measured",
    )),
    own_torque: true,
    // What is left is the check's quadrature at the samples (Simpson's
    // rule, per segment between switches): measured ≤ 3.4e-5 on the
    // built-ins (two-step) and 8.3e-5 on random scenarios (the landfish
    // integration test `torque`) at 0.01 s samples.
    work_energy: Some(Measured::new(
        5e-4,
        "Simpson's rule at the samples: measured ≤ 8.3e-5",
    )),
    hinge_error: None,
    // At rounding level already: no step error to extrapolate away.
    convergence: None,
};

/// The analytic engine by name: RK4 on eq. (8) at the scenario's dt.
#[derive(Debug, Clone, Copy, Default)]
pub struct Rk4Engine;

impl Engine for Rk4Engine {
    fn name(&self) -> &'static str {
        "analytic"
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError> {
        Ok(Box::new(Rk4Simulation::new(scenario)))
    }
}

/// A running RK4 integration.
pub struct Rk4Simulation {
    system: ReducedSystem,
    schedule: Schedule,
    dt: f64,
    steps_done: u64,
    t: f64,
    y: Reduced,
}

impl Rk4Simulation {
    pub fn new(scenario: &Scenario) -> Self {
        let params = scenario.params;
        Rk4Simulation {
            system: ReducedSystem::new(params, scenario.schedule().law_at(0)),
            schedule: scenario.schedule(),
            dt: scenario.dt,
            steps_done: 0,
            t: 0.0,
            y: pack(&params, &scenario.initial.state(&params)),
        }
    }

    fn step(&mut self) {
        let t0 = self.t;
        // Times are i·dt, not accumulated sums, so long runs keep their grid.
        let t1 = (self.steps_done + 1) as f64 * self.dt;
        if self.schedule.watching(self.steps_done) {
            let state = self.state();
            self.schedule
                .observe(self.steps_done, state.theta, state.theta_dot);
        }
        self.system.law = self.schedule.law_at(self.steps_done);
        self.y = rk4_step(&self.system, t0, t1 - t0, &self.y);
        self.t = t1;
        self.steps_done += 1;
    }
}

impl Simulation for Rk4Simulation {
    fn advance(&mut self, steps: u64) -> Result<(), EngineError> {
        for _ in 0..steps {
            self.step();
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

/// One classical fourth-order Runge–Kutta step of size `h` from (t, y).
pub fn rk4_step(system: &ReducedSystem, t: f64, h: f64, y: &Reduced) -> Reduced {
    let k1 = system.derivative(t, y);
    let k2 = system.derivative(t + 0.5 * h, &(y + k1 * (0.5 * h)));
    let k3 = system.derivative(t + 0.5 * h, &(y + k2 * (0.5 * h)));
    let k4 = system.derivative(t + h, &(y + k3 * h));
    y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}
