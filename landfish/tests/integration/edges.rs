//! Values at the edge, through the real binary on every engine: φ0 = π,
//! parameters from 1e-6 to 1e6 and beyond f64's reach, very long runs,
//! steps that do not divide the duration, huge sample counts.
//!
//! Each run must either work (exit 0, finite CSV, nothing on stderr) or fail
//! with one line: exit 2 naming the field for bad input, exit 1 naming the
//! engine for a model an engine cannot build or keep on its constraint.
//! Never a panic, a signal or a hang: every run has a timeout, and bad input
//! must be refused within `FAIL_FAST`.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const ENGINES: [&str; 5] = [
    "analytic",
    "analytic-adaptive",
    "rapier",
    "rapier-impulse",
    "mujoco",
];
/// The two analytic engines integrate the reduced equations, which scale
/// with the parameters: they must run every finite case validation accepts
/// in the parameter range tested here.
const ANALYTIC: [&str; 2] = ["analytic", "analytic-adaptive"];
/// Longest any run here may take (the slowest measured, 20 s of rapier with
/// 20001 rows, takes about 2 s alone on this 2-core machine).
const TIMEOUT: Duration = Duration::from_secs(60);
/// Bad input is refused before any engine steps: measured in milliseconds.
const FAIL_FAST: Duration = Duration::from_secs(5);

const SINE: &str = include_str!("../../../models/scenarios/sine.toml");
const LOCKED: &str = include_str!("../../../models/scenarios/locked.toml");

struct Outcome {
    label: String,
    code: Option<i32>,
    stdout: String,
    stderr: String,
    elapsed: Duration,
}

