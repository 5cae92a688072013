//! One scenario on several engines and on the reference, each engine
//! measured against the reference and judged by its gates.

use std::time::Duration;

use models::{Accuracy, Engine, Recorded, Sample, Scenario, Trajectory};
use rayon::prelude::*;
use serde::Serialize;

use crate::amplification::amplification;
use crate::borrowed::{self, LevelRuns};
use crate::error::CompareError;
use crate::extrapolation::{self, Levels, Scalar};
use crate::gates::{
    self, Evidence, GateResult, Kind, OutcomeConvergence, Policy, ReferenceFacts, Refinement,
};
use crate::metrics::{self, EngineMetrics, Outcome};
use crate::reference;
use crate::restarted::Restarted;
use crate::scales::{motion_rate, path_length, variation};
use crate::shadow::{self, Shadow};
use crate::store::{Kept, Storage};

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
    /// The runs at dt/2 and dt/4: model error apart from step error.
    #[serde(rename = "model_error")]
    pub refinement: Option<Refinement>,
    pub gates: Vec<GateResult>,
    pub failure: Option<String>,
    /// Where the run at the scenario's dt, or one of its refinement's runs,
    /// failed and the engine was judged at a quarter of the step instead:
    /// the metrics, refinement and gates are then that run's.
    pub failed_at_dt: Option<FailedAtDt>,
    /// The run, where it was kept in memory ([`Storage`]).
    #[serde(skip)]
    pub trajectory: Option<Trajectory>,
    /// Every shadow window, for plots; the summary is in the metrics.
    #[serde(skip)]
    pub shadow: Option<Shadow>,
    /// The runs at dt/2 and dt/4 where the comparison keeps its runs in
    /// memory ([`Storage::Memory`], as the report does), for a convergence
    /// study to take instead of making them again; otherwise empty, so that
    /// a comparison's memory stays that of the runs it is measuring.
    #[serde(skip)]
    pub finer: Vec<FinerRun>,
    /// The runs the refinement was made from, for a mutant of the engine
    /// to borrow ([`crate::borrowed`]); `None` where none was made or the
    /// refinement was itself borrowed.
    #[serde(skip)]
    pub levels: Option<LevelRuns>,
}

/// One of an engine's runs at a finer step than the scenario's.
#[derive(Debug, Clone)]
pub struct FinerRun {
    /// The scenario at that step.
    pub scenario: Scenario,
    pub trajectory: Trajectory,
    pub wall_time: Duration,
}

/// A run that failed at the scenario's step and ran at a quarter of it. A
/// step too coarse for a loop that spins up (the wheel's velocity
/// constraint outrun, a window that diverges) is the engine's accuracy at
/// that step, not its landfish: the finer run says which landfish it is,
/// and the failure stays in the outcome, its line and its JSON. Under
/// [`Policy::hold_accuracy`] the run at dt must finish, and no finer run
/// is made.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailedAtDt {
    /// The scenario's step (s).
    pub dt: f64,
    /// The step the engine was judged at instead (s).
    pub judged_at: f64,
    /// What the run at dt did.
    pub failure: String,
}

/// Which steps a refinement runs beside the scenario's dt.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Steps {
    /// In open loop as [`Steps::Halving`]; in closed loop dt, dt/2 and dt/4
    /// over windows restarted at the reference's state
    /// ([`crate::restarted`]), which a loop's amplification cannot part:
    /// seven runs' cost on top of the run at dt.
    #[default]
    Windows,
    /// dt/2 and dt/4 over the whole run: six runs' cost on top of the run
    /// at dt.
    Halving,
    /// In open loop, two coarser multiples of dt on the sample grid
    /// ([`Levels::coarse`]: 5·dt and 2·dt on the built-ins' grid), 0.7 of a
    /// run; in closed loop, and where they are not in the asymptotic range,
    /// a run fails or the grid has none, dt/2 and dt/4, and the refinement
    /// says why.
    Coarse,
}

