//! Wall-clock cost of one MuJoCo engine step (controller, ctrl, mj_step),
//! excluding model generation and sampling: best of three full runs of each
//! built-in.
//!
//! `cargo run --release -p mujoco_model --example step_cost`

use std::time::Instant;

use models::Engine;
use mujoco_model::MujocoEngine;

fn main() {
    for name in models::builtin_names() {
        let s = models::builtin(name).expect("built-in");
        let best = (0..3)
            .map(|_| {
                let mut sim = MujocoEngine::default().start(&s).expect("start");
                let start = Instant::now();
                sim.advance(s.steps()).expect("run");
                start.elapsed().as_secs_f64() * 1e6 / s.steps() as f64
            })
            .fold(f64::INFINITY, f64::min);
        println!("{name}: {best:.2} us/step ({} steps)", s.steps());
    }
}
