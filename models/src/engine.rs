//! The interface every engine implements, and the one sampling loop that
//! drives any of them, so that the CLI, `compare` and the benches treat the
//! analytic, rapier and MuJoCo models alike.
//!
//! An engine turns a [`Scenario`] into a running [`Simulation`]; the driver
//! [`run`] advances it from sample to sample and reads its state back in the
//! common frame of [`State`]. Controllers are evaluated by each engine on its
//! own state (closed loop), never on another engine's.

use crate::error::readable;
use crate::params::Params;
use crate::sample::Sample;
use crate::scenario::Scenario;
use crate::schedule::Switch;
use crate::state::State;

/// The floor of the largest |lateral slip| (m/s) a run may show before it
/// is stopped as diverged: the wheel's constraint has then failed, not
/// just drifted. The limit is the larger of this and the tail's own speed
/// |v| at the sample: a wheel that slides sideways faster than it rolls is
/// no longer a no-slip wheel, whatever the scenario's speeds (a fast gait
/// of the random family reaches 19 m/s, where a first-order engine's slip
/// is tenths of a m/s). The worst slip measured on the built-ins is 1e-3
/// m/s at dt = 1e-3 (MuJoCo, heading-k5) and 0.05 m/s at dt = 0.05
/// (rapier-impulse, heading-k10), where it grows with dt; 0.5 m/s is ten
/// times that and as fast as the built-ins' landfish goes (0.3–1 m/s).
pub const SLIP_LIMIT: f64 = 0.5;
/// Largest |hinge tracking error| (rad) before a run is stopped as diverged:
/// about 30°, where the head is no longer where the controller put it. The
/// worst measured is 9.4e-3 rad (rapier-impulse, heading-k10, dt = 0.05).
pub const HINGE_LIMIT: f64 = 0.5;

/// An engine that can run scenarios.
pub trait Engine: Send + Sync {
    /// The name users select it by (`--engine NAME`).
    fn name(&self) -> &str;
    /// Builds the engine's model of the scenario at its initial state.
    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError>;
    /// The parameters the engine's model of `scenario` is built with, through
    /// which its samples' momenta, slip and energy are computed: the
    /// scenario's own, unless the engine deliberately runs others (a mutant
    /// engine of the comparison).
    fn model_params(&self, scenario: &Scenario) -> Params {
        scenario.params
    }
}

/// One run in progress.
pub trait Simulation {
    /// Advances by `steps` engine steps of the scenario's dt.
    fn advance(&mut self, steps: u64) -> Result<(), EngineError>;
    /// The current state in the common frame (see [`crate::state`]).
    fn state(&self) -> State;
    /// The hinge torque τ (N·m) the engine applied to the head (positive
    /// counter-clockwise; see [`crate::torque`]) over its last step, or at
    /// the current instant for engines that solve the equations of motion
    /// continuously. `None` where there is none to report yet: an engine
    /// that applies torque per step has applied none at t = 0.
    fn hinge_torque(&self) -> Option<f64>;
    /// The two-step switches the run has taken so far: fixed ones, and
    /// where a stage ends when settled, the step at which this engine's own
    /// heading settled ([`crate::schedule`]).
    fn switches(&self) -> Vec<Switch>;
    /// Hinge tracking error φ_engine − φ_commanded (rad): how far the engine's
    /// hinge is from the angle the controller asked for. Zero for engines that
    /// impose φ exactly.
    fn hinge_error(&self) -> f64 {
        0.0
    }
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    /// The engine's state turned non-finite, or a monitored quantity passed
    /// its limit ([`SLIP_LIMIT`], [`HINGE_LIMIT`]).
    #[error("{engine}: diverged at t = {t} s: {quantity} = {}", readable(*value))]
    Diverged {
        engine: String,
        t: f64,
        quantity: String,
        value: f64,
    },
    /// The engine could not build or step its model.
    #[error("{engine}: {reason}")]
    Failed { engine: String, reason: String },
}

/// A finished run: one sample per sample time, from t = 0 to the duration.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub engine: String,
    pub scenario: String,
    pub samples: Vec<Sample>,
    /// The two-step switches the run took (none for other controls).
    pub switches: Vec<Switch>,
}

impl Trajectory {
    pub fn last(&self) -> &Sample {
        self.samples
            .last()
            .expect("a trajectory has its t = 0 sample")
    }
}

/// Runs `scenario` on `engine`, sampling every `scenario.sample` seconds and
/// at the final time.
pub fn run(engine: &dyn Engine, scenario: &Scenario) -> Result<Trajectory, EngineError> {
    run_until(engine, scenario, |_| Ok::<(), EngineError>(()))
}

