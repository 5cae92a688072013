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
//! checked to reproduce their harness engines bit for bit. After the
//! criterion group, the bench prints the target ratios once more from 30
//! back-to-back pairs of runs, which a change in the shared machine's load
//! between two criterion ids does not move.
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
use models::{Engine, Scenario};
use mujoco_model::MujocoEngine;
use mujoco_rs::prelude::MjModel;
use rapier_model::RapierEngine;

fn engines(c: &mut Criterion<ThreadCpuTime>) {
    let scenario = benches::scenario(BENCH_DT);
    let steps = scenario.steps();
    benches::check_raw_matches_harness(&scenario);

    let mut group = c.benchmark_group("engines");
    group
        .sample_size(15)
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
    paired_ratios(&scenario);
}

/// The harness-to-raw ratios (and RK4 against raw MuJoCo) once more, from
/// paired runs (see [`common::paired_ratio`]): printed, not asserted.
fn paired_ratios(scenario: &Scenario) {
    const PAIRS: usize = 30;
    let rapier = RapierEngine::default();
    let mujoco = MujocoEngine::default();
    let model = benches::mujoco_model(scenario);
    let rapier_ratio = common::paired_ratio(
        PAIRS,
        || harness_run(&rapier, scenario),
        || raw_rapier_run(scenario),
    );
    println!("paired ({PAIRS} pairs): rapier/harness / rapier/raw = {rapier_ratio}");
    let mujoco_ratio = common::paired_ratio(
        PAIRS,
        || harness_run(&mujoco, scenario),
        || raw_mujoco_run(scenario, &model),
    );
    println!("paired ({PAIRS} pairs): mujoco/harness / mujoco/raw = {mujoco_ratio}");
    let rk4_ratio = common::paired_ratio(
        PAIRS,
        || harness_run(&Rk4Engine, scenario),
        || raw_mujoco_run(scenario, &model),
    );
    println!("paired ({PAIRS} pairs): analytic/rk4 / mujoco/raw = {rk4_ratio}");
}

/// A started harness run; calling it takes all the scenario's steps.
fn harness_run<'a>(engine: &'a dyn Engine, scenario: &'a Scenario) -> impl FnMut() + 'a {
    let mut sim = benches::start(engine, scenario);
    let steps = scenario.steps();
    move || sim.advance(steps).expect("the run completes")
}

fn raw_rapier_run(scenario: &Scenario) -> impl FnMut() {
    let mut sim = RawRapier::new(scenario);
    let steps = scenario.steps();
    move || sim.run(steps)
}

fn raw_mujoco_run(scenario: &Scenario, model: &MjModel) -> impl FnMut() {
    let mut sim = RawMujoco::new(scenario, model.clone());
    let steps = scenario.steps();
    move || sim.run(steps)
}

criterion_group! {
    name = benches;
    config = common::cpu_criterion();
    targets = engines
}
criterion_main!(benches);
