//! What the bench targets share. The clock the single-threaded benches
//! measure with: the CPU time of the
//! calling thread (`CLOCK_THREAD_CPUTIME_ID`), in ns.
//!
//! This machine's two cores are shared with other builds and test runs;
//! wall time then counts the time a bench thread waits for a core, which
//! made harness/raw ratios of identical work swing by ±30 %. A thread's
//! CPU time leaves that out (cache sharing with the other core stays). The
//! `parallel` group, whose point is wall time over two threads, keeps
//! criterion's wall clock. [`paired_ratio`] times two computations in
//! alternating pairs on the same clock, for ratios that a load change
//! between two criterion ids would move.

// Shared by the bench targets, each of which uses a part of it.
#![allow(dead_code)]

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{Criterion, Throughput};

/// CPU time of the calling thread.
pub struct ThreadCpuTime;

fn thread_cpu_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid clock id and a valid out-pointer.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "CLOCK_THREAD_CPUTIME_ID is available on Linux");
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = u64;

    fn start(&self) -> u64 {
        thread_cpu_ns()
    }

    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns() - start
    }

    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }

    fn zero(&self) -> u64 {
        0
    }

    fn to_f64(&self, value: &u64) -> f64 {
        *value as f64
    }

    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuTimeFormatter
    }
}

/// Times as criterion formats wall time; throughput as elements (steps)
/// per CPU second.
struct CpuTimeFormatter;

impl ValueFormatter for CpuTimeFormatter {
    fn scale_values(&self, typical_ns: f64, values: &mut [f64]) -> &'static str {
        let (factor, unit) = if typical_ns < 1e3 {
            (1.0, "ns")
        } else if typical_ns < 1e6 {
            (1e-3, "µs")
        } else if typical_ns < 1e9 {
            (1e-6, "ms")
        } else {
            (1e-9, "s")
        };
        values.iter_mut().for_each(|v| *v *= factor);
        unit
    }

    fn scale_throughputs(
        &self,
        typical_ns: f64,
        throughput: &Throughput,
        values: &mut [f64],
    ) -> &'static str {
        let count = match *throughput {
            Throughput::Bytes(n)
            | Throughput::BytesDecimal(n)
            | Throughput::Elements(n)
            | Throughput::Bits(n) => n as f64,
        };
        let per_second = count * 1e9 / typical_ns;
        let (denominator, unit) = if per_second < 1e3 {
            (1.0, " elem/s")
        } else if per_second < 1e6 {
            (1e3, "Kelem/s")
        } else {
            (1e6, "Melem/s")
        };
        values
            .iter_mut()
            .for_each(|v| *v = count * 1e9 / *v / denominator);
        unit
    }

    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

/// Bootstrap resamples per benchmark. Criterion's default, 100 000, spent
/// most of a bench run's time in the analysis and its plots (kernel density
/// estimates of each bootstrap distribution); 10 000 leaves the confidence
/// intervals of these short runs unchanged to the digits reported.
const RESAMPLES: usize = 10_000;

/// Criterion with the thread CPU clock, configured from the command line.
pub fn cpu_criterion() -> Criterion<ThreadCpuTime> {
    Criterion::default()
        .with_measurement(ThreadCpuTime)
        .nresamples(RESAMPLES)
        .configure_from_args()
}

/// Criterion with its wall clock, configured from the command line.
pub fn wall_criterion() -> Criterion {
    Criterion::default()
        .nresamples(RESAMPLES)
        .configure_from_args()
}

/// Median and quartiles of the ratio `a / b` of thread CPU times, from
/// `pairs` back-to-back runs of `a` and `b` (alternating which goes first).
///
/// Criterion times one id after another, so a change in the machine's load
/// between two ids (this machine is shared) moves their ratio; timing the
/// two in pairs, each pair within milliseconds, cancels slow drifts. Each
/// closure sets up untimed and returns the timed part.
pub fn paired_ratio<A, B>(
    pairs: usize,
    mut a: impl FnMut() -> A,
    mut b: impl FnMut() -> B,
) -> Quartiles
where
    A: FnMut(),
    B: FnMut(),
{
    let time = |f: &mut dyn FnMut()| {
        let start = thread_cpu_ns();
        f();
        (thread_cpu_ns() - start) as f64
    };
    let mut ratios: Vec<f64> = (0..pairs)
        .map(|i| {
            let (mut run_a, mut run_b) = (a(), b());
            if i % 2 == 0 {
                let ta = time(&mut run_a);
                ta / time(&mut run_b)
            } else {
                let tb = time(&mut run_b);
                time(&mut run_a) / tb
            }
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    let at = |q: f64| ratios[((ratios.len() - 1) as f64 * q).round() as usize];
    Quartiles {
        q1: at(0.25),
        median: at(0.5),
        q3: at(0.75),
    }
}

/// Quartiles of a sample.
#[derive(Debug, Clone, Copy)]
pub struct Quartiles {
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
}

impl std::fmt::Display for Quartiles {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.3} (quartiles {:.3}–{:.3})",
            self.median, self.q1, self.q3
        )
    }
}

/// A rayon pool of one thread and one of two, with their bench-id labels:
/// what the wall-time groups compare for the two-core speed-up.
pub fn thread_pools() -> [(rayon::ThreadPool, &'static str); 2] {
    [(1, "1-thread"), (2, "2-threads")].map(|(threads, label)| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        (pool, label)
    })
}
