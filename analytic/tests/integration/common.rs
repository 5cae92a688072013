//! Shared helpers for the analytic tests: random scenarios and comparisons.

#![allow(dead_code)]

use models::{Control, Initial, Params, Scenario, Stage};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded generator, so every failure can be replayed.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Parameters spread over a factor of about six around the defaults.
pub fn random_params(rng: &mut ChaCha8Rng) -> Params {
    Params {
        m_t: rng.gen_range(0.5..3.0),
        m_h: rng.gen_range(0.5..3.0),
        i_t: rng.gen_range(0.2..2.0),
        i_h: rng.gen_range(0.2..2.0),
        a: rng.gen_range(0.3..2.0),
        b: rng.gen_range(0.3..2.0),
    }
}

/// A random scenario of the given control kind: random parameters and
/// initial state of order one.
pub fn random_scenario(rng: &mut ChaCha8Rng, kind: &str, duration: f64) -> Scenario {
    let control = match kind {
        "locked" => Control::Locked,
        "sine" => Control::Sine {
            amplitude: rng.gen_range(0.5..1.5),
            omega: rng.gen_range(0.5..2.0),
            phase: rng.gen_range(-1.0..1.0),
        },
        "heading" => Control::Heading {
            k: rng.gen_range(2.0..10.0),
            theta_d: rng.gen_range(-0.5..0.5),
        },
        "two_step" => Control::TwoStep {
            stages: vec![
                Stage {
                    k: rng.gen_range(2.0..10.0),
                    theta_d: rng.gen_range(-0.5..0.5),
                    until: Some(models::Until::At(duration / 2.0)),
                    deadline: None,
                },
                Stage {
                    k: rng.gen_range(0.5..2.0),
                    theta_d: 0.0,
                    until: None,
                    deadline: None,
                },
            ],
        },
        other => panic!("no such control kind {other}"),
    };
    let alpha = if kind == "locked" {
        0.0
    } else {
        rng.gen_range(-1.0..1.0)
    };
    Scenario {
        name: format!("random-{kind}"),
        duration,
        dt: 1e-3,
        sample: 0.1,
        params: random_params(rng),
        initial: Initial {
            x: rng.gen_range(-1.0..1.0),
            y: rng.gen_range(-1.0..1.0),
            theta: rng.gen_range(-3.0..3.0),
            phi: rng.gen_range(-1.5..1.5),
            alpha,
            j_lt: rng.gen_range(-1.0..1.0),
            j_rw: rng.gen_range(-1.0..1.0),
        },
        control,
    }
}
