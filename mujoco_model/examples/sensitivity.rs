//! The closed-loop sensitivity behind the closed-loop tolerances: how much a
//! change δ of one initial value grows in the analytic reference (DOP853),
//! G_q = max_t |q(x0 + δ) − q(x0)| / δ for q = J_LT, J_RW, θ, with each of
//! the initial θ, φ, α, J_LT, J_RW perturbed in turn, and the largest over
//! those five directions. δ = 1e-6, and 1e-5 to show the growth is linear.
//!
//! `cargo run --release -p mujoco_model --example sensitivity [-- names]`

use analytic::AdaptiveEngine;
use models::{run, Initial, Scenario};

type Perturb = fn(&mut Initial, f64);

const DIRECTIONS: [(&str, Perturb); 5] = [
    ("theta", |i, d| i.theta += d),
    ("phi", |i, d| i.phi += d),
    ("alpha", |i, d| i.alpha += d),
    ("j_lt", |i, d| i.j_lt += d),
    ("j_rw", |i, d| i.j_rw += d),
];

fn main() {
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    if names.is_empty() {
        names = models::builtin_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    println!("scenario direction delta G_J_LT G_J_RW G_theta");
    for name in &names {
        let base = Scenario::resolve(name).expect("scenario");
        let reference = run(&AdaptiveEngine::default(), &base).expect("reference");
        for delta in [1e-6, 1e-5] {
            let mut worst = [0.0f64; 3];
            for (direction, perturb) in DIRECTIONS {
                let mut s = base.clone();
                perturb(&mut s.initial, delta);
                // A locked head must keep α = 0: that direction is skipped.
                if s.validate().is_err() {
                    continue;
                }
                let perturbed = run(&AdaptiveEngine::default(), &s).expect("perturbed");
                let mut g = [0.0f64; 3];
                for (p, r) in perturbed.samples.iter().zip(&reference.samples) {
                    g[0] = g[0].max((p.momenta.j_lt - r.momenta.j_lt).abs() / delta);
                    g[1] = g[1].max((p.momenta.j_rw - r.momenta.j_rw).abs() / delta);
                    g[2] = g[2].max((p.state.theta - r.state.theta).abs() / delta);
                }
                println!(
                    "{name} {direction} {delta:e} {:.3e} {:.3e} {:.3e}",
                    g[0], g[1], g[2]
                );
                for k in 0..3 {
                    worst[k] = worst[k].max(g[k]);
                }
            }
            println!(
                "{name} max {delta:e} {:.3e} {:.3e} {:.3e}",
                worst[0], worst[1], worst[2]
            );
        }
    }
}
