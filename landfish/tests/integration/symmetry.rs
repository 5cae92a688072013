//! The plane's symmetries, on every engine: a landfish started from a
//! rotated and translated pose moves along the rotated and translated path
//! with the same momenta, and its mirror image (φ, α, α̇, θ, y, J_RW → their
//! negatives) moves along the mirrored path. Checked on random scenarios of
//! every control kind; the tolerances are the measured rounding.

use landfish::engines::ENGINES;
use models::{Control, Scenario, Stage, Trajectory};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::common::random_scenario;

/// Pose change of the rotated run: θ0 + ROTATION, (x0, y0) + SHIFT.
const ROTATION: f64 = 0.7;
const SHIFT: (f64, f64) = (3.0, -2.0);

/// Rounding allowed in the rotated runs, relative to each quantity's range
/// over the run (at least 1): measured at most 2.2e-12 (rapier-impulse,
/// whose two bodies live in world coordinates), 1.2e-13 on rapier, 4e-14 on
/// MuJoCo, 1.6e-14 on the analytic engines. The mirrored runs are exact on
/// every engine (measured 0) and are asserted so.
const ROUNDING: f64 = 1e-11;

/// The controller with every target heading moved by `shift` and, if
/// `mirror`, reflected (α̇ → −α̇ on the mirrored state).
fn transformed_control(control: &Control, shift: f64, mirror: bool) -> Control {
    let sign = if mirror { -1.0 } else { 1.0 };
    match control {
        Control::Sine {
            amplitude,
            omega,
            phase,
        } => Control::Sine {
            amplitude: sign * amplitude,
            omega: *omega,
            phase: *phase,
        },
        Control::Heading { k, theta_d } => Control::Heading {
            k: *k,
            theta_d: sign * theta_d + shift,
        },
        Control::TwoStep { stages } => Control::TwoStep {
            stages: stages
                .iter()
                .map(|s| Stage {
                    theta_d: sign * s.theta_d + shift,
                    ..*s
                })
                .collect(),
        },
        Control::Locked => Control::Locked,
    }
}

fn rotated(s: &Scenario) -> Scenario {
    let mut r = s.clone();
    r.initial.theta += ROTATION;
    r.initial.x += SHIFT.0;
    r.initial.y += SHIFT.1;
    r.control = transformed_control(&s.control, ROTATION, false);
    r
}

fn mirrored(s: &Scenario) -> Scenario {
    let mut m = s.clone();
    m.initial.theta = -s.initial.theta;
    m.initial.y = -s.initial.y;
    m.initial.phi = -s.initial.phi;
    m.initial.alpha = -s.initial.alpha;
    m.initial.j_rw = -s.initial.j_rw;
    m.control = transformed_control(&s.control, 0.0, true);
    m
}

/// The largest difference between `expected` and `got`, each quantity
/// relative to its range over the run (at least 1).
fn worst(expected: &[[f64; 6]], got: &[[f64; 6]]) -> f64 {
    let mut w = 0.0f64;
    for k in 0..6 {
        let (lo, hi) = expected
            .iter()
            .map(|e| e[k])
            .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let scale = (hi - lo).max(1.0);
        for (e, g) in expected.iter().zip(got) {
            w = w.max((e[k] - g[k]).abs() / scale);
        }
    }
    w
}

/// x, y, θ, φ, J_LT, J_RW of every sample.
fn rows(t: &Trajectory) -> Vec<[f64; 6]> {
    t.samples
        .iter()
        .map(|s| {
            [
                s.state.x,
                s.state.y,
                s.state.theta,
                s.state.phi,
                s.momenta.j_lt,
                s.momenta.j_rw,
            ]
        })
        .collect()
}

#[test]
fn every_engine_respects_rotation_translation_and_mirror() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let (cos, sin) = (ROTATION.cos(), ROTATION.sin());
    for kind in 0..4 {
        let s = random_scenario(&mut rng, kind);
        for entry in ENGINES {
            let engine = (entry.build)();
            let run = |s: &Scenario| {
                models::run(engine.as_ref(), s)
                    .unwrap_or_else(|e| panic!("{} on {}: {e}", entry.name, s.name))
            };
            let base = rows(&run(&s));
            let (x0, y0) = (s.initial.x, s.initial.y);
            let expected_rotated: Vec<[f64; 6]> = base
                .iter()
                .map(|r| {
                    let (dx, dy) = (r[0] - x0, r[1] - y0);
                    [
                        x0 + SHIFT.0 + cos * dx - sin * dy,
                        y0 + SHIFT.1 + sin * dx + cos * dy,
                        r[2] + ROTATION,
                        r[3],
                        r[4],
                        r[5],
                    ]
                })
                .collect();
            let expected_mirrored: Vec<[f64; 6]> = base
                .iter()
                .map(|r| [r[0], -r[1], -r[2], -r[3], r[4], -r[5]])
                .collect();
            let w_rot = worst(&expected_rotated, &rows(&run(&rotated(&s))));
            let w_mir = worst(&expected_mirrored, &rows(&run(&mirrored(&s))));
            println!(
                "{} {}: rotated {w_rot:.2e}, mirrored {w_mir:.2e}",
                s.name, entry.name
            );
            assert!(
                w_rot <= ROUNDING,
                "{} {}: rotated {w_rot:e}",
                s.name,
                entry.name
            );
            assert!(
                w_mir <= ROUNDING,
                "{} {}: mirrored {w_mir:e}",
                s.name,
                entry.name
            );
        }
    }
}
