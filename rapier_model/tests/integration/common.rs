//! Shared helpers of the rapier_model tests: both variants with the accuracy
//! each states of itself, their agreement with the reference judged by
//! `compare`'s gate policy, and random scenarios.

use std::sync::OnceLock;
use std::time::Duration;

use compare::amplification::amplification;
use compare::difference::PerQuantity;
use compare::gates::{evaluate, Evidence, GateResult, Kind, Quantity};
use compare::metrics::{measure, EngineMetrics};
use compare::EngineUnderTest;
use models::{Control, Initial, Params, Scenario, Trajectory};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier_model::{RapierEngine, RapierImpulseEngine, IMPULSE_ACCURACY, MULTIBODY_ACCURACY};

/// Both rapier variants, each with the accuracy it states of itself.
pub fn engines() -> [EngineUnderTest; 2] {
    [
        EngineUnderTest {
            engine: Box::new(RapierEngine::default()),
            accuracy: MULTIBODY_ACCURACY,
        },
        EngineUnderTest {
            engine: Box::new(RapierImpulseEngine::default()),
            accuracy: IMPULSE_ACCURACY,
        },
    ]
}

/// The reference run (`compare::reference`, DOP853 at 1e-12).
pub fn reference(scenario: &Scenario) -> Trajectory {
    compare::reference::run(scenario).expect("the reference runs")
}

/// One variant's agreement with the reference on one scenario, as the
/// agreement gate of `compare::gates` judges it: the limit is the variant's
/// `accuracy.agreement.limit()` in open loop, times the scenario's measured
/// amplification A (`compare::amplification`) in closed loop.
#[derive(Debug, Clone)]
pub struct Agreement {
    pub scenario: String,
    pub engine: String,
    /// Max over the run of each |Δq| against the reference.
    pub max: PerQuantity,
    /// The largest of max |ΔJ_LT|, |ΔJ_RW|, |Δθ|: what the gate judges.
    pub value: f64,
    pub limit: f64,
    /// The limit exceeds the range the reference sweeps: it cannot fail.
    pub vacuous: bool,
}

impl Agreement {
    /// The value in units of its limit: ≤ 1 within it.
    pub fn ratio(&self) -> f64 {
        self.value / self.limit
    }

    pub fn passed(&self) -> bool {
        self.value <= self.limit
    }
}

impl std::fmt::Display for Agreement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} {}: J_LT {:.3e} J_RW {:.3e} theta {:.3e}; limit {:.3e}, ratio {:.4}{}",
            self.scenario,
            self.engine,
            self.max.j_lt,
            self.max.j_rw,
            self.max.theta,
            self.limit,
            self.ratio(),
            if self.vacuous { " (cannot fail)" } else { "" }
        )
    }
}

/// One variant's run of a scenario, measured against the reference and
/// judged by its gates.
#[derive(Debug, Clone)]
pub struct Judged {
    pub engine: String,
    pub metrics: EngineMetrics,
    pub gates: Vec<GateResult>,
}

impl Judged {
    /// The result of one gate, where it applies.
    pub fn gate(&self, quantity: Quantity) -> Option<&GateResult> {
        self.gates.iter().find(|g| g.quantity() == quantity)
    }
}

/// One scenario on both variants, as `compare::comparison::run` judges it
/// (without its shadow windows, which no test here reads): the reference,
/// the amplification A for a closed loop, then each variant's metrics and
/// every gate `compare::gates::evaluate` builds from its accuracy.
#[derive(Debug, Clone)]
pub struct Judgement {
    pub scenario: Scenario,
    pub runs: Vec<Judged>,
}

/// Judges both variants on `scenario`.
pub fn judge(scenario: &Scenario) -> Judgement {
    let reference = reference(scenario);
    let amplification = match Kind::of(scenario) {
        Kind::ClosedLoop => {
            let a = amplification(scenario, &reference).expect("the reference runs");
            println!("{} (dt = {}): A = {a:.4e}", scenario.name, scenario.dt);
            Some(a)
        }
        Kind::OpenLoop => None,
    };
    let facts = compare::comparison::facts(scenario, &reference);
    let runs = engines()
        .into_iter()
        .map(|under_test| {
            let engine = under_test.engine.name().to_string();
            let trajectory = models::run(under_test.engine.as_ref(), scenario)
                .unwrap_or_else(|e| panic!("{} on {engine}: {e}", scenario.name));
            let metrics = measure(scenario, &trajectory, &reference, Duration::ZERO);
            // The agreement gates only: the model-error gates need runs at
            // dt/2 and dt/4, which `compare::comparison::run` makes.
            let evidence = Evidence {
                metrics: &metrics,
                amplification,
                reference: &facts,
                refinement: None,
            };
            // Held to the accuracy each variant states: these tests are
            // where it is measured.
            let policy = compare::Policy {
                hold_accuracy: true,
            };
            let gates = evaluate(&under_test.accuracy, scenario, &evidence, policy);
            Judged {
                engine,
                metrics,
                gates,
            }
        })
        .collect();
    Judgement {
        scenario: scenario.clone(),
        runs,
    }
}

