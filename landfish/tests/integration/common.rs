//! What the tests of the binary share: running it and reading its output.

use std::process::{Command, Output};

use models::{Control, Scenario, Stage};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Runs the real `landfish` binary with `args`.
pub fn landfish(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_landfish"))
        .args(args)
        .output()
        .expect("the landfish binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A random scenario of control kind `kind` (0 locked, 1 sine, 2 heading,
/// 3 two-step switching at 2 s), 4 s long, with parameters and initial
/// state drawn from ranges around the paper's.
pub fn random_scenario(rng: &mut ChaCha8Rng, kind: usize) -> Scenario {
    let mut s = models::builtin("sine").expect("built-in");
    s.name = format!("random-{kind}");
    s.duration = 4.0;
    s.params.m_t = rng.gen_range(0.5..2.0);
    s.params.m_h = rng.gen_range(0.5..3.0);
    s.params.i_t = rng.gen_range(0.5..2.0);
    s.params.i_h = rng.gen_range(0.5..2.0);
    s.params.a = rng.gen_range(0.5..1.5);
    s.params.b = rng.gen_range(0.5..1.5);
    s.initial.x = rng.gen_range(-1.0..1.0);
    s.initial.y = rng.gen_range(-1.0..1.0);
    s.initial.theta = rng.gen_range(-1.0..1.0);
    s.initial.phi = rng.gen_range(-1.0..1.0);
    s.initial.j_lt = rng.gen_range(0.2..1.0);
    s.initial.j_rw = rng.gen_range(-0.5..0.5);
    s.initial.alpha = rng.gen_range(-0.5..0.5);
    let theta_d = s.initial.theta + rng.gen_range(-0.5..0.5);
    s.control = match kind {
        0 => {
            s.initial.alpha = 0.0;
            Control::Locked
        }
        1 => Control::Sine {
            amplitude: rng.gen_range(0.5..1.5),
            omega: rng.gen_range(0.5..2.0),
            phase: rng.gen_range(-1.0..1.0),
        },
        2 => Control::Heading {
            k: rng.gen_range(2.0..10.0),
            theta_d,
        },
        _ => Control::TwoStep {
            stages: vec![
                Stage {
                    k: rng.gen_range(5.0..10.0),
                    theta_d,
                    until: Some(models::Until::At(2.0)),
                    deadline: None,
                },
                Stage {
                    k: rng.gen_range(1.0..3.0),
                    theta_d: theta_d - 0.2,
                    until: None,
                    deadline: None,
                },
            ],
        },
    };
    s.validate().expect("a valid scenario");
    s
}
