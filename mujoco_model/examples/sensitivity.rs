//! The closed-loop sensitivity behind the closed-loop tolerances: how much a
//! change δ of θ0 grows in the analytic reference (DOP853), as
//! max_t |ΔJ_LT|/δ, max_t |ΔJ_RW|/δ, max_t |Δθ|/δ, for δ = 1e-6 (and larger δ
//! to show where the growth stops being linear).
//!
//! `cargo run --release -p mujoco_model --example sensitivity [-- names]`

use analytic::AdaptiveEngine;
use models::{run, Scenario};

fn main() {
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    if names.is_empty() {
        names = models::builtin_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    println!("scenario delta G_J_LT G_J_RW G_theta");
    for name in &names {
        let base = Scenario::resolve(name).expect("scenario");
        let reference = run(&AdaptiveEngine::default(), &base).expect("reference");
        for delta in [1e-6, 1e-5, 1e-4, 1e-3] {
            let mut s = base.clone();
            s.initial.theta += delta;
            let perturbed = run(&AdaptiveEngine::default(), &s).expect("perturbed");
            let mut g = [0.0f64; 3];
            for (p, r) in perturbed.samples.iter().zip(&reference.samples) {
                g[0] = g[0].max((p.momenta.j_lt - r.momenta.j_lt).abs() / delta);
                g[1] = g[1].max((p.momenta.j_rw - r.momenta.j_rw).abs() / delta);
                g[2] = g[2].max((p.state.theta - r.state.theta).abs() / delta);
            }
            println!("{name} {delta:e} {:.3e} {:.3e} {:.3e}", g[0], g[1], g[2]);
        }
    }
}
