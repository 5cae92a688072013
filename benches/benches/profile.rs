//! A fixed amount of work for profilers (`perf record`, `valgrind --tool=callgrind`;
//! this VM has no hardware counters for `perf stat -e instructions`), not a criterion bench: builds one model of
//! the `engines` bench, then simulates SECONDS seconds of `sine` at
//! dt = 1e-3 on it. Comparing two SECONDS values cancels the set-up, so
//! instruction counts per step of harness and raw can be compared free of
//! the timing noise of a shared machine.
//!
//! ```text
//! cargo bench -p benches --bench profile -- ID SECONDS
//! valgrind --tool=callgrind target/release/deps/profile-HASH ID SECONDS
//! ```
//!
//! ID is one of the `engines` ids: analytic/rk4, analytic/adaptive,
//! rapier/harness, rapier/raw, mujoco/harness, mujoco/raw.

use analytic::{AdaptiveEngine, Rk4Engine};
use benches::{RawMujoco, RawRapier, BENCH_DT};
use models::Engine;
use mujoco_model::MujocoEngine;
use rapier_model::RapierEngine;

fn main() {
    // `cargo bench` passes `--bench`; skip flags.
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let [id, seconds] = &args[..] else {
        // A plain `cargo bench` runs every bench target with no arguments:
        // nothing to profile then, and not a failure.
        eprintln!("profile: usage: profile ID SECONDS (nothing run)");
        return;
    };
    let seconds: u64 = seconds.parse().expect("SECONDS is a whole number");
    let mut scenario = benches::scenario(BENCH_DT);
    let steps = seconds * scenario.steps();
    scenario.duration = seconds.max(1) as f64;
    let adaptive = AdaptiveEngine {
        rtol: 1e-10,
        atol: 1e-10,
    };
    let harness = |engine: &dyn Engine| {
        let mut sim = benches::start(engine, &scenario);
        sim.advance(steps).expect("the run completes");
        sim.state()
    };
    let end = match id.as_str() {
        "analytic/rk4" => harness(&Rk4Engine),
        "analytic/adaptive" => harness(&adaptive),
        "rapier/harness" => harness(&RapierEngine::default()),
        "mujoco/harness" => harness(&MujocoEngine::default()),
        "rapier/raw" => {
            let mut sim = RawRapier::new(&scenario);
            sim.run(steps);
            sim.state()
        }
        "mujoco/raw" => {
            let mut sim = RawMujoco::new(&scenario, benches::mujoco_model(&scenario));
            sim.run(steps);
            sim.state()
        }
        _ => {
            eprintln!("unknown id {id}");
            std::process::exit(2);
        }
    };
    println!("{id}: {steps} steps, x = {}", end.x);
}