/// How a comparison is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Shadow window length (s); a whole number of the scenario's samples.
    pub window: f64,
    /// Also run each engine that states its convergence at two more steps,
    /// for the model-error gates.
    pub refine: bool,
    /// Which runs ([`Steps`]): dt/2 and dt/4 (7× the engine's run time),
    /// in closed loop by default over restarted windows (8×), or coarser
    /// steps where they serve.
    pub steps: Steps,
    /// Where the runs are kept while they are measured.
    pub storage: Storage,
    /// Which checks decide the verdict beyond the correctness checks.
    pub policy: Policy,
    /// Judge the engine again at a quarter of the step where the only
    /// checks that fail are ones a step error alone can fail
    /// ([`gates::unconfirmed`]), or the run fails ([`FailedAtDt`]); off for
    /// the confirming run itself.
    pub confirm: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            window: crate::shadow::DEFAULT_WINDOW,
            refine: true,
            steps: Steps::Windows,
            storage: Storage::Auto,
            policy: Policy::default(),
            confirm: true,
        }
    }
}

/// One scenario on every engine asked for.
#[derive(Debug, Clone)]
pub struct Comparison {
    pub scenario: Scenario,
    pub reference: Kept,
    /// The closed loop's measured amplification of a change of θ0.
    pub amplification: Option<f64>,
    pub engines: Vec<EngineOutcome>,
}

/// What every engine of one scenario is measured against: the reference
/// run, the closed loop's amplification and what the gates need of the
/// reference; made once, used for any number of engines.
#[derive(Debug, Clone)]
pub struct Context {
    pub scenario: Scenario,
    pub reference: Kept,
    pub amplification: Option<f64>,
    pub facts: ReferenceFacts,
}

impl Context {
    /// Runs the reference (and, in closed loop, its perturbed twin), kept
    /// as `storage` says. A failed reference is an error, since nothing can
    /// be measured without it.
    pub fn new(scenario: &Scenario, storage: Storage) -> Result<Context, CompareError> {
        let reference = reference::record(scenario, storage)?;
        let amplification = match Kind::of(scenario) {
            Kind::ClosedLoop => Some(amplification(scenario, &reference)?),
            Kind::OpenLoop => None,
        };
        let facts = facts(scenario, &reference);
        reference.check()?;
        Ok(Context {
            scenario: scenario.clone(),
            reference,
            amplification,
            facts,
        })
    }

    /// One engine's run, measured and judged. A failed engine run is
    /// recorded in the outcome.
    pub fn judge(
        &self,
        under_test: &EngineUnderTest,
        settings: &Settings,
    ) -> Result<EngineOutcome, CompareError> {
        self.judge_unless(under_test, settings, &|_| false)
    }

    /// [`Context::judge`], where the gates judged on the run at dt alone
    /// settle the outcome when `settled` says so of them: then the
    /// refinement's runs (six or seven times the run's cost) are not made, and the
    /// outcome has no refinement and none of its gates. For a search that
    /// needs only whether some gate fails.
    pub fn judge_unless(
        &self,
        under_test: &EngineUnderTest,
        settings: &Settings,
        settled: &dyn Fn(&[GateResult]) -> bool,
    ) -> Result<EngineOutcome, CompareError> {
        self.outcome(under_test, settings, settled, None)
    }

    /// A mutant of the engine whose outcome is `unmutated`, judged like
    /// [`Context::judge_unless`] but first on the unmutated engine's
    /// refinement ([`crate::borrowed`]), where it has one: one run of the
    /// mutant (two in closed loop over restarted windows) instead of a
    /// refinement's seven or eight. A mutant that fails there is caught;
    /// one that passes is judged on its own runs, so that only a failure
    /// is ever taken from borrowed runs.
    pub fn judge_mutant(
        &self,
        mutant: &EngineUnderTest,
        unmutated: &EngineOutcome,
        settings: &Settings,
        settled: &dyn Fn(&[GateResult]) -> bool,
    ) -> Result<EngineOutcome, CompareError> {
        self.outcome(mutant, settings, settled, unmutated.levels.as_ref())
    }

    fn outcome(
        &self,
        under_test: &EngineUnderTest,
        settings: &Settings,
        settled: &dyn Fn(&[GateResult]) -> bool,
        borrow: Option<&LevelRuns>,
    ) -> Result<EngineOutcome, CompareError> {
        outcome(
            under_test,
            &self.scenario,
            &self.reference,
            self.amplification,
            &self.facts,
            settings,
            settled,
            borrow,
        )
    }
}

