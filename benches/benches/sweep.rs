//! `cargo bench -p benches --bench sweep`: sweep throughput per engine.
//!
//! Group `sweep`, ids `<engine>/1-thread` and `<engine>/2-threads`: the
//! cells of a fixed sweep (heading control from θ0 = 0.5, the gain k on 8
//! values from 2 to 9, 2 s at dt = 1e-3: 16,000 steps in all) run and
//! summed up as `landfish sweep` does each cell of one engine (the run,
//! then its figures), spread by rayon over a pool of one or two threads.
//! Criterion's throughput is in cells; steps per second are 2,000 × that.
//! Wall time, since the two-thread speed-up is the point.

use std::time::Duration;

use criterion::{
    criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput,
};
use rayon::prelude::*;

mod common;

use analytic::{AdaptiveEngine, Rk4Engine};
use compare::figures::RunFigures;
use models::{Engine, Sweep};
use mujoco_model::MujocoEngine;
use rapier_model::{RapierEngine, RapierImpulseEngine};

const SPEC: &str = r#"
name = "bench"
base = "heading-k5"
set = { duration = 2.0 }
[[axes]]
key = "control.k"
from = 2.0
to = 9.0
steps = 8
"#;

fn engines() -> Vec<Box<dyn Engine>> {
    vec![
        Box::new(Rk4Engine),
        Box::new(AdaptiveEngine::default()),
        Box::new(RapierEngine::default()),
        Box::new(RapierImpulseEngine::default()),
        Box::new(MujocoEngine::default()),
    ]
}

fn sweep(c: &mut Criterion) {
    let spec = Sweep::from_toml(SPEC, "bench spec").expect("the bench spec is valid");
    let mut group = c.benchmark_group("sweep");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .throughput(Throughput::Elements(spec.cells.len() as u64));
    for engine in engines() {
        for (pool, label) in common::thread_pools() {
            group.bench_function(BenchmarkId::new(engine.name(), label), |b| {
                b.iter(|| {
                    pool.install(|| {
                        spec.cells
                            .par_iter()
                            .map(|cell| {
                                let run = models::run(engine.as_ref(), &cell.scenario)
                                    .expect("the cell runs");
                                RunFigures::of(&run, &cell.scenario).final_theta
                            })
                            .sum::<f64>()
                    })
                })
            });
        }
    }
    group.finish();
}

criterion_group! {
    name = wall;
    config = common::wall_criterion();
    targets = sweep
}
criterion_main!(wall);
