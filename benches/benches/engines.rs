//! `cargo bench --bench engines`: one simulated second of `sine` at
//! dt = 1e-3 (1000 steps) per iteration, on every engine.
//!
//! - `analytic/rk4`, `analytic/adaptive` (DOP853 at rtol = atol = 1e-10),
//!   `rapier/harness`, `mujoco/harness`: through the engine interface the
//!   CLI uses, `Engine::start` then `Simulation::advance(1000)`;
//! - `rapier/raw`, `mujoco/raw`: the same model and control stepped by
//!   rapier or mujoco-rs alone ([`benches::RawRapier`],
//!   [`benches::RawMujoco`]).
//!
//! Model construction (`Engine::start`, or building the rapier world /
//! loading the MJCF for the raw loops) is set-up, outside the timed part,
//! for harness and raw alike: an iteration times the 1000 steps only (and
//! the harness's end-of-advance check). Before timing, the raw loops are
//! checked to reproduce their harness engines bit for bit.
//!
//! Throughput is one element per step, so criterion's report gives steps/s.
//! The clock is the bench thread's CPU time (see `common`): the machine is
//! shared, and wall time counted waiting for a core.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};

mod common;
use common::ThreadCpuTime;

use analytic::{AdaptiveEngine, Rk4Engine};
use benches::{RawMujoco, RawRapier, BENCH_DT};
use models::Engine;
use mujoco_model::MujocoEngine;
use rapier_model::RapierEngine;

fn engines(c: &mut Criterion<ThreadCpuTime>) {
    let scenario = benches::scenario(BENCH_DT);
    let steps = scenario.steps();
    benches::check_raw_matches_harness(&scenario);

    let mut group = c.benchmark_group("engines");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .throughput(Throughput::Elements(steps));

    let adaptive = AdaptiveEngine {
        rtol: 1e-10,
        atol: 1e-10,
    };
    let harness: [(&str, &dyn Engine); 4] = [
        ("analytic/rk4", &Rk4Engine),
        ("analytic/adaptive", &adaptive),
        ("rapier/harness", &RapierEngine::default()),
        ("mujoco/harness", &MujocoEngine::default()),
    ];
    for (id, engine) in harness {
        group.bench_function(id, |b| {
            b.iter_batched_ref(
                || benches::start(engine, &scenario),
                |sim| sim.advance(steps).expect("the run completes"),
                BatchSize::SmallInput,
            )
        });
        if id == "rapier/harness" {
            group.bench_function("rapier/raw", |b| {
                b.iter_batched_ref(
                    || RawRapier::new(&scenario),
                    |sim| sim.run(steps),
                    BatchSize::SmallInput,
                )
            });
        }
    }
    let model = benches::mujoco_model(&scenario);
    group.bench_function("mujoco/raw", |b| {
        b.iter_batched_ref(
            || RawMujoco::new(&scenario, model.clone()),
            |sim| sim.run(steps),
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = common::cpu_criterion();
    targets = engines
}
criterion_main!(benches);