/// Every built-in judged, once for the whole test binary.
pub fn builtin_judgements() -> &'static [Judgement] {
    static JUDGEMENTS: OnceLock<Vec<Judgement>> = OnceLock::new();
    JUDGEMENTS.get_or_init(|| builtins().iter().map(judge).collect())
}

/// Each variant's agreement gate in `judgement`, printed.
pub fn agreement_of(judgement: &Judgement) -> Vec<Agreement> {
    judgement
        .runs
        .iter()
        .map(|run| {
            // Open loop in units that carry over, closed loop absolute × A.
            let gate = run
                .gate(Quantity::MomentumHeadingRelative)
                .or_else(|| run.gate(Quantity::MomentumHeadingError))
                .expect("every engine has an agreement gate");
            let a = Agreement {
                scenario: judgement.scenario.name.clone(),
                engine: run.engine.clone(),
                max: run.metrics.max_abs_error,
                value: gate.value(),
                limit: gate.limit(),
                vacuous: !gate.judged(),
            };
            println!("{a}");
            a
        })
        .collect()
}

/// Each variant's agreement gate on `scenario`, printed.
pub fn agreement(scenario: &Scenario) -> Vec<Agreement> {
    agreement_of(&judge(scenario))
}

/// A run known to exceed its agreement limit, with the ratio value/limit
/// measured at dt = 1e-3.
#[derive(Debug, Clone, Copy)]
pub struct KnownExcess {
    pub scenario: &'static str,
    pub engine: &'static str,
    pub ratio: f64,
}

/// How far (relative) a known excess may move before the test says so.
///
/// The ratios are deterministic; what can move them without a change of
/// model is rounding (another compiler, CPU or rapier's order of sums) and
/// the reference's own 1e-12 tolerance in A. Measured by perturbing the
/// initial θ and x by ±1e-15, 4e-15, 1e-13, ±1e-12 and 1e-10 (15 runs per
/// scenario): the engines' values moved by less than 2e-7 relative and the
/// ratios by at most 6e-6 (random-closed-5-2, from A: 18.22697 to
/// 18.22706), random-open-3-1's by less than 1e-7. 1 % is over 1000 times
/// that, and far below what a change of the model moves them by: halving
/// dt moves them by a factor 2 to 3.
pub const EXCESS_BAND: f64 = 0.01;

/// Asserts that every run in `agreements` is within its limit but the
/// `known` excesses, and that each of those is there, beyond its limit,
/// with a ratio within [`EXCESS_BAND`] of its measured one.
pub fn assert_known_excesses(agreements: &[Agreement], known: &[KnownExcess]) {
    let mut failed = Vec::new();
    for a in agreements {
        let excess = known
            .iter()
            .find(|k| k.scenario == a.scenario && k.engine == a.engine);
        match excess {
            Some(k) if (a.ratio() / k.ratio - 1.0).abs() > EXCESS_BAND => {
                failed.push(format!("{a}: ratio moved from the measured {}", k.ratio));
            }
            None if !a.passed() => failed.push(format!("{a}: beyond its limit")),
            _ => {}
        }
    }
    for k in known {
        assert!(
            agreements
                .iter()
                .any(|a| a.scenario == k.scenario && a.engine == k.engine),
            "{k:?} was not run"
        );
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

/// A built-in scenario, optionally at another dt (the sample grid stays).
pub fn builtin(name: &str, dt: f64) -> Scenario {
    let mut scenario = Scenario::resolve(name).expect("a built-in");
    scenario.dt = dt;
    scenario.validate().expect("a valid scenario");
    scenario
}

/// Every built-in, at its own dt (1e-3).
pub fn builtins() -> Vec<Scenario> {
    models::builtin_names()
        .into_iter()
        .map(|name| models::builtin(name).expect("a built-in"))
        .collect()
}

fn uniform(rng: &mut ChaCha8Rng, low: f64, high: f64) -> f64 {
    rng.gen_range(low..high)
}

fn random_params(rng: &mut ChaCha8Rng) -> Params {
    Params {
        m_t: uniform(rng, 0.5, 2.0),
        m_h: uniform(rng, 0.5, 3.0),
        i_t: uniform(rng, 0.5, 2.0),
        i_h: uniform(rng, 0.5, 2.0),
        a: uniform(rng, 0.5, 1.5),
        b: uniform(rng, 0.5, 1.5),
    }
}

fn random_initial(rng: &mut ChaCha8Rng, alpha: f64) -> Initial {
    Initial {
        x: uniform(rng, -1.0, 1.0),
        y: uniform(rng, -1.0, 1.0),
        theta: uniform(rng, -3.0, 3.0),
        phi: uniform(rng, -1.0, 1.0),
        alpha,
        j_lt: uniform(rng, -1.0, 1.0),
        j_rw: uniform(rng, -1.0, 1.0),
    }
}

/// Random open-loop scenarios (20 s at step `dt`): parameters, initial
/// state and momenta drawn uniformly in ranges around the paper's, with a
/// locked head or a sine gait, from a fixed seed.
pub fn random_open_loop(seed: u64, count: usize, dt: f64) -> Vec<Scenario> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|i| {
            let params = random_params(&mut rng);
            let (control, alpha) = if i % 2 == 0 {
                (Control::Locked, 0.0)
            } else {
                let control = Control::Sine {
                    amplitude: uniform(&mut rng, 0.5, 1.5),
                    omega: uniform(&mut rng, 0.5, 2.0),
                    phase: uniform(&mut rng, -3.0, 3.0),
                };
                (control, uniform(&mut rng, -1.0, 1.0))
            };
            let initial = random_initial(&mut rng, alpha);
            scenario(
                format!("random-open-{seed}-{i}"),
                params,
                initial,
                control,
                dt,
            )
        })
        .collect()
}

