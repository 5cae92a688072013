//! The reference path: eq. (8) integrated by DOP853 (ode_solvers) at
//! rtol = atol = 1e-12.
//!
//! DOP853 is restarted at every sample time and at every two-step switch.
//! ode_solvers' dense output reports on a grid built by repeated addition
//! from the start, which cannot land exactly on an arbitrary switch or final
//! time; restarting gives exact output times and puts every discontinuity of
//! the control on an integration boundary. It caps the step at the sample
//! interval, which can only make the reference more accurate.

use models::{Engine, EngineError, Scenario, Simulation, State};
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

impl Engine for AdaptiveEngine {
    fn name(&self) -> &'static str {
        "analytic-adaptive"
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation>, EngineError> {
        let params = scenario.params;
        Ok(Box::new(AdaptiveSimulation {
            system: ReducedSystem {
                params,
                control: scenario.control.clone(),
            },
            switches: scenario.control.switch_times(),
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
    switches: Vec<f64>,
    tolerances: AdaptiveEngine,
    dt: f64,
    steps_done: u64,
    t: f64,
    y: Reduced,
}

/// Borrows the system so that each restart does not clone the controller.
struct Rhs<'a>(&'a ReducedSystem);

impl System<f64, SVector<f64, 7>> for Rhs<'_> {
    fn system(&self, t: f64, y: &SVector<f64, 7>, dy: &mut SVector<f64, 7>) {
        *dy = self.0.derivative(t, y);
    }
}

impl AdaptiveSimulation {
    fn integrate_to(&mut self, t_end: f64) -> Result<(), EngineError> {
        let mut solver = Dop853::new(
            Rhs(&self.system),
            self.t,
            t_end,
            0.0,
            self.y,
            self.tolerances.rtol,
            self.tolerances.atol,
        );
        solver.set_output(ode_solvers::dop_shared::OutputType::Sparse);
        solver.integrate().map_err(|e| EngineError::Failed {
            engine: "analytic-adaptive".to_string(),
            reason: format!("DOP853 stopped between t = {} s and {t_end} s: {e}", self.t),
        })?;
        self.y = *solver
            .y_out()
            .last()
            .expect("DOP853 outputs its final state");
        self.t = t_end;
        Ok(())
    }
}

impl Simulation for AdaptiveSimulation {
    fn advance(&mut self, steps: u64) -> Result<(), EngineError> {
        if steps == 0 {
            return Ok(());
        }
        self.steps_done += steps;
        let t_end = self.steps_done as f64 * self.dt;
        let inner: Vec<f64> = self
            .switches
            .iter()
            .copied()
            .filter(|&s| s > self.t && s < t_end)
            .collect();
        for switch in inner {
            self.integrate_to(switch)?;
        }
        self.integrate_to(t_end)
    }

    fn state(&self) -> State {
        unpack(&self.system.params, self.t, &self.y)
    }
}
