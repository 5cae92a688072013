//! The calibration study: every engine judged at its defaults and as
//! mutants on scenarios of the paper's family drawn at random
//! ([`models::family`]), so that the verdicts' false-alarm and detection
//! rates are measured on scenarios nobody tuned them on.
//!
//! Per scenario ([`study`]): the reference (a reference that cannot
//! integrate the scenario is recorded with its reason and counted apart),
//! then each engine at its defaults, then, per size in [`SIZES`], one
//! mutant: an engine, a parameter and a sign drawn from the scenario's
//! seed and the size, so that every run of the study draws the same.
//! A mutant of a parameter the scenario does not depend on is recorded as
//! such and not judged ([`crate::power`]'s sensitivity test). A mutant's
//! evaluation stops at dt alone where a binding check fails there already,
//! as the power search's does.
//!
//! Where an engine at its defaults disagrees, the same comparison is made
//! again at a quarter of the step (or read from the comparison's own
//! confirmation, down to a sixteenth): a failed check whose value persists
//! there (falls by less than half) is a *finding* (the engine's landfish
//! differs from the paper's by what the check measured, as dt → 0); one
//! whose value falls like a step error is a *false alarm*.
//!
//! [`Summary`] pools the records: per engine the false-alarm rate with its
//! one-sided 95 % upper bound (Clopper–Pearson: zero in 300 bounds the rate
//! at 1.0 %), the findings, the inconclusive runs, the margins (the largest
//! value/limit of the binding checks judged) by quantile; per mutant size
//! the detection rate with its lower bound, pooled and per parameter.

use std::time::Instant;

use models::family::{Family, SeedSet};
use models::{Accuracy, Engine};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::comparison::{Context, EngineOutcome, EngineUnderTest, Settings, Steps};
use crate::error::CompareError;
use crate::gates::Quantity;
use crate::mutant::{Mutant, Param};
use crate::store::Storage;
use crate::verdict::Verdict;

/// The relative parameter errors of the mutants: 2 %, 1 % and 0.5 %.
pub const SIZES: [f64; 3] = [0.02, 0.01, 0.005];

/// An engine of the study: its name, how to build it, the accuracy it
/// states.
pub struct Subject<'a> {
    pub name: String,
    pub build: &'a (dyn Fn() -> Box<dyn Engine> + Sync),
    pub accuracy: Accuracy,
}

/// One scenario of the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub seed: u64,
    pub set: SeedSet,
    pub family: Family,
    pub scenario: String,
    /// Simulated seconds.
    pub duration: f64,
    /// Why the reference could not integrate the scenario, where it could
    /// not; then `engines` is empty.
    pub reference_failure: Option<String>,
    pub engines: Vec<EngineRecord>,
    /// The steps every comparison was refined with (records written before
    /// the choice existed were refined by halving, whatever the default is
    /// now).
    #[serde(default = "refined_by_halving")]
    pub steps: Steps,
    /// Wall time of the scenario's whole evaluation (s).
    pub wall_time: f64,
}

/// What a record written before the refinement was a choice was refined
/// with.
fn refined_by_halving() -> Steps {
    Steps::Halving
}

/// One engine on one scenario: at its defaults, then its mutants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EngineRecord {
    pub engine: String,
    pub verdict: Verdict,
    /// The largest value/limit of the binding checks judged, and which.
    pub margin: Option<f64>,
    pub closest: Option<Quantity>,
    /// The binding checks that failed.
    pub failed: Vec<Quantity>,
    /// Binding checks judged and not judged.
    pub judged: usize,
    pub not_judged: usize,
    /// Where the engine disagrees: whether a failed check's value persists
    /// at a finer step (a finding) or falls like a step error (a false
    /// alarm), by the study's persistence test.
    pub persists: Option<bool>,
    /// Why the run failed, where it did.
    pub failure: Option<String>,
    /// Where the run at dt failed and the engine was judged at a quarter
    /// of the step instead ([`crate::comparison::FailedAtDt`]): what the
    /// run at dt did (records written before the choice existed: none).
    #[serde(default)]
    pub failed_at_dt: Option<String>,
    /// Whether checks a step error alone can fail failed at dt and the
    /// engine was judged again at a quarter of the step
    /// ([`crate::gates::Refinement::confirmation`]): what the quarter step
    /// costs, and where (records written before it was kept: not).
    #[serde(default)]
    pub confirmed_at_a_quarter: bool,
    /// Whether that confirmation went down to a sixteenth of the step, the
    /// checks having failed at the quarter again but fallen there like a
    /// step error ([`crate::gates::goes_further`]); records written before
    /// it could: not.
    #[serde(default)]
    pub confirmed_at_a_sixteenth: bool,
    pub mutants: Vec<MutantRecord>,
}