/// Random closed-loop scenarios (20 s at step `dt`): heading control with
/// k in [2, 10] towards θ_d in [−0.5, 0.5], from a fixed seed, starting
/// with a heading error θ0 − θ_d of at most `max_heading_error` (rad).
///
/// The error bounds the speeds the loop reaches: α̇ = k(θ − θ_d) spins the
/// head up until the heading settles. The paper's runs start 0.5 rad off
/// (heading-k5/k10) or 0.8 (two-step) and reach |α| ≤ 4 rad/s; a start
/// 2.4 rad off (seed 5, scenario 2 with no limit) reaches 16 rad/s.
pub fn random_closed_loop(
    seed: u64,
    count: usize,
    dt: f64,
    max_heading_error: f64,
) -> Vec<Scenario> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|i| {
            let params = random_params(&mut rng);
            let k = uniform(&mut rng, 2.0, 10.0);
            let theta_d = uniform(&mut rng, -0.5, 0.5);
            let alpha = uniform(&mut rng, -1.0, 1.0);
            let mut initial = random_initial(&mut rng, alpha);
            let heading_error = initial.theta - theta_d;
            initial.theta = theta_d + heading_error.clamp(-max_heading_error, max_heading_error);
            let control = Control::Heading { k, theta_d };
            scenario(
                format!("random-closed-{seed}-{i}"),
                params,
                initial,
                control,
                dt,
            )
        })
        .collect()
}

/// Random two-step scenarios (20 s at step `dt`): a first heading stage
/// with k in [5, 10] for 10 s, then k in [1, 3] towards a target 0.2 rad
/// away, starting within 0.8 rad of the first target, from a fixed seed.
pub fn random_two_step(seed: u64, count: usize, dt: f64) -> Vec<Scenario> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|i| {
            let params = random_params(&mut rng);
            let theta_d = uniform(&mut rng, -0.5, 0.5);
            let stages = vec![
                models::Stage {
                    k: uniform(&mut rng, 5.0, 10.0),
                    theta_d,
                    until: Some(models::Until::At(10.0)),
                    deadline: None,
                },
                models::Stage {
                    k: uniform(&mut rng, 1.0, 3.0),
                    theta_d: theta_d - 0.2,
                    until: None,
                    deadline: None,
                },
            ];
            let alpha = uniform(&mut rng, -1.0, 1.0);
            let mut initial = random_initial(&mut rng, alpha);
            initial.theta = theta_d + (initial.theta - theta_d).clamp(-0.8, 0.8);
            scenario(
                format!("random-two-step-{seed}-{i}"),
                params,
                initial,
                Control::TwoStep { stages },
                dt,
            )
        })
        .collect()
}

fn scenario(name: String, params: Params, initial: Initial, control: Control, dt: f64) -> Scenario {
    let scenario = Scenario {
        name,
        duration: 20.0,
        dt,
        sample: 0.01,
        params,
        initial,
        control,
    };
    scenario.validate().expect("random scenarios are valid");
    scenario
}
