//! `cargo bench --bench scaling`: the speed half of the speed–accuracy
//! plot, and what the second core buys.
//!
//! - group `scaling`, ids `<engine>/<dt>`: one simulated second of `sine`
//!   through the harness (`advance` of all 1/dt steps; `Engine::start` is
//!   set-up, untimed) at the convergence studies' dts
//!   (`compare::convergence::DEFAULT_DTS`: 5e-3 … 2.5e-4 s), so each
//!   iteration is the cost per simulated second. `analytic-adaptive`
//!   (DOP853, 1e-10) does not step at dt: it is the flat line.
//! - group `parallel`, ids `<engine>/1-thread` and `<engine>/2-threads`:
//!   eight independent full runs (start included, as in `compare` and
//!   `report`) of one simulated second at dt = 1e-3, spread by rayon over a
//!   pool of one or of two threads. The ratio is the two-core speed-up.
//!
//! `scaling` is timed on the bench thread's CPU time (see `common`: the
//! machine is shared), `parallel` on wall time, which is its point.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, SamplingMode};
use rayon::prelude::*;

mod common;
use common::ThreadCpuTime;

use analytic::{AdaptiveEngine, Rk4Engine};
use benches::BENCH_DT;
use compare::convergence::DEFAULT_DTS as SCALING_DTS;
use models::Engine;
use mujoco_model::MujocoEngine;
use rapier_model::{RapierEngine, RapierImpulseEngine};

/// Independent runs per iteration of the `parallel` group.
const RUNS: usize = 8;

fn engines() -> Vec<Box<dyn Engine>> {
    vec![
        Box::new(Rk4Engine),
        Box::new(AdaptiveEngine {
            rtol: 1e-10,
            atol: 1e-10,
        }),
        Box::new(RapierEngine::default()),
        Box::new(RapierImpulseEngine::default()),
        Box::new(MujocoEngine::default()),
    ]
}

fn scaling(c: &mut Criterion<ThreadCpuTime>) {
    let mut group = c.benchmark_group("scaling");
    // Flat sampling: ten samples of equal iteration counts, so a 60 ms
    // iteration (rapier at dt = 2.5e-4) costs ten runs, not the 55 that
    // linear sampling's 1 + 2 + ... + 10 takes.
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    for engine in engines() {
        for dt in SCALING_DTS {
            let scenario = benches::scenario(dt);
            let steps = scenario.steps();
            group.bench_with_input(BenchmarkId::new(engine.name(), dt), &dt, |b, _| {
                b.iter_batched_ref(
                    || benches::start(engine.as_ref(), &scenario),
                    |sim| sim.advance(steps).expect("the run completes"),
                    BatchSize::SmallInput,
                )
            });
        }
    }
    group.finish();
}

fn parallel(c: &mut Criterion) {
    let scenario = benches::scenario(BENCH_DT);
    let mut group = c.benchmark_group("parallel");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for engine in engines() {
        for (pool, label) in common::thread_pools() {
            group.bench_function(BenchmarkId::new(engine.name(), label), |b| {
                b.iter(|| {
                    pool.install(|| {
                        (0..RUNS)
                            .into_par_iter()
                            .map(|_| benches::run_harness(engine.as_ref(), &scenario).x)
                            .sum::<f64>()
                    })
                })
            });
        }
    }
    group.finish();
}

criterion_group! {
    name = cpu;
    config = common::cpu_criterion();
    targets = scaling
}
criterion_group! {
    name = wall;
    config = common::wall_criterion();
    targets = parallel
}
criterion_main!(cpu, wall);