impl EngineRecord {
    /// A disagreement whose value fell like a step error at a quarter of
    /// the step (a run that fails at dt and not at a quarter of it is
    /// judged there by the comparison itself, and is neither).
    pub fn false_alarm(&self) -> bool {
        self.persists == Some(false)
    }

    /// A disagreement whose value persisted at a finer step, or a
    /// run that failed there too: what the engine does, not its step.
    pub fn finding(&self) -> bool {
        self.persists == Some(true)
    }
}

/// One mutant of an engine on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MutantRecord {
    pub size: f64,
    pub param: String,
    /// +1 scaled up, −1 down.
    pub sign: f64,
    /// The scenario depends on the parameter; `false`: not judged.
    pub sensitive: bool,
    /// The mutant disagrees or its run fails; `None` where not judged.
    pub detected: Option<bool>,
    /// Its verdict, where judged.
    pub verdict: Option<Verdict>,
    pub caught_by: Option<Quantity>,
    /// Caught on the unmutated engine's refinement ([`crate::borrowed`]),
    /// at one run of the mutant (records written before it existed: not).
    #[serde(default)]
    pub borrowed: bool,
    /// Judged again at a quarter of the step, as an engine at its
    /// defaults is ([`EngineRecord::confirmed_at_a_quarter`]), and at a
    /// sixteenth ([`EngineRecord::confirmed_at_a_sixteenth`]).
    #[serde(default)]
    pub confirmed_at_a_quarter: bool,
    #[serde(default)]
    pub confirmed_at_a_sixteenth: bool,
}

/// What the study does per scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// Judge the mutants too (else only the engines at their defaults).
    pub mutants: bool,
    /// The steps every comparison of the study refines with.
    pub steps: Steps,
}

/// The scenario of `seed`, every subject at its defaults and, where
/// `plan` says, its mutants.
pub fn study(seed: u64, subjects: &[Subject], plan: Plan) -> Result<Record, CompareError> {
    let start = Instant::now();
    let scenario = models::family::draw(seed);
    let mut record = Record {
        seed,
        set: SeedSet::of(seed),
        family: Family::of_seed(seed),
        scenario: scenario.name.clone(),
        duration: scenario.duration,
        reference_failure: None,
        engines: Vec::new(),
        steps: plan.steps,
        wall_time: 0.0,
    };
    let context = match Context::new(&scenario, Storage::Auto) {
        Ok(c) => c,
        Err(e @ CompareError::Reference { .. }) => {
            record.reference_failure = Some(e.to_string());
            record.wall_time = start.elapsed().as_secs_f64();
            return Ok(record);
        }
        Err(e) => return Err(e),
    };
    let settings = Settings {
        steps: plan.steps,
        ..Settings::default()
    };
    for (index, subject) in subjects.iter().enumerate() {
        let outcome = context.judge(
            &EngineUnderTest {
                engine: (subject.build)(),
                accuracy: subject.accuracy,
            },
            &settings,
        )?;
        let mut engine = engine_record(&subject.name, &outcome);
        if matches!(engine.verdict, Verdict::Disagrees | Verdict::RunFailed) {
            engine.persists = persists(&scenario, subject, &outcome, &settings)?;
        }
        if plan.mutants {
            for (size_index, &size) in SIZES.iter().enumerate() {
                let drawn = draw_mutant(seed, subjects.len(), size_index);
                if drawn.subject == index {
                    engine.mutants.push(mutant(
                        &context,
                        &outcome,
                        subject,
                        &settings,
                        size,
                        (drawn.param, drawn.sign),
                    )?);
                }
            }
        }
        record.engines.push(engine);
    }
    record.wall_time = start.elapsed().as_secs_f64();
    Ok(record)
}

/// The mutant judged at one size on one scenario: which subject, which
/// parameter, which sign.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Drawn {
    subject: usize,
    param: Param,
    sign: f64,
}

