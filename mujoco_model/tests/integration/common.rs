//! Shared by the tests: runs a scenario on MuJoCo and on the reference
//! (`compare::reference`, DOP853 at rtol = atol = 1e-12) and measures the
//! run as the comparison does (`compare::metrics`: differences over every
//! sample, t = 0 to the end; slip, hinge error, energy drift), and judges it
//! by the gates built from [`mujoco_model::ACCURACY`].

use std::time::Duration;

use compare::gates::{self, GateResult, Kind, Quantity};
use compare::metrics::EngineMetrics;
use models::{Engine, Scenario, Trajectory};
use mujoco_model::{MujocoEngine, ACCURACY};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub fn builtin(name: &str) -> Scenario {
    models::builtin(name).unwrap_or_else(|| panic!("no built-in `{name}`"))
}

pub fn run_on(engine: &dyn Engine, s: &Scenario) -> Trajectory {
    models::run(engine, s).unwrap_or_else(|e| panic!("{}: {e}", s.name))
}

pub fn mujoco(s: &Scenario) -> Trajectory {
    run_on(&MujocoEngine::default(), s)
}

pub fn reference(s: &Scenario) -> Trajectory {
    compare::reference::run(s).unwrap_or_else(|e| panic!("{}: {e}", s.name))
}

/// `run` of `s` against the reference run, as the comparison measures it.
pub fn metrics_of(s: &Scenario, run: &Trajectory, reference: &Trajectory) -> EngineMetrics {
    compare::metrics::measure(s, run, reference, Duration::ZERO)
}

/// MuJoCo's run of `s` against the reference.
pub fn measure(s: &Scenario) -> EngineMetrics {
    metrics_of(s, &mujoco(s), &reference(s))
}

/// What the comparison does with a MuJoCo run: its metrics, the
/// scenario's amplification A (closed loops) and every gate of
/// [`ACCURACY`] applied to it.
pub struct Judged {
    pub metrics: EngineMetrics,
    pub amplification: Option<f64>,
    pub gates: Vec<GateResult>,
}

impl Judged {
    /// The agreement gate: open loop max |Δq| / (dt·Ω·V_q) against
    /// ACCURACY.agreement_relative, closed loop max |ΔJ_LT|, |ΔJ_RW|, |Δθ|
    /// against ACCURACY.agreement × A.
    pub fn agreement(&self) -> &GateResult {
        self.gates
            .iter()
            .find(|g| g.quantity() == Quantity::MomentumHeadingRelative)
            .or_else(|| {
                self.gates
                    .iter()
                    .find(|g| g.quantity() == Quantity::MomentumHeadingError)
            })
            .expect("every engine has an agreement gate")
    }
}

pub fn judge(s: &Scenario) -> Judged {
    let reference = reference(s);
    let amplification = (Kind::of(s) == Kind::ClosedLoop).then(|| {
        compare::amplification::amplification(s, &reference)
            .unwrap_or_else(|e| panic!("{}: {e}", s.name))
    });
    let metrics = metrics_of(s, &mujoco(s), &reference);
    let facts = compare::comparison::facts(s, &reference);
    // The agreement gates only: the model-error gates need runs at dt/2 and
    // dt/4, which `compare::comparison::run` makes.
    let evidence = gates::Evidence {
        metrics: &metrics,
        amplification,
        reference: &facts,
        refinement: None,
    };
    // Held to the accuracy MuJoCo states: these tests are where it is measured.
    let gates = gates::evaluate(
        &ACCURACY,
        s,
        &evidence,
        gates::Policy {
            hold_accuracy: true,
        },
    );
    Judged {
        metrics,
        amplification,
        gates,
    }
}

/// A seeded random open-loop scenario: the paper's kind of landfish with
/// every parameter and initial value drawn from a range around the paper's,
/// head locked or driven by a sine gait, 10 s at dt = 1e-3.
pub fn random_open_loop(seed: u64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = builtin("sine");
    s.name = format!("random-{seed}");
    s.duration = 10.0;
    s.params.m_t = rng.gen_range(0.5..2.0);
    s.params.m_h = rng.gen_range(0.5..3.0);
    s.params.i_t = rng.gen_range(0.5..2.0);
    s.params.i_h = rng.gen_range(0.5..2.0);
    s.params.a = rng.gen_range(0.5..1.5);
    s.params.b = rng.gen_range(0.5..1.5);
    s.initial.x = rng.gen_range(-1.0..1.0);
    s.initial.y = rng.gen_range(-1.0..1.0);
    s.initial.theta = rng.gen_range(-3.0..3.0);
    s.initial.phi = rng.gen_range(-1.0..1.0);
    s.initial.j_lt = rng.gen_range(-1.0..1.0);
    s.initial.j_rw = rng.gen_range(-1.0..1.0);
    if seed.is_multiple_of(2) {
        s.control = models::Control::Locked;
        s.initial.alpha = 0.0;
    } else {
        s.control = models::Control::Sine {
            amplitude: rng.gen_range(0.5..1.5),
            omega: rng.gen_range(0.5..1.5),
            phase: rng.gen_range(-1.0..1.0),
        };
        s.initial.alpha = rng.gen_range(-1.0..1.0);
    }
    s.validate().expect("random scenario is valid");
    s
}