/// [`run`], asking `go_on` after each sample whether to continue: an error
/// from it stops the run and is returned (a caller's interrupt).
pub fn run_until<E: From<EngineError>>(
    engine: &dyn Engine,
    scenario: &Scenario,
    mut go_on: impl FnMut(&Sample) -> Result<(), E>,
) -> Result<Trajectory, E> {
    let mut samples = Vec::with_capacity(scenario.sample_count());
    let switches = run_each(engine, scenario, |s| {
        samples.push(*s);
        go_on(s)
    })?;
    Ok(Trajectory {
        engine: engine.name().to_string(),
        scenario: scenario.name.clone(),
        samples,
        switches,
    })
}

/// Runs `scenario` on `engine` and hands each sample to `each` as it is
/// taken, holding none: memory does not grow with the run's length. The
/// first error, the engine's or `each`'s, stops the run. Returns the
/// switches the run took.
pub fn run_each<E: From<EngineError>>(
    engine: &dyn Engine,
    scenario: &Scenario,
    mut each: impl FnMut(&Sample) -> Result<(), E>,
) -> Result<Vec<Switch>, E> {
    let mut sim = engine.start(scenario)?;
    let params = engine.model_params(scenario);
    let mut done = 0;
    for step in scenario.sample_step_iter() {
        sim.advance(step - done)?;
        done = step;
        each(&observe(engine.name(), &params, sim.as_ref())?)?;
    }
    Ok(sim.switches())
}

fn observe(engine: &str, params: &Params, sim: &dyn Simulation) -> Result<Sample, EngineError> {
    let state = sim.state();
    let sample = Sample {
        state,
        momenta: params.momenta(&state),
        lateral_slip: state.lateral_slip(params),
        kinetic_energy: state.kinetic_energy(params),
        tau: sim.hinge_torque(),
        hinge_error: sim.hinge_error(),
    };
    check_limits(engine, &sample)?;
    Ok(sample)
}

/// Stops a run whose state is non-finite or whose slip or hinge error
/// passed its limit, naming the engine, the time and the quantity.
pub fn check_limits(engine: &str, sample: &Sample) -> Result<(), EngineError> {
    let diverged = |quantity: String, value: f64| EngineError::Diverged {
        engine: engine.to_string(),
        t: sample.state.t,
        quantity,
        value,
    };
    if let Some((name, value)) = sample.state.first_non_finite() {
        return Err(diverged(name.to_string(), value));
    }
    if let Some(tau) = sample.tau.filter(|tau| !tau.is_finite()) {
        return Err(diverged("tau".to_string(), tau));
    }
    let speed = sample.state.x_dot.hypot(sample.state.y_dot);
    let slip_limit = SLIP_LIMIT.max(speed);
    let limited = [
        (
            "hinge_error",
            sample.hinge_error,
            HINGE_LIMIT,
            format!("limit {HINGE_LIMIT} rad"),
        ),
        (
            "lateral_slip",
            sample.lateral_slip,
            slip_limit,
            if speed > SLIP_LIMIT {
                format!("limit the tail's speed {} m/s", readable(speed))
            } else {
                format!("limit {SLIP_LIMIT} m/s")
            },
        ),
    ];
    for (name, value, limit, what) in limited {
        // NaN is caught too: it is not finite.
        if !value.is_finite() || value.abs() > limit {
            return Err(diverged(format!("{name} ({what})"), value));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::momentum::Momenta;
    use crate::state::State;

    fn sample(slip: f64, hinge: f64) -> Sample {
        Sample {
            state: State {
                t: 2.5,
                ..State::default()
            },
            momenta: Momenta::default(),
            lateral_slip: slip,
            kinetic_energy: 0.0,
            tau: None,
            hinge_error: hinge,
        }
    }

    #[test]
    fn limits_stop_a_run_and_name_the_quantity() {
        assert!(check_limits("e", &sample(0.49, -0.49)).is_ok());
        let e = check_limits("e", &sample(-0.6, 0.0))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "e: diverged at t = 2.5 s: lateral_slip (limit 0.5 m/s) = -0.6"
        );
        // Faster than 0.5 m/s, the tail's speed is the limit.
        let mut fast = sample(-0.6, 0.0);
        (fast.state.x_dot, fast.state.y_dot) = (3.0, 4.0);
        assert!(check_limits("e", &fast).is_ok());
        fast.lateral_slip = -5.5;
        let e = check_limits("e", &fast).unwrap_err().to_string();
        assert_eq!(
            e,
            "e: diverged at t = 2.5 s: lateral_slip (limit the tail's speed 5 m/s) = -5.5"
        );
        let e = check_limits("e", &sample(0.0, f64::NAN))
            .unwrap_err()
            .to_string();
        assert!(e.contains("hinge_error") && e.contains("NaN"), "{e}");
        let mut s = sample(0.0, 0.0);
        s.state.theta = f64::INFINITY;
        let e = check_limits("e", &s).unwrap_err().to_string();
        assert_eq!(e, "e: diverged at t = 2.5 s: theta = inf");
        s.state.theta = 0.0;
        s.lateral_slip = -3e300;
        let e = check_limits("e", &s).unwrap_err().to_string();
        assert!(e.ends_with("lateral_slip (limit 0.5 m/s) = -3e300"), "{e}");
    }
}