/// The mutant at size `size_index` on the scenario of `seed`, among
/// `subjects` engines: one engine per size and scenario, so that the study
/// costs two comparisons' worth of runs per engine and scenario, not four,
/// and the pooled detection rate still counts one mutant per scenario and
/// size.
fn draw_mutant(seed: u64, subjects: usize, size_index: usize) -> Drawn {
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(1_000_003) ^ size_index as u64);
    Drawn {
        subject: rng.gen_range(0..subjects.max(1)),
        param: Param::ALL[rng.gen_range(0..Param::ALL.len())],
        sign: if rng.gen_bool(0.5) { 1.0 } else { -1.0 },
    }
}

fn engine_record(name: &str, outcome: &EngineOutcome) -> EngineRecord {
    let binding: Vec<_> = outcome.gates.iter().filter(|g| g.binding()).collect();
    let closest = crate::verdict::decisive(&outcome.gates);
    EngineRecord {
        engine: name.to_string(),
        verdict: outcome.verdict(),
        margin: closest.map(|g| g.ratio()),
        closest: closest.map(|g| g.quantity()),
        failed: binding
            .iter()
            .filter(|g| g.exceeded())
            .map(|g| g.quantity())
            .collect(),
        judged: binding.iter().filter(|g| g.judged()).count(),
        not_judged: binding.iter().filter(|g| !g.judged()).count(),
        persists: None,
        failure: outcome.failure.clone(),
        failed_at_dt: outcome.failed_at_dt.as_ref().map(|f| f.failure.clone()),
        confirmed_at_a_quarter: confirmed_at(outcome, 4),
        confirmed_at_a_sixteenth: confirmed_at(outcome, 16),
        mutants: Vec::new(),
    }
}

/// Whether the outcome's checks at dt were judged again at dt/`divisor`
/// (4 or 16) or finer.
fn confirmed_at(outcome: &EngineOutcome, divisor: u32) -> bool {
    outcome
        .refinement
        .as_ref()
        .and_then(|r| r.confirmation.as_ref())
        .is_some_and(|c| c.divisor() >= divisor)
}

/// Whether a failed check's value persists as the step falls: the same
/// comparison at a quarter of the step, where a value that is a step error
/// left over by the extrapolation falls at least fourfold (a first-order
/// remainder; a second-order one sixteenfold), and a model error stays
/// ([`crate::gates::fell_like_a_step_error`]).
///
/// Where the comparison itself confirmed its failed checks at a finer
/// step ([`crate::gates::Confirmation`]), its runs there already say it
/// ([`crate::gates::persisted`]), with no run of the study's own.
///
/// `None` where the reference cannot integrate the scenario at that step
/// (a loop on the edge of running away): then the disagreement is neither
/// a finding nor a false alarm, and the summary counts it apart.
fn persists(
    scenario: &models::Scenario,
    subject: &Subject,
    at_dt: &EngineOutcome,
    settings: &Settings,
) -> Result<Option<bool>, CompareError> {
    let confirmation = at_dt
        .refinement
        .as_ref()
        .and_then(|r| r.confirmation.as_ref());
    if let Some(persisted) = confirmation.and_then(|c| crate::gates::persisted(&at_dt.gates, c)) {
        return Ok(Some(persisted));
    }
    // A quarter of the step the outcome was judged at: the scenario's, or
    // the quarter of it where its run at dt failed.
    let mut finer = scenario.clone();
    finer.dt = at_dt
        .failed_at_dt
        .as_ref()
        .map_or(scenario.dt, |f| f.judged_at)
        / 4.0;
    finer.validate()?;
    let context = match Context::new(&finer, Storage::Auto) {
        Ok(c) => c,
        Err(CompareError::Reference { .. }) => return Ok(None),
        Err(e) => return Err(e),
    };
    // Not confirmed again: a check already confirmed at the quarter step
    // is compared there, with its value at dt.
    let outcome = context.judge(
        &EngineUnderTest {
            engine: (subject.build)(),
            accuracy: subject.accuracy,
        },
        &Settings {
            confirm: false,
            ..*settings
        },
    )?;
    // A run that fails at dt fails at dt/4 too, or the step made it fail.
    if at_dt.failure.is_some() || outcome.failure.is_some() {
        return Ok(Some(outcome.failure.is_some()));
    }
    Ok(Some(crate::gates::persisted_between(
        &at_dt.gates,
        &at_dt.gates,
        &outcome.gates,
    )))
}

