//! Shared by the integration tests: runs a scenario on MuJoCo and on the
//! analytic reference (DOP853, rtol = atol = 1e-12) and reduces the two
//! trajectories to the largest differences over the run (every 0.01 s
//! sample, t = 0 to the end).

#![allow(dead_code)]

use analytic::AdaptiveEngine;
use models::{run, Scenario, Trajectory};
use mujoco_model::MujocoEngine;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Largest differences and diagnostics over a run (units as in
/// models::State / models::Momenta).
#[derive(Debug, Clone, Copy, Default)]
pub struct Agreement {
    pub j_lt: f64,
    pub j_rw: f64,
    pub theta: f64,
    /// max |lateral velocity of the wheel's contact point| (m/s).
    pub slip: f64,
    /// max |φ_mujoco − φ_commanded| (rad).
    pub hinge: f64,
}

pub fn mujoco(s: &Scenario) -> Trajectory {
    run(&MujocoEngine::default(), s).unwrap_or_else(|e| panic!("{}: {e}", s.name))
}

pub fn reference(s: &Scenario) -> Trajectory {
    run(&AdaptiveEngine::default(), s).unwrap_or_else(|e| panic!("{}: {e}", s.name))
}

pub fn differences(a: &Trajectory, r: &Trajectory) -> Agreement {
    assert_eq!(a.samples.len(), r.samples.len());
    let mut m = Agreement::default();
    for (x, y) in a.samples.iter().zip(&r.samples) {
        assert_eq!(x.state.t, y.state.t);
        m.j_lt = m.j_lt.max((x.momenta.j_lt - y.momenta.j_lt).abs());
        m.j_rw = m.j_rw.max((x.momenta.j_rw - y.momenta.j_rw).abs());
        m.theta = m.theta.max((x.state.theta - y.state.theta).abs());
        m.slip = m.slip.max(x.lateral_slip.abs());
        m.hinge = m.hinge.max(x.hinge_error.abs());
    }
    m
}

pub fn agreement(s: &Scenario) -> Agreement {
    differences(&mujoco(s), &reference(s))
}

pub fn builtin(name: &str) -> Scenario {
    models::builtin(name).unwrap_or_else(|| panic!("no built-in `{name}`"))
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
