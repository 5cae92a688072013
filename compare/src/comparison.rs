//! One scenario on several engines and on the reference, each engine
//! measured against the reference and judged by its gates.

use models::{Accuracy, Engine, Sample, Scenario, Trajectory};
use rayon::prelude::*;
use serde::Serialize;

use crate::amplification::amplification;
use crate::bands::HEADING_BAND;
use crate::error::CompareError;
use crate::gates::{self, GateResult, Kind, ReferenceFacts};
use crate::metrics::{self, EngineMetrics};
use crate::reference;
use crate::shadow::{self, Shadow};

/// An engine to be measured, with the accuracy it states of itself.
pub struct EngineUnderTest {
    pub engine: Box<dyn Engine>,
    pub accuracy: Accuracy,
}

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
    /// Every shadow window, for plots; the summary is in the metrics.
    #[serde(skip)]
    pub shadow: Option<Shadow>,
}

/// How a comparison is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Shadow window length (s); a whole number of the scenario's samples.
    pub window: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            window: crate::shadow::DEFAULT_WINDOW,
        }
    }
}

/// One scenario on every engine asked for.
#[derive(Debug, Clone)]
pub struct Comparison {
    pub scenario: Scenario,
    pub reference: Trajectory,
    /// The closed loop's measured amplification of a change of θ0.
    pub amplification: Option<f64>,
    pub engines: Vec<EngineOutcome>,
}

impl Comparison {
    pub fn all_gates_passed(&self) -> bool {
        self.engines.iter().all(|e| e.gates_passed)
    }
}

/// Runs the reference, then every engine in parallel. A failed engine run
/// is recorded and the others go on; a failed reference is an error, since
/// nothing can be measured without it.
pub fn run(
    scenario: &Scenario,
    engines: &[EngineUnderTest],
    settings: &Settings,
) -> Result<Comparison, CompareError> {
    let reference = reference::run(scenario)?;
    let amplification = match Kind::of(scenario) {
        Kind::ClosedLoop => Some(amplification(scenario, &reference)?),
        Kind::OpenLoop => None,
    };
    let facts = facts(scenario, &reference);
    let outcomes = engines
        .par_iter()
        .map(|e| outcome(e, scenario, &reference, amplification, &facts, settings))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Comparison {
        scenario: scenario.clone(),
        reference,
        amplification,
        engines: outcomes,
    })
}

fn outcome(
    under_test: &EngineUnderTest,
    scenario: &Scenario,
    reference: &Trajectory,
    amplification: Option<f64>,
    facts: &ReferenceFacts,
    settings: &Settings,
) -> Result<EngineOutcome, CompareError> {
    let engine = under_test.engine.as_ref();
    let run = metrics::timed_run(engine, scenario);
    Ok(match run.result {
        Ok(trajectory) => {
            let mut m = metrics::measure(scenario, &trajectory, reference, run.wall_time);
            let shadow = shadow::shadow(scenario, &trajectory, settings.window)?;
            m.shadow = Some((&shadow).into());
            let gates = gates::evaluate(&under_test.accuracy, scenario, &m, amplification, facts);
            EngineOutcome {
                engine: engine.name().to_string(),
                gates_passed: gates.iter().all(|g| g.passed),
                metrics: Some(m),
                gates,
                failure: None,
                trajectory: Some(trajectory),
                shadow: Some(shadow),
            }
        }
        Err(e) => EngineOutcome {
            engine: engine.name().to_string(),
            metrics: None,
            gates: Vec::new(),
            gates_passed: false,
            failure: Some(e.to_string()),
            trajectory: None,
            shadow: None,
        },
    })
}

/// Whether the reference ends within the settling band of the final θ_d,
/// and the range its momenta and heading sweep.
pub fn facts(scenario: &Scenario, reference: &Trajectory) -> ReferenceFacts {
    let settles = scenario
        .control
        .final_theta_d()
        .is_some_and(|d| (reference.last().state.theta - d).abs() < HEADING_BAND);
    let range = |f: fn(&Sample) -> f64| {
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
