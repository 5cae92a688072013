//! Memory does not grow with a run's length: the real binary's peak
//! resident set, from the kernel's high-water mark of its own address
//! space.

use std::process::{Command, Stdio};
use std::time::Duration;

/// Runs the release binary with `args`, output discarded, and returns its
/// exit status and peak resident set (bytes): the largest `VmHWM` of its
/// /proc status while it runs, polled every 2 ms. Not the rusage of
/// wait4: std spawns by vfork, and at exec Linux folds the high-water mark
/// of the mm the child shared with this test process into the child's
/// ru_maxrss, so that figure is this process's peak whenever other tests
/// here hold more (58 MB measured so, for a run of 7 MB). VmHWM belongs to
/// the child's own address space after exec and only grows, so the last
/// poll misses at most what it allocated in its final 2 ms.
fn peak_rss(args: &[&str]) -> (i32, u64) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_landfish"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts");
    let status_file = format!("/proc/{}/status", child.id());
    let mut peak = 0;
    loop {
        if let Ok(status) = std::fs::read_to_string(&status_file) {
            let kb = status
                .lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok());
            peak = peak.max(kb.unwrap_or(0) * 1024);
        }
        if let Some(status) = child.try_wait().expect("the child can be waited for") {
            // No reading is no measurement: a bound held by zero proves
            // nothing.
            assert!(peak > 0, "the child's VmHWM was never read");
            return (status.code().unwrap_or(-1), peak);
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}

const MB: u64 = 1_000_000;

#[test]
fn run_streams_its_rows_in_bounded_memory() {
    // 1e6 rows: held in memory they took 410 bytes a row (410 MB).
    let (code, peak) = peak_rss(&[
        "run",
        "--engine",
        "analytic",
        "--scenario",
        "sine",
        "--duration",
        "1000",
        "--sample",
        "0.001",
        "--out",
        "/dev/null",
    ]);
    assert_eq!(code, 0);
    // The target for any run; measured 6.5 MB at 2e6 rows.
    assert!(peak < 50 * MB, "peak {} MB", peak / MB);
}

#[test]
fn a_long_comparison_keeps_its_runs_on_disk_not_in_memory() {
    // 1e6 rows, above what a comparison keeps in memory: before, the
    // reference and the engine's run in memory peaked at 281 MB. Measured
    // now 32 MB: the start, plus the 24 bytes a row the work–energy balance
    // keeps. 100 MB stands 3× above that and 2.8× below the old peak.
    let (code, peak) = peak_rss(&[
        "compare",
        "--scenario",
        "locked",
        "--duration",
        "10000",
        "--sample",
        "0.01",
        "--engines",
        "analytic",
        "--no-refine",
    ]);
    assert_eq!(code, 0);
    assert!(peak < 100 * MB, "peak {} MB", peak / MB);
}