fn mutant(
    context: &Context,
    unmutated: &EngineOutcome,
    subject: &Subject,
    settings: &Settings,
    size: f64,
    (param, sign): (Param, f64),
) -> Result<MutantRecord, CompareError> {
    // A reference that runs away with the parameter scaled by 1.5 depends
    // on it.
    let sensitive = match crate::power::sensitive(&context.scenario, &context.reference, param) {
        Err(CompareError::Reference { .. }) => true,
        other => other?,
    };
    let mut record = MutantRecord {
        size,
        param: param.name().to_string(),
        sign,
        sensitive,
        detected: None,
        verdict: None,
        caught_by: None,
        borrowed: false,
        confirmed_at_a_quarter: false,
        confirmed_at_a_sixteenth: false,
    };
    if !record.sensitive {
        return Ok(record);
    }
    let under_test = EngineUnderTest {
        engine: Box::new(Mutant::new(
            (subject.build)(),
            vec![(param, 1.0 + sign * size)],
            None,
        )),
        accuracy: subject.accuracy,
    };
    let settled =
        |gates: &[crate::gates::GateResult]| gates.iter().any(|g| g.binding() && g.exceeded());
    let outcome = context.judge_mutant(&under_test, unmutated, settings, &settled)?;
    record.borrowed = outcome
        .refinement
        .as_ref()
        .is_some_and(|r| r.borrowed.is_some());
    record.confirmed_at_a_quarter = confirmed_at(&outcome, 4);
    record.confirmed_at_a_sixteenth = confirmed_at(&outcome, 16);
    let verdict = outcome.verdict();
    record.verdict = Some(verdict);
    record.detected = Some(matches!(verdict, Verdict::Disagrees | Verdict::RunFailed));
    record.caught_by = crate::verdict::decisive(&outcome.gates)
        .filter(|g| g.exceeded())
        .map(|g| g.quantity());
    Ok(record)
}

/// A rate with its one-sided 95 % Clopper–Pearson bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rate {
    pub count: usize,
    pub of: usize,
    pub rate: Option<f64>,
    /// The rate is below this with 95 % confidence.
    pub upper: Option<f64>,
    /// The rate is above this with 95 % confidence.
    pub lower: Option<f64>,
}

impl Rate {
    pub fn new(count: usize, of: usize) -> Rate {
        if of == 0 {
            return Rate {
                count,
                of,
                rate: None,
                upper: None,
                lower: None,
            };
        }
        Rate {
            count,
            of,
            rate: Some(count as f64 / of as f64),
            upper: Some(if count == of {
                1.0
            } else {
                // P(X ≤ count | p) = 0.05.
                solve(|p| binomial_cdf(count, of, p) - 0.05)
            }),
            lower: Some(if count == 0 {
                0.0
            } else {
                // P(X ≥ count | p) = 0.05: P(X ≤ count − 1 | p) = 0.95.
                solve(|p| binomial_cdf(count - 1, of, p) - 0.95)
            }),
        }
    }
}

/// P(X ≤ k) for X ~ Binomial(n, p), summed in logs.
fn binomial_cdf(k: usize, n: usize, p: f64) -> f64 {
    if p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return if k >= n { 1.0 } else { 0.0 };
    }
    let ln_choose = |i: usize| -> f64 {
        (1..=i)
            .map(|j| ((n - i + j) as f64).ln() - (j as f64).ln())
            .sum()
    };
    (0..=k)
        .map(|i| (ln_choose(i) + i as f64 * p.ln() + (n - i) as f64 * (1.0 - p).ln()).exp())
        .sum::<f64>()
        .min(1.0)
}