/// Runs `landfish run --engine <engine> <args>` with its output in files
/// (no pipe to fill), killing it after `TIMEOUT`.
fn run(dir: &Path, engine: &str, args: &[&str]) -> Outcome {
    let label = format!("--engine {engine} {}", args.join(" "));
    let (out_path, err_path) = (
        dir.join(format!("{engine}.out")),
        dir.join(format!("{engine}.err")),
    );
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_landfish"))
        .args(["run", "--engine", engine])
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::from(File::create(&out_path).unwrap()))
        .stderr(Stdio::from(File::create(&err_path).unwrap()))
        .spawn()
        .expect("the landfish binary runs");
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > TIMEOUT {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("{label}: still running after {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let elapsed = start.elapsed();
    Outcome {
        label,
        code: status.code(),
        stdout: std::fs::read_to_string(out_path).unwrap(),
        stderr: std::fs::read_to_string(err_path).unwrap(),
        elapsed,
    }
}

impl Outcome {
    fn never_panics(&self) {
        assert!(
            self.code.is_some(),
            "{}: killed by a signal; stderr: {}",
            self.label,
            self.stderr
        );
        assert!(
            !self.stderr.contains("panicked"),
            "{}: {}",
            self.label,
            self.stderr
        );
    }

    /// Exit 0, nothing on stderr, a CSV of `rows` rows of finite numbers.
    fn works(&self, rows: usize) {
        self.never_panics();
        assert_eq!(
            self.code,
            Some(0),
            "{}: exit {:?}: {}",
            self.label,
            self.code,
            self.stderr
        );
        assert!(
            self.stderr.is_empty(),
            "{}: stderr: {}",
            self.label,
            self.stderr
        );
        let mut lines = self.stdout.lines();
        let header = lines.next().unwrap_or_default();
        assert!(header.starts_with("t,x,y,"), "{}", self.label);
        let tau = header.split(',').position(|c| c == "tau");
        let mut count = 0;
        for line in lines {
            count += 1;
            for (column, value) in line.split(',').enumerate() {
                // Engines that apply torque per step have none at t = 0.
                if value.is_empty() && count == 1 && Some(column) == tau {
                    continue;
                }
                let v: f64 = value
                    .parse()
                    .unwrap_or_else(|_| panic!("{}: `{value}`", self.label));
                assert!(v.is_finite(), "{}: non-finite value in {line}", self.label);
            }
        }
        assert_eq!(count, rows, "{}: rows", self.label);
    }

    /// Exit `code`, one line on stderr containing `needle`, no output.
    fn fails(&self, code: i32, needle: &str) {
        self.never_panics();
        assert_eq!(
            self.code,
            Some(code),
            "{}: exit {:?}: {}",
            self.label,
            self.code,
            self.stderr
        );
        assert_eq!(
            self.stderr.trim_end().lines().count(),
            1,
            "{}: not one line: {}",
            self.label,
            self.stderr
        );
        assert!(
            self.stderr.starts_with("landfish: ") && self.stderr.contains(needle),
            "{}: `{needle}` not in: {}",
            self.label,
            self.stderr
        );
        assert!(self.stdout.is_empty(), "{}: wrote to stdout", self.label);
    }

    /// Bad input: exit 2 naming `field`, and at once.
    fn refuses(&self, field: &str) {
        self.fails(2, &format!("{field}: "));
        assert!(
            self.elapsed < FAIL_FAST,
            "{}: took {:?}",
            self.label,
            self.elapsed
        );
    }

    /// Works, or the engine cannot run this model: exit 1 naming it.
    fn works_or_engine_fails(&self, engine: &str, rows: usize) {
        if self.code == Some(0) {
            self.works(rows);
        } else {
            self.fails(1, &format!("landfish: {engine}"));
        }
    }
}

/// `text` with `key = <old>` lines replaced: (key, new value) pairs; the
/// first line starting with `key =` is changed.
fn edit(text: &str, changes: &[(&str, &str)]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for (key, value) in changes {
        let line = lines
            .iter_mut()
            .find(|l| l.starts_with(&format!("{key} =")))
            .unwrap_or_else(|| panic!("no `{key}` in the scenario"));
        *line = format!("{key} = {value}");
    }
    lines.join("\n") + "\n"
}

fn scenario_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Rows of a 2 s run sampled every 0.01 s.
const ROWS_2S: usize = 201;

#[test]
fn head_at_pi_works_on_every_engine() {
    let dir = tempfile::tempdir().unwrap();
    let pi = "3.141592653589793";
    // The open-loop gait about φ0 = π, and the head locked folded back
    // (c1 = aM − b·m_h = 1 > 0).
    let sine = scenario_file(dir.path(), "sine-pi", &edit(SINE, &[("phi", pi)]));
    let locked = scenario_file(dir.path(), "locked-pi", &edit(LOCKED, &[("phi", pi)]));
    for engine in ENGINES {
        for file in [&sine, &locked] {
            let file = file.to_str().unwrap();
            run(dir.path(), engine, &["--scenario", file, "--duration", "2"]).works(ROWS_2S);
        }
    }
}

/// Sets of parameters scaled to `value`, each with a name for messages.
fn scaled(value: &str) -> Vec<(String, Vec<(&'static str, String)>)> {
    let sets: [(&str, &[&'static str]); 4] = [
        ("masses", &["m_t", "m_h"]),
        ("lengths", &["a", "b"]),
        ("inertias", &["i_t", "i_h"]),
        ("all", &["m_t", "m_h", "i_t", "i_h", "a", "b"]),
    ];
    sets.iter()
        .map(|(name, keys)| {
            let changes = keys.iter().map(|k| (*k, value.to_string())).collect();
            (format!("{name}-{value}"), changes)
        })
        .collect()
}

fn extreme_parameters(value: &str) {
    let dir = tempfile::tempdir().unwrap();
    for (name, changes) in scaled(value) {
        let changes: Vec<(&str, &str)> = changes.iter().map(|(k, v)| (*k, v.as_str())).collect();
        let file = scenario_file(dir.path(), &name, &edit(SINE, &changes));
        let file = file.to_str().unwrap();
        for engine in ENGINES {
            let o = run(dir.path(), engine, &["--scenario", file, "--duration", "2"]);
            if ANALYTIC.contains(&engine) {
                o.works(ROWS_2S);
            } else {
                o.works_or_engine_fails(engine, ROWS_2S);
            }
        }
    }
}

#[test]
fn tiny_parameters_work_or_fail_in_one_line() {
    extreme_parameters("1e-6");
}

#[test]
fn huge_parameters_work_or_fail_in_one_line() {
    extreme_parameters("1e6");
}

#[test]
fn parameters_beyond_f64_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for value in ["1e300", "1e-300"] {
        let changes: Vec<(&str, &str)> = ["m_t", "m_h", "i_t", "i_h", "a", "b"]
            .iter()
            .map(|k| (*k, value))
            .collect();
        let file = scenario_file(dir.path(), value, &edit(SINE, &changes));
        for engine in ENGINES {
            run(dir.path(), engine, &["--scenario", file.to_str().unwrap()]).refuses("initial");
        }
    }
}

#[test]
fn very_long_runs_are_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    for engine in ENGINES {
        for args in [
            &["--duration", "1e9"][..],
            &["--duration", "1e300"],
            // 2e8 steps: minutes to hours of stepping.
            &["--duration", "2e5", "--sample", "100"],
            // A mistyped dt: 2e9 steps, hours on any engine.
            &["--dt", "1e-8"],
        ] {
            let mut all = vec!["--scenario", "sine"];
            all.extend_from_slice(args);
            run(dir.path(), engine, &all).refuses("duration");
        }
    }
}

#[test]
fn one_huge_step_fails_in_one_line() {
    // A single step of 1e9 s is valid input; no engine can take it.
    let dir = tempfile::tempdir().unwrap();
    for engine in ENGINES {
        let args = [
            "--scenario",
            "sine",
            "--duration",
            "1e9",
            "--dt",
            "1e9",
            "--sample",
            "1e9",
        ];
        run(dir.path(), engine, &args).works_or_engine_fails(engine, 2);
    }
}

#[test]
fn steps_that_do_not_divide_the_duration_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for engine in ENGINES {
        for (args, field) in [
            (&["--duration", "2.0005"][..], "duration"),
            (&["--dt", "0.0007"], "duration"),
            (&["--sample", "0.0105"], "sample"),
            (
                &["--dt", "0.003", "--duration", "2", "--sample", "0.003"],
                "duration",
            ),
        ] {
            let mut all = vec!["--scenario", "sine"];
            all.extend_from_slice(args);
            run(dir.path(), engine, &all).refuses(field);
        }
        // 0.35 / 0.001 is 349.99999999999994 in binary: a whole 350 steps,
        // with rows up to t = 350 dt.
        let args = [
            "--scenario",
            "sine",
            "--duration",
            "0.35",
            "--sample",
            "0.05",
        ];
        let o = run(dir.path(), engine, &args);
        o.works(8);
        let last_t: f64 = o
            .stdout
            .lines()
            .last()
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(last_t, 350.0 * 0.001, "{}", o.label);
    }
}

#[test]
fn huge_sample_counts_work_or_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for engine in ENGINES {
        for args in [
            // A sample shorter than the step.
            &["--sample", "1e-6"][..],
            // 1e8 and 2e7 rows: gigabytes of CSV.
            &["--duration", "1e5", "--sample", "0.001"],
            &["--duration", "2e4", "--sample", "0.001"],
        ] {
            let mut all = vec!["--scenario", "sine"];
            all.extend_from_slice(args);
            run(dir.path(), engine, &all).refuses("sample");
        }
        // A row every step for the figure's 20 s.
        run(
            dir.path(),
            engine,
            &["--scenario", "sine", "--sample", "0.001"],
        )
        .works(20_001);
    }
}