impl Context {
    /// The context a finished comparison was made in, without running the
    /// reference again.
    pub fn from_comparison(c: &Comparison) -> Context {
        Context {
            scenario: c.scenario.clone(),
            reference: c.reference.clone(),
            amplification: c.amplification,
            facts: facts(&c.scenario, &c.reference),
        }
    }

    /// A trajectory made elsewhere (a user's own simulator), named `name`,
    /// measured and judged like an engine's run by the gates of
    /// `accuracy`, binding as `policy` says. It cannot be rerun at dt/2 and
    /// dt/4, so the model-error and outcome gates are not judged; it was
    /// not timed, so its wall time and steps per second are zero.
    pub fn judge_trajectory(
        &self,
        name: &str,
        trajectory: Trajectory,
        accuracy: &Accuracy,
        settings: &Settings,
        policy: Policy,
    ) -> Result<EngineOutcome, CompareError> {
        let mut m = metrics::measure(&self.scenario, &trajectory, &self.reference, Duration::ZERO);
        m.steps_per_second = 0.0;
        let shadow = shadow::shadow(&self.scenario, &trajectory, settings.window)?;
        m.shadow = Some((&shadow).into());
        self.reference.check()?;
        Ok(judged(
            name,
            accuracy,
            &self.scenario,
            Judged {
                trajectory: Some(trajectory),
                metrics: m,
                shadow,
                refinement: None,
            },
            self.amplification,
            &self.facts,
            policy,
        ))
    }
}

/// Runs the reference, then every engine in parallel. A failed engine run
/// is recorded and the others go on; a failed reference is an error.
pub fn run(
    scenario: &Scenario,
    engines: &[EngineUnderTest],
    settings: &Settings,
) -> Result<Comparison, CompareError> {
    let context = Context::new(scenario, settings.storage)?;
    let outcomes = engines
        .par_iter()
        .map(|e| context.judge(e, settings))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Comparison {
        scenario: context.scenario,
        reference: context.reference,
        amplification: context.amplification,
        engines: outcomes,
    })
}

/// `borrow`: the unmutated engine's runs, for a mutant to be judged on
/// first ([`Context::judge_mutant`]).
#[allow(clippy::too_many_arguments)]
fn outcome(
    under_test: &EngineUnderTest,
    scenario: &Scenario,
    reference: &Kept,
    amplification: Option<f64>,
    facts: &ReferenceFacts,
    settings: &Settings,
    settled: &dyn Fn(&[GateResult]) -> bool,
    borrow: Option<&LevelRuns>,
) -> Result<EngineOutcome, CompareError> {
    let engine = under_test.engine.as_ref();
    let run = metrics::timed_run(engine, scenario, settings.storage)?;
    let trajectory = match run.result {
        Ok(trajectory) => trajectory,
        Err(e) => return at_a_quarter(under_test, scenario, settings, e.to_string()),
    };
    let mut m = metrics::measure(scenario, &trajectory, reference, run.wall_time);
    let shadow = shadow::shadow(scenario, &trajectory, settings.window)?;
    m.shadow = Some((&shadow).into());
    // The gates on the run at dt, with or without a refinement: what the
    // settling, the borrowed catch and the confirmation each look at.
    let gates_with = |refinement: Option<&Refinement>| {
        let evidence = Evidence {
            metrics: &m,
            amplification,
            reference: facts,
            refinement,
        };
        gates::evaluate(&under_test.accuracy, scenario, &evidence, settings.policy)
    };
    let at_dt_alone = || {
        let gates = gates_with(None);
        // A failure a step error alone can make is confirmed at a quarter
        // of the step, which needs the refinement: it settles nothing here.
        settled(&gates) && !(settings.confirm && gates::step_error_alone(&gates))
    };
    let refining = |order| Refining {
        engine,
        scenario,
        base: &trajectory,
        reference,
        base_shadow: &shadow,
        order,
        settings,
    };
    let caught = |refinement: &Refinement| {
        let gates = gates_with(Some(refinement));
        gates.iter().any(|g| g.binding() && g.exceeded())
            && !(settings.confirm && gates::step_error_alone(&gates))
    };
    let borrowed = match (settings.refine, under_test.accuracy.convergence, borrow) {
        (true, Some(c), Some(levels)) if !at_dt_alone() => {
            match borrow_refinement(&refining(c.order), levels, &shadow)? {
                Ok(r) => caught(&r).then_some(r),
                Err(e) => return at_a_quarter(under_test, scenario, settings, e.to_string()),
            }
        }
        _ => None,
    };
    let (mut refinement, finer, levels) = match (settings.refine, under_test.accuracy.convergence) {
        _ if borrowed.is_some() => (borrowed, Vec::new(), None),
        (true, Some(_)) if at_dt_alone() => (None, Vec::new(), None),
        (true, Some(c)) => match refine(&refining(c.order))? {
            Ok(r) => (Some(r.refinement), r.finer, Some(r.levels)),
            Err(e) => {
                let failure = format!("at a finer step: {e}");
                return at_a_quarter(under_test, scenario, settings, failure);
            }
        },
        _ => (None, Vec::new(), None),
    };
    if let Some(r) = refinement.as_mut() {
        let gates = gates_with(Some(r));
        if settings.confirm && gates::unconfirmed(&gates, r) {
            r.confirmation = Some(confirm(under_test, scenario, settings, &gates)?);
        }
    }
    trajectory.check()?;
    reference.check()?;
    let mut outcome = judged(
        engine.name(),
        &under_test.accuracy,
        scenario,
        Judged {
            trajectory: trajectory.into_trajectory(),
            metrics: m,
            shadow,
            refinement,
        },
        amplification,
        facts,
        settings.policy,
    );
    outcome.finer = finer;
    outcome.levels = levels;
    Ok(outcome)
}

