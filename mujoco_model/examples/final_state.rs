//! Prints the final state and the largest |J_LT|, |J_RW| of a scenario on
//! MuJoCo and on the reference: the scale against which the closed-loop
//! differences are read.
//!
//! `cargo run --release -p mujoco_model --example final_state [-- names]`

use analytic::AdaptiveEngine;
use models::{run, Scenario};
use mujoco_model::MujocoEngine;

fn main() {
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    if names.is_empty() {
        names = models::builtin_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    for name in &names {
        let s = Scenario::resolve(name).expect("scenario");
        for (label, t) in [
            (
                "reference",
                run(&AdaptiveEngine::default(), &s).expect("reference"),
            ),
            ("mujoco", run(&MujocoEngine::default(), &s).expect("mujoco")),
        ] {
            let last = t.last();
            let peak = t.samples.iter().fold([0.0f64; 2], |m, x| {
                [
                    m[0].max(x.momenta.j_lt.abs()),
                    m[1].max(x.momenta.j_rw.abs()),
                ]
            });
            println!(
                "{name} {label}: t={} theta={:.4} alpha={:.4} J_LT={:.4} J_RW={:.4} max|J_LT|={:.3} max|J_RW|={:.3}",
                last.state.t, last.state.theta, last.state.alpha, last.momenta.j_lt, last.momenta.j_rw, peak[0], peak[1]
            );
        }
    }
}
