//! The `landfish` binary as a user runs it: output format, and one clear
//! line and a non-zero exit for every kind of bad input.

use std::path::PathBuf;

use crate::common::{landfish, stderr};

/// Runs with bad input: exit code 2, one line on stderr containing `needle`,
/// nothing on stdout, and no panic.
fn assert_input_error(args: &[&str], needle: &str) {
    let o = landfish(args);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?}: exit {:?}, stderr {err}",
        o.status.code()
    );
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
    assert!(err.contains(needle), "{args:?}: `{needle}` not in: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(o.stdout.is_empty(), "{args:?}: wrote to stdout");
}

fn temp_dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temporary directory")
}

fn write_scenario(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const LOCKED: &str = include_str!("../../../models/scenarios/locked.toml");

#[test]
fn run_writes_the_documented_csv() {
    let o = landfish(&[
        "run",
        "--engine",
        "analytic",
        "--scenario",
        "locked",
        "--duration",
        "0.05",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("t,x,y,theta,phi,alpha,j_lt,j_rw"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // One row per 0.01 s from 0 to 0.05 inclusive.
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, vec![0.0, 0.01, 0.02, 0.03, 0.04, 0.05]);
    // The initial momenta come back through the maps.
    assert!((rows[0][6] + 1.0).abs() < 1e-14 && (rows[0][7] - 0.5).abs() < 1e-14);
    // At least 15 significant digits in every field.
    let first_value = text.lines().nth(2).unwrap().split(',').nth(1).unwrap();
    let mantissa = first_value
        .split('e')
        .next()
        .unwrap()
        .replace(['.', '-'], "");
    assert!(mantissa.len() >= 15, "{first_value}");
}

#[test]
fn run_writes_a_file_and_the_final_row_is_the_duration() {
    let dir = temp_dir();
    let out = dir.path().join("run.csv");
    let o = landfish(&[
        "run",
        "--scenario",
        "sine",
        "--duration",
        "0.035",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let text = std::fs::read_to_string(&out).unwrap();
    let last = text.lines().last().unwrap();
    assert_eq!(
        last.split(',').next().unwrap().parse::<f64>().unwrap(),
        0.035
    );
    // Only the output file is left behind: the temporary file was renamed.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn scenarios_lists_every_builtin_one_per_line() {
    let o = landfish(&["scenarios"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let names: Vec<&str> = text
        .lines()
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    assert_eq!(names, models::builtin_names());
}

#[test]
fn a_scenario_file_runs_like_the_builtin() {
    let dir = temp_dir();
    let path = write_scenario(&dir, "locked.toml", LOCKED);
    let a = landfish(&[
        "run",
        "--scenario",
        path.to_str().unwrap(),
        "--duration",
        "0.1",
    ]);
    let b = landfish(&["run", "--scenario", "locked", "--duration", "0.1"]);
    assert!(a.status.success());
    assert_eq!(a.stdout, b.stdout);
}

#[test]
fn bad_scenarios_are_named() {
    let dir = temp_dir();
    let cases = [
        (
            "unknown-key.toml",
            LOCKED.replace("b = 1.0", "b = 1.0\nc = 2.0"),
            "unknown field `c`",
        ),
        (
            "missing-key.toml",
            LOCKED.replace("sample = 0.01     # output interval, s\n", ""),
            "missing field `sample`",
        ),
        (
            "negative.toml",
            LOCKED.replace("m_h = 2.0", "m_h = -2.0"),
            "params.m_h",
        ),
        (
            "nan.toml",
            LOCKED.replace("i_t = 1.0", "i_t = nan"),
            "params.i_t",
        ),
        (
            "kind.toml",
            LOCKED.replace("kind = \"locked\"", "kind = \"spin\""),
            "spin",
        ),
        (
            "alpha.toml",
            LOCKED.replace("alpha = 0.0", "alpha = 1.0"),
            "initial.alpha",
        ),
        (
            "malformed.toml",
            "name = \"x\nduration = 1".to_string(),
            "line 1",
        ),
    ];
    for (file, text, needle) in cases {
        let path = write_scenario(&dir, file, &text);
        assert_input_error(&["run", "--scenario", path.to_str().unwrap()], needle);
    }
}

#[test]
fn bad_arguments_are_named() {
    assert_input_error(
        &["run", "--scenario", "no-such-scenario"],
        "no-such-scenario",
    );
    assert_input_error(
        &["run", "--scenario", "/no/such/file.toml"],
        "/no/such/file.toml",
    );
    assert_input_error(
        &["run", "--scenario", "locked", "--engine", "bullet"],
        "bullet",
    );
    assert_input_error(&["run", "--scenario", "locked", "--dt", "0"], "dt");
    assert_input_error(&["run", "--scenario", "locked", "--dt", "-1e-3"], "dt");
    assert_input_error(&["run", "--scenario", "locked", "--dt", "30"], "dt");
    assert_input_error(&["run", "--scenario", "locked", "--dt", "fast"], "--dt");
    assert_input_error(
        &["run", "--scenario", "locked", "--duration", "inf"],
        "duration",
    );
    assert_input_error(
        &["run", "--scenario", "locked", "--sample", "0.0015"],
        "sample",
    );
    assert_input_error(
        &[
            "run",
            "--scenario",
            "locked",
            "--out",
            "/no/such/dir/out.csv",
        ],
        "/no/such/dir",
    );
    assert_input_error(
        &["run", "--scenario", "locked", "--frobnicate"],
        "--frobnicate",
    );
    assert_input_error(&["run"], "--scenario");
}

#[test]
fn an_unwritable_output_fails_before_running_and_leaves_nothing() {
    let dir = temp_dir();
    assert_input_error(
        &[
            "run",
            "--scenario",
            "locked",
            "--out",
            dir.path().to_str().unwrap(),
        ],
        "directory",
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_diverging_run_names_the_time_and_the_variable() {
    // A heading gain of 1e12 /s² is valid input, but RK4 at dt = 1e-3 blows
    // up within the first sample interval. (Masses of 1e200, used here
    // before, now fail validation: their initial state is already NaN.)
    let dir = temp_dir();
    let text =
        include_str!("../../../models/scenarios/heading-k5.toml").replace("k = 5.0", "k = 1e12");
    let path = write_scenario(&dir, "stiff.toml", &text);
    let o = landfish(&["run", "--scenario", path.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("diverged at t = 0.01 s") && err.contains("NaN"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
}

/// A bare name is a built-in; where a file of that name stands in the
/// working directory too, the name is ambiguous and refused in one line.
#[test]
fn a_name_that_is_both_a_builtin_and_a_file_is_refused() {
    let dir = temp_dir();
    std::fs::write(dir.path().join("locked"), LOCKED).unwrap();
    let run = |scenario: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_landfish"))
            .current_dir(dir.path())
            .args(["run", "--scenario", scenario, "--duration", "0.1"])
            .output()
            .expect("the landfish binary runs")
    };
    let o = run("locked");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("both a built-in and a file"),
        "{}",
        stderr(&o)
    );
    assert_eq!(stderr(&o).trim().lines().count(), 1);
    let o = run("./locked");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}