/// The engine judged at a quarter of the scenario's step, against the
/// reference at that step, with the same settings but no confirmation of
/// its own; `Err` with why where it cannot be (the quarter step is not on
/// the sample grid, the reference cannot be integrated there).
fn quarter(
    under_test: &EngineUnderTest,
    scenario: &Scenario,
    settings: &Settings,
) -> Result<Result<EngineOutcome, String>, CompareError> {
    let mut finer = scenario.clone();
    finer.dt /= 4.0;
    if let Err(e) = finer.validate() {
        return Ok(Err(e.to_string()));
    }
    let context = match Context::new(&finer, settings.storage) {
        Ok(c) => c,
        Err(e @ CompareError::Reference { .. }) => return Ok(Err(e.to_string())),
        Err(e) => return Err(e),
    };
    let settings = Settings {
        confirm: false,
        ..*settings
    };
    context.judge(under_test, &settings).map(Ok)
}

/// The confirmation at a quarter of the step of checks a step error alone
/// can fail ([`gates::Confirmation`]), made a quarter further down where
/// they failed there again but fell like a step error
/// ([`gates::goes_further`]). `failed` are the checks at dt.
fn confirm(
    under_test: &EngineUnderTest,
    scenario: &Scenario,
    settings: &Settings,
    failed: &[GateResult],
) -> Result<gates::Confirmation, CompareError> {
    let mut above = scenario.clone();
    let mut failed_above = failed.to_vec();
    let mut coarser = None;
    loop {
        let dt = above.dt / 4.0;
        let c = match quarter(under_test, &above, settings)? {
            Ok(outcome) => gates::Confirmation {
                dt,
                gates: outcome.gates,
                run_failure: outcome.failure,
                not_made: None,
                coarser,
            },
            Err(why) => gates::Confirmation {
                dt,
                gates: Vec::new(),
                run_failure: None,
                not_made: Some(why),
                coarser,
            },
        };
        if !gates::goes_further(&failed_above, &c) {
            return Ok(c);
        }
        failed_above = c.gates.clone();
        above.dt = dt;
        coarser = Some(Box::new(c));
    }
}