/// The root in (0, 1) of a function decreasing in p from positive to
/// negative, by bisection to 1e-9.
fn solve(f: impl Fn(f64) -> f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// One engine's results at its defaults over a set of scenarios.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EngineSummary {
    pub engine: String,
    /// Scenarios the engine was judged on (the reference integrated them).
    pub scenarios: usize,
    pub agrees: usize,
    /// Disagreements whose failed checks fell like a step error at a
    /// finer step, over the scenarios whose verdict was not
    /// inconclusive.
    pub false_alarms: Rate,
    /// Disagreements and failed runs that persisted at a finer step.
    pub findings: usize,
    /// Disagreements and failed runs that could not be re-judged at a
    /// quarter of the step (the reference cannot integrate the scenario
    /// there).
    pub undecided: usize,
    pub inconclusive: usize,
    pub run_failures: usize,
    /// The scenarios of the false alarms and of the findings, with the
    /// checks that failed (none for a failed run).
    pub false_alarm_scenarios: Vec<(String, Vec<Quantity>)>,
    pub finding_scenarios: Vec<(String, Vec<Quantity>)>,
    /// The scenarios whose run at dt failed and that were judged at a
    /// quarter of the step instead, with what the run at dt did.
    pub judged_at_a_quarter: Vec<(String, String)>,
    /// The scenarios whose checks at dt were judged again at a quarter of
    /// the step, and how many of the engine's mutants were.
    pub confirmed_at_a_quarter: Vec<String>,
    pub mutants_confirmed_at_a_quarter: usize,
    /// Of those, the ones whose confirmation went down to a sixteenth of
    /// the step.
    pub confirmed_at_a_sixteenth: Vec<String>,
    pub mutants_confirmed_at_a_sixteenth: usize,
    /// Agreements that rest on a single judged binding check: where little
    /// else could be judged (a loop that spins up, a limit wider than the
    /// reference's range).
    pub agree_on_one_check: usize,
    /// Per check: how often it raised a false alarm, and how often a
    /// finding.
    pub by_check: Vec<(Quantity, usize, usize)>,
    /// Quantiles 0.5, 0.9, 0.99 and the largest of the margins of the runs
    /// that agree.
    pub margins: [Option<f64>; 4],
}

/// Detection at one size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Detection {
    pub size: f64,
    /// Pooled over parameters and engines, sensitive mutants only.
    pub pooled: Rate,
    /// Per parameter, in [`Param::ALL`] order.
    pub per_param: Vec<(String, Rate)>,
    /// Per engine.
    pub per_engine: Vec<(String, Rate)>,
    /// Mutants of a parameter the scenario does not depend on: counted
    /// apart, not as misses.
    pub insensitive: usize,
    /// Mutants whose runs were inconclusive (counted as misses).
    pub inconclusive: usize,
}

/// The study's pooled results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub scenarios: usize,
    /// Per control kind, how many scenarios.
    pub per_family: Vec<(Family, usize)>,
    /// Scenarios the reference could not integrate, with the reason.
    pub reference_failures: Vec<(u64, String)>,
    pub engines: Vec<EngineSummary>,
    pub detection: Vec<Detection>,
    /// Wall time per scenario (s) and per simulated second.
    pub wall_time: f64,
    pub wall_time_per_scenario: Option<f64>,
}

