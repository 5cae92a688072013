//! A trajectory made elsewhere, judged like an engine: by what that engine
//! reaches on the same scenario, not by the figures it states from the
//! built-ins.
//!
//! A trajectory cannot be refined, so the model-error checks cannot be made
//! on it; what it can still be held to is an engine's accuracy at this dt.
//! The limits are the engine's own figures on this scenario at twice the
//! step: a trajectory judged like rapier must come at least as close to the
//! reference as rapier does with a step twice as long, one halving of
//! rapier's own refinement away from rapier at dt. Where a figure does not
//! grow with the step (a floor: rounding, the sample grid's quadrature of
//! ∫τα dt, MuJoCo's soft wheel), the engine at 2·dt is no worse than at dt
//! and a trajectory as good as the engine would sit on its limit; the limit
//! is then twice the engine's figure at dt, the figure a first-order error
//! reaches at 2·dt. So a program that reproduces the engine (or is as
//! accurate) passes, and one whose landfish differs by more than the
//! engine's error at 2·dt fails, on any scenario, with no constant measured
//! elsewhere.

use models::{Accuracy, Measured};

use crate::comparison::{Context, EngineOutcome, EngineUnderTest, Settings};
use crate::error::CompareError;
use crate::extrapolation;
use crate::gates::Quantity;
use crate::store::Storage;

/// The basis every limit of a trajectory judged like an engine carries.
const BASIS: &str = "what the engine it is judged like reaches on this scenario at twice the step (at least twice its figure at dt)";

/// The accuracy a trajectory of the scenario of `context` is judged by
/// when it is judged like `engine`: the engine's run at dt (`at_dt`, its
/// outcome in a comparison already made, or judged here in `context`) and
/// at 2·dt (no refinement), each accuracy check's limit the larger of its
/// value at 2·dt and twice its value at dt, in the units of a run at dt.
pub fn accuracy(
    engine: &EngineUnderTest,
    context: &Context,
    at_dt: Option<&EngineOutcome>,
    storage: Storage,
) -> Result<Accuracy, CompareError> {
    let scenario = &context.scenario;
    let twice = scenario.dt * 2.0;
    let engine_name = || engine.engine.name().to_string();
    let at_twice = extrapolation::at(scenario, twice).map_err(|e| CompareError::LikeStep {
        engine: engine_name(),
        dt: twice,
        why: e.to_string(),
    })?;
    // The figures are the engine's at dt and at 2·dt themselves: a run
    // that fails at either step is not judged at a quarter of it.
    let settings = Settings {
        refine: false,
        storage,
        confirm: false,
        ..Settings::default()
    };
    let judged_here;
    let at_dt = match at_dt {
        Some(outcome) => outcome,
        None => {
            judged_here = context.judge(engine, &settings)?;
            &judged_here
        }
    };
    let at_2dt = Context::new(&at_twice, storage)?.judge(engine, &settings)?;
    let failed = |dt: f64, why: String| CompareError::LikeRun {
        engine: engine_name(),
        dt,
        why,
    };
    let at_dt = Figures::of(at_dt, 1.0).map_err(|why| failed(scenario.dt, why))?;
    let at_2dt = Figures::of(&at_2dt, 2.0).map_err(|why| failed(twice, why))?;
    Ok(derived(&engine.accuracy, &at_dt, &at_2dt))
}

/// An engine's accuracy figures from one run, in the units of a run at the
/// scenario's dt.
struct Figures<'a> {
    outcome: &'a EngineOutcome,
    /// The run's step over the scenario's.
    step_ratio: f64,
    agreement: f64,
}

impl<'a> Figures<'a> {
    fn of(outcome: &'a EngineOutcome, step_ratio: f64) -> Result<Figures<'a>, String> {
        if let Some(why) = &outcome.failure {
            return Err(format!("the run failed: {why}"));
        }
        if let Some(f) = &outcome.failed_at_dt {
            return Err(format!("the run failed: {}", f.failure));
        }
        let metrics = outcome
            .metrics
            .as_ref()
            .ok_or_else(|| "the run has no metrics".to_string())?;
        let agreement = metrics.max_abs_error.momentum_heading();
        if !agreement.is_finite() {
            return Err(format!("its agreement is {agreement}"));
        }
        Ok(Figures {
            outcome,
            step_ratio,
            agreement,
        })
    }

    /// The value of the check on `q` the run made, if it made it. A figure
    /// in units of dt (an error per step) at k·dt is an error over k·dt;
    /// the same error in a run at dt reads k times the value.
    fn value(&self, q: Quantity) -> Option<f64> {
        self.outcome
            .gates
            .iter()
            .find(|g| g.quantity() == q && g.judged() && g.value().is_finite())
            .map(|g| {
                if q.per_step() {
                    self.step_ratio * g.value()
                } else {
                    g.value()
                }
            })
    }
}

/// The larger of the figure at 2·dt and twice the figure at dt.
fn limit(at_dt: f64, at_2dt: f64) -> Measured {
    Measured::new(at_2dt.max(2.0 * at_dt), BASIS)
}

/// The limits read off the engine's runs at dt and 2·dt, for an engine
/// that states `stated`: a check it states and both runs made.
fn derived(stated: &Accuracy, at_dt: &Figures, at_2dt: &Figures) -> Accuracy {
    let check = |stated: Option<Measured>, q: Quantity| {
        stated.and(match (at_dt.value(q), at_2dt.value(q)) {
            (Some(a), Some(b)) => Some(limit(a, b)),
            _ => None,
        })
    };
    Accuracy {
        stated_dt: None,
        measured_on_scenario: true,
        agreement: limit(at_dt.agreement, at_2dt.agreement),
        agreement_relative: check(stated.agreement_relative, Quantity::MomentumHeadingRelative),
        position: check(stated.position, Quantity::PositionError),
        slip_relative: check(stated.slip_relative, Quantity::LateralSlipRelative),
        hinge_error: check(stated.hinge_error, Quantity::HingeError),
        torque: check(stated.torque, Quantity::TorqueError),
        // The trajectory's torque is its own, whatever the engine's is.
        own_torque: false,
        work_energy: check(stated.work_energy, Quantity::WorkEnergyResidual),
        convergence: stated.convergence,
    }
}