/// A run that failed at dt (`failure`, or one of its refinement's runs),
/// judged at a quarter of the step where it runs there ([`FailedAtDt`]);
/// failed, saying so, where it fails there too or cannot be made.
fn at_a_quarter(
    under_test: &EngineUnderTest,
    scenario: &Scenario,
    settings: &Settings,
    failure: String,
) -> Result<EngineOutcome, CompareError> {
    let engine = under_test.engine.as_ref();
    if !settings.confirm || settings.policy.hold_accuracy {
        return Ok(failed(engine, failure));
    }
    let dt = scenario.dt / 4.0;
    Ok(match quarter(under_test, scenario, settings)? {
        // Its runs are at dt/4 and finer: none is offered as a run at dt
        // (to a convergence study, a plot, a mutant's borrowed refinement).
        Ok(outcome) if outcome.failure.is_none() => EngineOutcome {
            failed_at_dt: Some(FailedAtDt {
                dt: scenario.dt,
                judged_at: dt,
                failure,
            }),
            trajectory: None,
            shadow: None,
            finer: Vec::new(),
            levels: None,
            ..outcome
        },
        Ok(outcome) => failed(
            engine,
            format!(
                "{failure}; at dt/4 = {dt:.3e} s too: {}",
                outcome.failure.unwrap_or_default()
            ),
        ),
        Err(why) => failed(
            engine,
            format!("{failure}; not run at dt/4 = {dt:.3e} s: {why}"),
        ),
    })
}

/// A run measured, before its gates.
struct Judged {
    /// The run, where it is in memory.
    trajectory: Option<Trajectory>,
    metrics: EngineMetrics,
    shadow: Shadow,
    refinement: Option<Refinement>,
}

fn judged(
    name: &str,
    accuracy: &Accuracy,
    scenario: &Scenario,
    run: Judged,
    amplification: Option<f64>,
    facts: &ReferenceFacts,
    policy: Policy,
) -> EngineOutcome {
    let evidence = Evidence {
        metrics: &run.metrics,
        amplification,
        reference: facts,
        refinement: run.refinement.as_ref(),
    };
    let gates = gates::evaluate(accuracy, scenario, &evidence, policy);
    EngineOutcome {
        engine: name.to_string(),
        metrics: Some(run.metrics),
        refinement: run.refinement,
        gates,
        failure: None,
        failed_at_dt: None,
        trajectory: run.trajectory,
        shadow: Some(run.shadow),
        finer: Vec::new(),
        levels: None,
    }
}

fn failed(engine: &dyn Engine, failure: String) -> EngineOutcome {
    EngineOutcome {
        engine: engine.name().to_string(),
        metrics: None,
        refinement: None,
        gates: Vec::new(),
        failure: Some(failure),
        failed_at_dt: None,
        trajectory: None,
        shadow: None,
        finer: Vec::new(),
        levels: None,
    }
}

/// Runs the engine at the refinement's other two steps beside its run at
/// dt, for the model error of its trajectory and of its shadow windows:
/// dt/2 and dt/4, or, with [`Steps::Coarse`], two coarser steps on the
/// sample grid in open loop, falling back to dt/2 and dt/4 (and saying
/// why) in closed loop and where those are not in the asymptotic range,
/// fail, or do not exist. The halving
/// runs are returned too where they are in memory.
fn refine(run: &Refining) -> Result<Result<Refined, models::EngineError>, CompareError> {
    let (scenario, settings) = (run.scenario, run.settings);
    let at = |levels| refine_at(levels, run);
    let fallback = match settings.steps {
        Steps::Windows if Kind::of(scenario) == Kind::ClosedLoop => return refine_restarted(run),
        Steps::Windows | Steps::Halving => None,
        // Measured on the calibration set (docs/results.md, "Cheaper
        // refinement"): with coarser steps every open loop kept its verdict
        // and every mutant its detection, while correct engines disagreed on
        // closed-loop scenarios (heading and the settled two-step), where
        // the runs at 5·dt pass the asymptotic test yet extrapolate wrong.
        // (On validation seeds two open-loop verdicts changed too, which is
        // why this plan is not the default.)
        Steps::Coarse if Kind::of(scenario) == Kind::ClosedLoop => Some(
            "a closed loop: its runs at coarser steps extrapolate wrong while passing the asymptotic test (measured on the calibration set)".to_string(),
        ),
        Steps::Coarse => match Levels::coarse(scenario) {
            None => Some(format!(
                "the sample grid ({} steps a sample) has no two coarser steps on it",
                scenario.steps_per_sample()
            )),
            Some(levels) => match at(levels)? {
                Ok(r) if r.refinement.trajectory.asymptotic => {
                    return Ok(Ok(Refined {
                        finer: Vec::new(),
                        ..r
                    }))
                }
                Ok(r) => Some(format!(
                    "the runs at {} are not in the asymptotic range (ratio {:.2})",
                    levels.names(),
                    r.refinement.trajectory.ratio
                )),
                Err(e) => Some(format!("a run at {} failed: {e}", levels.names())),
            },
        },
    };
    Ok(at(Levels::HALVING)?.map(|mut r| {
        r.refinement.fallback = fallback;
        r
    }))
}

