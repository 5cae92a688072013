//! Determinism: the same scenario on the same engine gives a bit-identical
//! CSV on every run, through the real binary (separate processes, so any
//! per-process randomness such as hash seeds or thread scheduling would
//! show).

use std::process::Command;

/// The CSV of `landfish run --engine <engine> --scenario <scenario>
/// --duration 2`, which must succeed.
fn csv(engine: &str, scenario: &str) -> Vec<u8> {
    let o = Command::new(env!("CARGO_BIN_EXE_landfish"))
        .args(["run", "--engine", engine, "--scenario", scenario])
        .args(["--duration", "2"])
        .output()
        .expect("the landfish binary runs");
    assert!(
        o.status.success(),
        "{engine} on {scenario}: exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    // One header and a row per 0.01 s from 0 to 2 s.
    assert_eq!(o.stdout.iter().filter(|&&b| b == b'\n').count(), 202);
    o.stdout
}

/// Three runs of each scenario: an open-loop gait and a closed-loop
/// controller, whose feedback would amplify any difference.
fn assert_deterministic(engine: &str) {
    for scenario in ["sine", "heading-k5"] {
        let first = csv(engine, scenario);
        for run in 2..=3 {
            let again = csv(engine, scenario);
            if again != first {
                let (a, b) = (
                    String::from_utf8_lossy(&first),
                    String::from_utf8_lossy(&again),
                );
                let (line, (x, y)) = a
                    .lines()
                    .zip(b.lines())
                    .enumerate()
                    .find(|(_, (x, y))| x != y)
                    .expect("the CSVs differ in some line");
                panic!(
                    "{engine} on {scenario}: run {run} differs at line {}:\n{x}\n{y}",
                    line + 1
                );
            }
        }
    }
}

#[test]
fn analytic_is_deterministic() {
    assert_deterministic("analytic");
}

#[test]
fn analytic_adaptive_is_deterministic() {
    assert_deterministic("analytic-adaptive");
}

#[test]
fn rapier_is_deterministic() {
    assert_deterministic("rapier");
}

#[test]
fn rapier_impulse_is_deterministic() {
    assert_deterministic("rapier-impulse");
}

#[test]
fn mujoco_is_deterministic() {
    assert_deterministic("mujoco");
}