impl Summary {
    pub fn of(records: &[Record]) -> Summary {
        let judged: Vec<&Record> = records
            .iter()
            .filter(|r| r.reference_failure.is_none())
            .collect();
        let mut names: Vec<String> = Vec::new();
        for r in &judged {
            for e in &r.engines {
                if !names.contains(&e.engine) {
                    names.push(e.engine.clone());
                }
            }
        }
        let runs = |name: &str| -> Vec<&EngineRecord> {
            judged
                .iter()
                .flat_map(|r| r.engines.iter().filter(|e| e.engine == name))
                .collect()
        };
        let scenarios =
            |name: &str, f: &dyn Fn(&EngineRecord) -> bool| -> Vec<(String, Vec<Quantity>)> {
                judged
                    .iter()
                    .flat_map(|r| {
                        r.engines
                            .iter()
                            .filter(|e| e.engine == name && f(e))
                            .map(|e| (r.scenario.clone(), e.failed.clone()))
                    })
                    .collect()
            };
        let engines = names
            .iter()
            .map(|name| {
                let runs = runs(name);
                let count =
                    |f: &dyn Fn(&EngineRecord) -> bool| runs.iter().filter(|e| f(e)).count();
                let inconclusive = count(&|e| e.verdict == Verdict::Inconclusive);
                let run_failures = count(&|e| e.verdict == Verdict::RunFailed);
                let decided = runs.len() - inconclusive;
                let mut by_check: Vec<(Quantity, usize, usize)> = Vec::new();
                for e in runs.iter().filter(|e| e.verdict == Verdict::Disagrees) {
                    for q in &e.failed {
                        let i = match by_check.iter().position(|(c, _, _)| c == q) {
                            Some(i) => i,
                            None => {
                                by_check.push((*q, 0, 0));
                                by_check.len() - 1
                            }
                        };
                        if e.false_alarm() {
                            by_check[i].1 += 1;
                        } else {
                            by_check[i].2 += 1;
                        }
                    }
                }
                let named = |f: &dyn Fn(&EngineRecord) -> bool| -> Vec<String> {
                    scenarios(name, f)
                        .into_iter()
                        .map(|(scenario, _)| scenario)
                        .collect()
                };
                let mutants_where = |f: &dyn Fn(&MutantRecord) -> bool| {
                    runs.iter()
                        .flat_map(|e| e.mutants.iter())
                        .filter(|m| f(m))
                        .count()
                };
                let mut margins: Vec<f64> = runs
                    .iter()
                    .filter(|e| e.verdict == Verdict::Agrees)
                    .filter_map(|e| e.margin)
                    .collect();
                margins.sort_by(f64::total_cmp);
                let quantile = |q: f64| {
                    (!margins.is_empty()).then(|| {
                        margins[((q * (margins.len() - 1) as f64).round() as usize)
                            .min(margins.len() - 1)]
                    })
                };
                EngineSummary {
                    engine: name.clone(),
                    scenarios: runs.len(),
                    agrees: count(&|e| e.verdict == Verdict::Agrees),
                    false_alarms: Rate::new(count(&|e| e.false_alarm()), decided),
                    findings: count(&|e| e.finding()),
                    undecided: count(&|e| {
                        matches!(e.verdict, Verdict::Disagrees | Verdict::RunFailed)
                            && e.persists.is_none()
                    }),
                    false_alarm_scenarios: scenarios(name, &|e| e.false_alarm()),
                    finding_scenarios: scenarios(name, &|e| e.finding()),
                    judged_at_a_quarter: judged
                        .iter()
                        .flat_map(|r| {
                            r.engines
                                .iter()
                                .filter(|e| e.engine == *name)
                                .filter_map(|e| {
                                    e.failed_at_dt.clone().map(|f| (r.scenario.clone(), f))
                                })
                        })
                        .collect(),
                    confirmed_at_a_quarter: named(&|e| e.confirmed_at_a_quarter),
                    mutants_confirmed_at_a_quarter: mutants_where(&|m| m.confirmed_at_a_quarter),
                    confirmed_at_a_sixteenth: named(&|e| e.confirmed_at_a_sixteenth),
                    mutants_confirmed_at_a_sixteenth: mutants_where(&|m| {
                        m.confirmed_at_a_sixteenth
                    }),
                    agree_on_one_check: count(&|e| e.verdict == Verdict::Agrees && e.judged == 1),
                    inconclusive,
                    run_failures,
                    by_check,
                    margins: [quantile(0.5), quantile(0.9), quantile(0.99), quantile(1.0)],
                }
            })
            .collect();
        let mutants: Vec<(&str, &MutantRecord)> = judged
            .iter()
            .flat_map(|r| r.engines.iter())
            .flat_map(|e| e.mutants.iter().map(move |m| (e.engine.as_str(), m)))
            .collect();
        let detection = SIZES
            .iter()
            .filter(|&&size| mutants.iter().any(|(_, m)| m.size == size))
            .map(|&size| {
                let at: Vec<&(&str, &MutantRecord)> =
                    mutants.iter().filter(|(_, m)| m.size == size).collect();
                let rate = |f: &dyn Fn(&str, &MutantRecord) -> bool| {
                    let of: Vec<_> = at.iter().filter(|(e, m)| m.sensitive && f(e, m)).collect();
                    Rate::new(
                        of.iter().filter(|(_, m)| m.detected == Some(true)).count(),
                        of.len(),
                    )
                };
                Detection {
                    size,
                    pooled: rate(&|_, _| true),
                    per_param: Param::ALL
                        .iter()
                        .map(|p| (p.name().to_string(), rate(&|_, m| m.param == p.name())))
                        .collect(),
                    per_engine: names
                        .iter()
                        .map(|n| (n.clone(), rate(&|e, _| e == n)))
                        .collect(),
                    insensitive: at.iter().filter(|(_, m)| !m.sensitive).count(),
                    inconclusive: at
                        .iter()
                        .filter(|(_, m)| m.verdict == Some(Verdict::Inconclusive))
                        .count(),
                }
            })
            .collect();
        let wall_time: f64 = records.iter().map(|r| r.wall_time).sum();
        Summary {
            scenarios: records.len(),
            per_family: Family::ALL
                .iter()
                .map(|f| (*f, records.iter().filter(|r| r.family == *f).count()))
                .collect(),
            reference_failures: records
                .iter()
                .filter_map(|r| r.reference_failure.clone().map(|why| (r.seed, why)))
                .collect(),
            engines,
            detection,
            wall_time,
            wall_time_per_scenario: (!records.is_empty()).then(|| wall_time / records.len() as f64),
        }
    }