/// A refinement, the runs it was made from and, where they are whole runs
/// at dt/2 and dt/4 in memory, those for a convergence study.
struct Refined {
    refinement: Refinement,
    finer: Vec<FinerRun>,
    levels: LevelRuns,
}

/// An engine's run at dt, to be refined.
struct Refining<'a> {
    engine: &'a dyn Engine,
    scenario: &'a Scenario,
    base: &'a Kept,
    reference: &'a dyn Recorded,
    base_shadow: &'a Shadow,
    order: u32,
    settings: &'a Settings,
}

/// The refinement from runs at `levels`, dt's being the run's `base`.
fn refine_at(
    levels: Levels,
    run: &Refining,
) -> Result<Result<Refined, models::EngineError>, CompareError> {
    let Refining {
        engine,
        scenario,
        base,
        reference,
        base_shadow,
        order,
        settings,
    } = *run;
    let scenarios = levels.scenarios(scenario)?;
    // The two levels other than dt, in order.
    let others: Vec<usize> = (0..3).filter(|&i| levels.steps[i] != 1.0).collect();
    let (first, second) = (&scenarios[others[0]], &scenarios[others[1]]);
    let run = |s: &Scenario| metrics::timed_run(engine, s, settings.storage);
    // Side by side in memory; one after the other on disk, so that no more
    // runs are on disk at once than there are cores.
    let finest = if first.dt < second.dt { first } else { second };
    let (a_run, b_run) = if settings.storage.on_disk(finest) {
        (run(first), run(second))
    } else {
        rayon::join(|| run(first), || run(second))
    };
    let (a_run, b_run) = (a_run?, b_run?);
    let (a, b) = match (a_run.result, b_run.result) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return Ok(Err(e)),
    };
    let shadow_a = shadow::shadow(first, &a, settings.window)?;
    let shadow_b = shadow::shadow(second, &b, settings.window)?;
    // The runs and their shadows in the levels' order, coarse to fine.
    let mut runs: [&dyn Recorded; 3] = [base as &dyn Recorded; 3];
    let mut shadows: [&Shadow; 3] = [base_shadow; 3];
    runs[others[0]] = &a;
    runs[others[1]] = &b;
    shadows[others[0]] = &shadow_a;
    shadows[others[1]] = &shadow_b;
    let each =
        |run: &dyn Recorded| metrics::outcomes(scenario, run).map_or_else(Vec::new, |o| o.each());
    let r = each(reference);
    let per_level = runs.map(each);
    let outcomes = r
        .iter()
        .filter_map(|&(name, reference)| {
            let value = |list: &[(Outcome, f64)]| list.iter().find(|o| o.0 == name).map(|o| o.1);
            Some(OutcomeConvergence {
                name,
                reference,
                convergence: Scalar::new(
                    levels,
                    [
                        value(&per_level[0])?,
                        value(&per_level[1])?,
                        value(&per_level[2])?,
                    ],
                    order,
                ),
            })
        })
        .collect();
    let trajectory = extrapolation::model_error(levels, runs, reference, order);
    let refinement = Refinement {
        trajectory,
        shadow: Scalar::new(levels, shadows.map(|s| s.max), order),
        shadow_median: Scalar::new(levels, shadows.map(|s| s.median), order),
        outcomes,
        fallback: None,
        restarted_windows: None,
        borrowed: None,
        confirmation: None,
    };
    a.check()?;
    b.check()?;
    let finer = match (levels == Levels::HALVING, settings.storage, &a, &b) {
        (true, Storage::Memory, Kept::Memory(h), Kept::Memory(q)) => vec![
            FinerRun {
                scenario: scenarios[1].clone(),
                trajectory: h.clone(),
                wall_time: a_run.wall_time,
            },
            FinerRun {
                scenario: scenarios[2].clone(),
                trajectory: q.clone(),
                wall_time: b_run.wall_time,
            },
        ],
        _ => Vec::new(),
    };
    let mut made = [None, None, None];
    made[others[0]] = Some(a);
    made[others[1]] = Some(b);
    Ok(Ok(Refined {
        refinement,
        finer,
        levels: LevelRuns {
            levels,
            runs: made.map(|r| r.unwrap_or_else(|| base.clone())),
            restarted_windows: None,
        },
    }))
}

