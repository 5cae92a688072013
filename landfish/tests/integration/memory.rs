//! Memory does not grow with a run's length: the real binary's peak
//! resident set, from the kernel's accounting of that one child process.

use std::process::{Command, Stdio};

/// Runs the release binary with `args`, output discarded, and returns its
/// exit status and peak resident set (bytes).
// The child is reaped by wait4 below, which std's wait cannot replace: it
// alone gives that one child's resource usage.
#[allow(clippy::zombie_processes)]
fn peak_rss(args: &[&str]) -> (i32, u64) {
    let child = Command::new(env!("CARGO_BIN_EXE_landfish"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts");
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value for wait4 to fill in.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `pid` is our own child, not yet waited for; wait4 reaps it
    // and fills `status` and `usage`, both valid for writes.
    let waited = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(waited, pid, "wait4: {}", std::io::Error::last_os_error());
    // Linux reports ru_maxrss in kilobytes.
    (libc::WEXITSTATUS(status), usage.ru_maxrss as u64 * 1024)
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
