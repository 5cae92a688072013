//! `cargo bench -p benches --bench fit`: `landfish fit` on a 20 s run.
//!
//! Group `fit`, ids `sine-20s/1-thread` and `sine-20s/2-threads`: the fit
//! of all six parameters (τ among the columns) to rapier's run of the
//! built-in `sine` (20 s, 20 windows of 1 s) with m_h × 1.02, at one step
//! (the run made once, outside the timing). Criterion's throughput is in
//! windows, so its elements per second are windows fitted per second.
//! Wall time, since the fit spreads its windows and its Jacobian's columns
//! over the pool.

use std::time::Duration;

use compare::fit::{self, Options};
use compare::mutant::{Mutant, Param};
use criterion::{
    criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput,
};
use rapier_model::RapierEngine;

mod common;

fn fit_bench(c: &mut Criterion) {
    let scenario = models::builtin("sine").expect("a built-in");
    let mutant = Mutant::new(
        Box::new(RapierEngine::default()),
        vec![(Param::MH, 1.02)],
        None,
    );
    let run = models::run(&mutant, &scenario).expect("rapier runs sine");
    let options = Options {
        params: Param::ALL.to_vec(),
        window: 1.0,
        torque: true,
        max_iterations: compare::fit::DEFAULT_MAX_ITERATIONS,
    };
    let windows = (scenario.duration / options.window).round() as u64;
    let mut group = c.benchmark_group("fit");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(20))
        .throughput(Throughput::Elements(windows));
    for (pool, label) in common::thread_pools() {
        group.bench_function(BenchmarkId::new("sine-20s", label), |b| {
            b.iter(|| {
                pool.install(|| {
                    fit::fit(&scenario, &run, &options)
                        .expect("the fit converges")
                        .identification
                        .estimates
                        .len()
                })
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = wall;
    config = common::wall_criterion();
    targets = fit_bench
}
criterion_main!(wall);