/// The refinement of a closed loop from the engine's runs at dt, dt/2 and
/// dt/4 over windows restarted at the reference's state
/// ([`crate::restarted`]): the trajectory's model error over them and their
/// windows' largest and median error, extrapolated. The restarted runs have
/// no outcome of a whole run, so none is refined.
fn refine_restarted(run: &Refining) -> Result<Result<Refined, models::EngineError>, CompareError> {
    let Refining {
        engine,
        scenario,
        reference,
        order,
        settings,
        ..
    } = *run;
    let restarted = Restarted::new(engine, scenario, reference, settings.window)?;
    let levels = Levels::HALVING;
    let scenarios = levels.scenarios(&restarted.replaying(scenario))?;
    let run = |s: &Scenario| metrics::timed_run(&restarted, s, settings.storage);
    // Side by side in memory; one after the other on disk, so that no more
    // runs are on disk at once than there are cores.
    let [a, b, c] = if settings.storage.on_disk(&scenarios[2]) {
        [run(&scenarios[0]), run(&scenarios[1]), run(&scenarios[2])]
    } else {
        let ((a, b), c) = rayon::join(
            || rayon::join(|| run(&scenarios[0]), || run(&scenarios[1])),
            || run(&scenarios[2]),
        );
        [a, b, c]
    };
    let runs = match (a?.result, b?.result, c?.result) {
        (Ok(a), Ok(b), Ok(c)) => [a, b, c],
        (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => {
            return Ok(Err(restarted_failure(e, settings.window)))
        }
    };
    let per_window = crate::shadow::samples_per_window(scenario, settings.window)?;
    let windows = runs
        .each_ref()
        .map(|r| window_errors(r, reference, per_window));
    let trajectory = extrapolation::model_error(
        levels,
        runs.each_ref().map(|r| r as &dyn Recorded),
        reference,
        order,
    );
    for r in &runs {
        r.check()?;
    }
    Ok(Ok(Refined {
        refinement: Refinement {
            trajectory,
            shadow: Scalar::new(levels, windows.each_ref().map(|w| w.0), order),
            shadow_median: Scalar::new(levels, windows.map(|w| w.1), order),
            outcomes: Vec::new(),
            fallback: None,
            restarted_windows: Some(settings.window),
            borrowed: None,
            confirmation: None,
        },
        finer: Vec::new(),
        levels: LevelRuns {
            levels,
            runs,
            restarted_windows: Some(settings.window),
        },
    }))
}

/// A mutant's refinement borrowed from the unmutated engine's runs
/// (`unmutated`, [`crate::borrowed`]): its trajectory's model error from
/// its own run at dt — whole, or over the same windows restarted at the
/// reference's state, the one run made here — and the unmutated runs' step
/// correction, the uncertainty widened by what borrowing leaves out. Its
/// largest and median window errors are the mutant's at dt, shown at every
/// level and not judged; no outcome is refined.
fn borrow_refinement(
    run: &Refining,
    unmutated: &LevelRuns,
    shadow_at_dt: &Shadow,
) -> Result<Result<Refinement, models::EngineError>, CompareError> {
    let Refining {
        engine,
        scenario,
        base,
        reference,
        order,
        settings,
        ..
    } = *run;
    let levels = unmutated.levels;
    let windows = unmutated.restarted_windows;
    let restarted_at_dt;
    let at_dt: &dyn Recorded = match windows {
        Some(w) => {
            let restarted = Restarted::new(engine, scenario, reference, w)?;
            let replaying = restarted.replaying(scenario);
            match metrics::timed_run(&restarted, &replaying, settings.storage)?.result {
                Ok(r) => restarted_at_dt = r,
                Err(e) => return Ok(Err(restarted_failure(e, w))),
            }
            &restarted_at_dt
        }
        None => base,
    };
    let (trajectory, borrowed) = borrowed::widened(unmutated, at_dt, reference, order);
    let at_dt_windows = match windows {
        Some(w) => {
            let per_window = crate::shadow::samples_per_window(scenario, w)?;
            window_errors(at_dt, reference, per_window)
        }
        None => (shadow_at_dt.max, shadow_at_dt.median),
    };
    Ok(Ok(Refinement {
        trajectory,
        shadow: Scalar::new(levels, [at_dt_windows.0; 3], order),
        shadow_median: Scalar::new(levels, [at_dt_windows.1; 3], order),
        outcomes: Vec::new(),
        fallback: None,
        restarted_windows: windows,
        borrowed: Some(borrowed),
        confirmation: None,
    }))
}

/// A restarted run's failure, saying that it was in a window started at
/// the reference's state: where the reference runs through states its own
/// run never reached.
fn restarted_failure(e: models::EngineError, window: f64) -> models::EngineError {
    let engine = match &e {
        models::EngineError::Failed { engine, .. }
        | models::EngineError::Diverged { engine, .. } => engine.clone(),
    };
    let said = e.to_string();
    let reason = said
        .strip_prefix(&format!("{engine}: "))
        .unwrap_or(&said)
        .to_string();
    models::EngineError::Failed {
        engine,
        reason: format!("{reason}, in a {window} s window restarted at the reference's state"),
    }
}

/// The largest and the median of the windows' errors (max |ΔJ_LT|,
/// |ΔJ_RW|, |Δθ| inside each window of `per_window` samples) of a run
/// restarted at the reference's state every window.
fn window_errors(run: &dyn Recorded, reference: &dyn Recorded, per_window: usize) -> (f64, f64) {
    let mut errors = Vec::new();
    for (i, (a, r)) in run.samples().zip(reference.samples()).enumerate().skip(1) {
        // Sample i ends window (i − 1) / per_window.
        let w = (i - 1) / per_window;
        if errors.len() <= w {
            errors.push(0.0f64);
        }
        errors[w] =
            errors[w].max(crate::difference::PerQuantity::between(&a, &r).momentum_heading());
    }
    let largest = errors.iter().copied().fold(0.0, f64::max);
    errors.sort_by(f64::total_cmp);
    (largest, crate::shadow::median(&errors))
}

/// Whether the reference ends settled on the final θ_d
/// ([`models::Settle::DEFAULT`]),
/// the range its momenta and heading sweep, how far and how fast it moves.
pub fn facts(scenario: &Scenario, reference: &dyn Recorded) -> ReferenceFacts {
    let settles = scenario
        .control
        .final_theta_d()
        .is_some_and(|d| models::Settle::DEFAULT.settled_at_end(reference.samples(), d));
    let range = |f: fn(&Sample) -> f64| {
        let (lo, hi) = reference
            .samples()
            .map(|s| f(&s))
            .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
        hi - lo
    };
    let ranges = [
        range(|s| s.momenta.j_lt),
        range(|s| s.momenta.j_rw),
        range(|s| s.state.theta),
    ];
    ReferenceFacts {
        settles,
        range: ranges.into_iter().fold(0.0, f64::max),
        ranges,
        variation: variation(reference),
        path_length: path_length(reference),
        motion_rate: reference
            .samples()
            .map(|s| motion_rate(&scenario.params, &s.state))
            .fold(0.0, f64::max),
    }
}