    /// Every engine's false alarms, for a study that must have none.
    pub fn false_alarms(&self) -> usize {
        self.engines.iter().map(|e| e.false_alarms.count).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_in_300_bounds_the_rate_near_one_percent() {
        let r = Rate::new(0, 300);
        let upper = r.upper.unwrap();
        // 1 − 0.05^(1/300), the exact bound for zero events.
        assert!(
            (upper - (1.0 - 0.05f64.powf(1.0 / 300.0))).abs() < 1e-7,
            "{upper}"
        );
        assert!((0.0099..0.0101).contains(&upper), "{upper}");
        assert_eq!(r.lower, Some(0.0));
    }

    #[test]
    fn bounds_bracket_the_rate() {
        let r = Rate::new(97, 100);
        let (lo, hi) = (r.lower.unwrap(), r.upper.unwrap());
        assert!(lo < 0.97 && 0.97 < hi, "{lo} {hi}");
        // Known one-sided 95 % Clopper–Pearson lower bound for 97/100.
        assert!((lo - 0.9240).abs() < 2e-3, "{lo}");
        assert_eq!(Rate::new(5, 5).upper, Some(1.0));
    }

    /// A record of one engine on one seed, as the study writes it.
    fn record(seed: u64, engine: EngineRecord) -> Record {
        Record {
            seed,
            set: SeedSet::of(seed),
            family: Family::of_seed(seed),
            scenario: format!("s{seed}"),
            duration: 10.0,
            reference_failure: None,
            engines: vec![engine],
            steps: Steps::Halving,
            wall_time: 1.0,
        }
    }

    fn engine(verdict: Verdict, judged: usize, confirmed: bool) -> EngineRecord {
        EngineRecord {
            engine: "e".to_string(),
            verdict,
            margin: Some(0.5),
            closest: None,
            failed: Vec::new(),
            judged,
            not_judged: 0,
            persists: None,
            failure: None,
            failed_at_dt: None,
            confirmed_at_a_quarter: confirmed,
            confirmed_at_a_sixteenth: false,
            mutants: Vec::new(),
        }
    }

    #[test]
    fn the_summary_counts_the_quarter_step_and_the_agreements_on_one_check() {
        let mut confirmed_mutant = engine(Verdict::Agrees, 3, false);
        confirmed_mutant.mutants.push(MutantRecord {
            size: 0.02,
            param: "m_t".to_string(),
            sign: 1.0,
            sensitive: true,
            detected: Some(true),
            verdict: Some(Verdict::Disagrees),
            caught_by: None,
            borrowed: false,
            confirmed_at_a_quarter: true,
            confirmed_at_a_sixteenth: true,
        });
        let records = [
            record(0, engine(Verdict::Agrees, 1, true)),
            record(1, engine(Verdict::Agrees, 1, false)),
            record(2, engine(Verdict::Disagrees, 1, true)),
            record(3, confirmed_mutant),
        ];
        let summary = Summary::of(&records);
        let e = &summary.engines[0];
        assert_eq!(e.confirmed_at_a_quarter, vec!["s0", "s2"]);
        assert_eq!(e.mutants_confirmed_at_a_quarter, 1);
        assert_eq!(e.mutants_confirmed_at_a_sixteenth, 1);
        assert!(e.confirmed_at_a_sixteenth.is_empty());
        // A disagreement on one check is not an agreement resting on one.
        assert_eq!(e.agree_on_one_check, 2);
    }

    #[test]
    fn mutants_are_drawn_from_the_seed_alone() {
        assert_eq!(draw_mutant(3, 3, 2), draw_mutant(3, 3, 2));
        let params: std::collections::HashSet<_> =
            (0..60).map(|s| draw_mutant(s, 3, 0).param.name()).collect();
        assert_eq!(params.len(), 6, "every parameter is drawn");
        let subjects: std::collections::HashSet<_> =
            (0..60).map(|s| draw_mutant(s, 3, 1).subject).collect();
        assert_eq!(subjects.len(), 3, "every engine is drawn");
    }
}
