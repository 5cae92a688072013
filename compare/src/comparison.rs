//! Runs one scenario on several engines and on the reference, and measures
//! each engine against the reference.

use models::{Engine, Scenario, Trajectory};
use rayon::prelude::*;
use serde::Serialize;

use crate::error::CliError;
use crate::gates::{self, GateResult, Kind, ReferenceFacts};
use crate::metrics::{self, EngineMetrics};
use crate::sensitivity;

/// How one engine's run of the scenario went.
#[derive(Debug, Clone, Serialize)]
pub struct EngineOutcome {
    pub engine: String,
    /// `None` when the run did not finish; `failure` says why.
    #[serde(flatten)]
    pub metrics: Option<EngineMetrics>,
    pub gates: Vec<GateResult>,
    /// Every gate passed, and the run finished.
    pub gates_passed: bool,
    pub failure: Option<String>,
    #[serde(skip)]
    pub trajectory: Option<Trajectory>,
}

/// One scenario on every engine asked for.
#[derive(Debug, Clone)]
pub struct ScenarioComparison {
    pub scenario: Scenario,
    pub reference: Trajectory,
    /// The closed loop's measured amplification of a change of θ0.
    pub amplification: Option<f64>,
    pub engines: Vec<EngineOutcome>,
}

impl ScenarioComparison {
    pub fn all_gates_passed(&self) -> bool {
        self.engines.iter().all(|e| e.gates_passed)
    }
}

/// Runs the reference, then every engine in parallel. A failed engine run
/// is recorded and the others go on; a failed reference is an error, since
/// nothing can be measured without it.
pub fn compare(
    scenario: &Scenario,
    engines: &[Box<dyn Engine>],
) -> Result<ScenarioComparison, CliError> {
    let reference = models::run(&analytic::AdaptiveEngine::default(), scenario)
        .map_err(|e| CliError::Run(format!("{}: the reference run failed: {e}", scenario.name)))?;
    let amplification = match Kind::of(scenario) {
        Kind::ClosedLoop => Some(sensitivity::amplification(scenario, &reference)?),
        Kind::OpenLoop => None,
    };
    let outcomes = engines
        .par_iter()
        .map(|engine| outcome(engine.as_ref(), scenario, &reference, amplification))
        .collect();
    Ok(ScenarioComparison {
        scenario: scenario.clone(),
        reference,
        amplification,
        engines: outcomes,
    })
}

fn outcome(
    engine: &dyn Engine,
    scenario: &Scenario,
    reference: &Trajectory,
    amplification: Option<f64>,
) -> EngineOutcome {
    let run = metrics::timed_run(engine, scenario);
    match run.result {
        Ok(trajectory) => {
            let m = metrics::measure(scenario, &trajectory, reference, run.wall_time);
            let gates = gates::evaluate(
                engine.name(),
                scenario,
                &m,
                amplification,
                &facts(scenario, reference),
            );
            EngineOutcome {
                engine: engine.name().to_string(),
                gates_passed: gates.iter().all(|g| g.passed),
                metrics: Some(m),
                gates,
                failure: None,
                trajectory: Some(trajectory),
            }
        }
        Err(e) => EngineOutcome {
            engine: engine.name().to_string(),
            metrics: None,
            gates: Vec::new(),
            gates_passed: false,
            failure: Some(e.to_string()),
            trajectory: None,
        },
    }
}

/// Whether the reference ends within the settling band of the final θ_d,
/// and the range its momenta and heading sweep.
fn facts(scenario: &Scenario, reference: &Trajectory) -> ReferenceFacts {
    let settles = crate::metrics::final_theta_d(&scenario.control)
        .is_some_and(|d| (reference.last().state.theta - d).abs() < crate::claims::HEADING_BAND);
    let range = |f: fn(&models::Sample) -> f64| {
        let (lo, hi) = reference
            .samples
            .iter()
            .map(f)
            .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
        hi - lo
    };
    let range = range(|s| s.momenta.j_lt)
        .max(range(|s| s.momenta.j_rw))
        .max(range(|s| s.state.theta));
    ReferenceFacts { settles, range }
}
