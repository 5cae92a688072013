//! `cargo xtask test-mjx`: the `mjx` export verified in MJX itself. For
//! `locked`, `sine` and the closed loop `heading-k5`, `landfish export-mjcf
//! --target mjx --ctrl-trace` writes the file and the command of every
//! MuJoCo step (in closed loop, the command MuJoCo's own states gave); MJX
//! (JAX on the CPU, 64-bit) replays it from the keyframe
//! (xtask/python/mjx_trajectory.py). Two checks:
//!
//! - `landfish compare --trajectory --tolerance 1e-3` (the open-loop target,
//!   × the amplification in closed loop) must accept the run against the
//!   reference;
//! - MJX must reproduce the official MuJoCo package's replay of the same
//!   file and trace (xtask/python/mujoco_trajectory.py) to
//!   [`REPLAY_TOLERANCE`]: the file means the same to both simulators.
//!
//! The agreement is printed for docs/mujoco-model.md's MJX table. `cargo xtask report`
//! puts the same replays into the report ([`report_args`]).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

const SCENARIOS: [&str; 3] = ["locked", "sine", "heading-k5"];
/// The project's open-loop target at dt = 1e-3 (MuJoCo's stated agreement).
const TOLERANCE: &str = "1e-3";
/// The largest |Δx|, |Δy|, |Δθ|, |Δφ| allowed between MJX's replay and
/// MuJoCo's of one file and trace. Measured: 1.1e-9 (locked), 4.1e-11
/// (sine), 6.6e-10 (heading-k5, 40 s of closed loop). The `mujoco` export,
/// whose noslip pass MJX ignores, replayed alike on heading-k5 differs by
/// 1.0e-3 in θ and 3.4e-2 in y: a file MJX reads otherwise than MuJoCo
/// exceeds this by three orders of magnitude.
const REPLAY_TOLERANCE: f64 = 1e-6;

pub fn run(root: &Path) -> Result<()> {
    let python = crate::python_env::ensure(root)?;
    crate::cargo(root, &["build", "--release", "--bin", "landfish"], &[])?;
    let landfish = root.join("target/release/landfish");
    let dir = root.join("target/mjx-check");
    let mut failures = Vec::new();
    for scenario in SCENARIOS {
        let run = replay(root, &python, &landfish, &dir, scenario)?;
        match mujoco_replay(root, &python, &dir, scenario)
            .and_then(|mujoco| max_apart(&run, &mujoco))
        {
            Ok(apart) => {
                eprintln!(
                    "xtask: {scenario}: MJX against MuJoCo, the same file and trace: max |Δx| {:.2e}, |Δy| {:.2e}, |Δθ| {:.2e}, |Δφ| {:.2e} (limit {REPLAY_TOLERANCE:e})",
                    apart[0], apart[1], apart[2], apart[3]
                );
                if !apart.iter().all(|d| *d <= REPLAY_TOLERANCE) {
                    let worst = apart
                        .iter()
                        .fold(0.0, |m: f64, d| if d.is_nan() || *d > m { *d } else { m });
                    failures.push(format!(
                        "{scenario}: MJX's replay departs from MuJoCo's by {worst:.2e} (limit {REPLAY_TOLERANCE:e})"
                    ));
                }
            }
            Err(e) => failures.push(format!("{scenario}: {e:#}")),
        }
        let label = format!("{scenario} in MJX");
        let name = format!("mjx-{scenario}");
        let code = crate::trajectory_check::judge(
            &landfish,
            scenario,
            &run,
            &name,
            &["--tolerance", TOLERANCE],
            &label,
        )?;
        if code != 0 {
            failures.push(format!("{scenario}: exit {code}, expected 0"));
        }
    }
    if !failures.is_empty() {
        bail!("{}", failures.join("; "));
    }
    Ok(())
}

/// The report's MJX rows: every scenario of [`SCENARIOS`] replayed in MJX into
/// `target/mjx-report`, as `landfish report` arguments that put each beside
/// the engines of its scenario, judged by the open-loop target.
pub fn report_args(root: &Path) -> Result<Vec<String>> {
    let python = crate::python_env::ensure(root)?;
    crate::cargo(root, &["build", "--release", "--bin", "landfish"], &[])?;
    let landfish = root.join("target/release/landfish");
    let dir = root.join("target/mjx-report");
    let mut args = Vec::new();
    for scenario in SCENARIOS {
        let run = replay(root, &python, &landfish, &dir, scenario)?;
        args.push("--trajectory".to_string());
        args.push(format!("{scenario}:mjx={}", run.display()));
    }
    args.extend(["--tolerance".to_string(), TOLERANCE.to_string()]);
    Ok(args)
}

/// The official MuJoCo package's replay of the file and trace [`replay`]
/// wrote for `scenario`; the path of its CSV.
fn mujoco_replay(root: &Path, python: &Path, dir: &Path, scenario: &str) -> Result<PathBuf> {
    let file = |ext: &str| dir.join(format!("{scenario}.{ext}"));
    let run = file("mujoco.csv");
    let status = Command::new(python)
        .arg(root.join("xtask/python/mujoco_trajectory.py"))
        .arg(file("xml"))
        .arg("--trace")
        .arg(file("ctrl.csv"))
        .args(["--sample", "0.01", "--out"])
        .arg(&run)
        .status()
        .context("cannot start the venv's python")?;
    if !status.success() {
        bail!("{scenario}: the MuJoCo replay failed ({status})");
    }
    Ok(run)
}

/// The largest |Δx|, |Δy|, |Δθ|, |Δφ| between two replays' CSVs, row by row.
///
/// Read by hand rather than with a CSV crate: both files are written by the
/// scripts beside this, a header and rows of plain numbers.
fn max_apart(a: &Path, b: &Path) -> Result<[f64; 4]> {
    let read = |path: &Path| -> Result<Vec<[f64; 4]>> {
        let text =
            fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let column = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .with_context(|| format!("{}: no column {name}", path.display()))
        };
        let columns = [column("x")?, column("y")?, column("theta")?, column("phi")?];
        lines
            .map(|line| {
                let fields: Vec<&str> = line.split(',').collect();
                let mut row = [0.0; 4];
                for (value, &c) in row.iter_mut().zip(&columns) {
                    *value = fields
                        .get(c)
                        .and_then(|f| f.parse().ok())
                        .with_context(|| format!("{}: bad row `{line}`", path.display()))?;
                }
                Ok(row)
            })
            .collect()
    };
    let (a_rows, b_rows) = (read(a)?, read(b)?);
    if a_rows.len() != b_rows.len() {
        bail!(
            "{} has {} rows, {} has {}",
            a.display(),
            a_rows.len(),
            b.display(),
            b_rows.len()
        );
    }
    let mut apart = [0.0f64; 4];
    for (ra, rb) in a_rows.iter().zip(&b_rows) {
        for (m, (x, y)) in apart.iter_mut().zip(ra.iter().zip(rb)) {
            // A NaN is kept (`f64::max` would drop it) and fails the check.
            let d = (x - y).abs();
            if d.is_nan() || d > *m {
                *m = d;
            }
        }
    }
    Ok(apart)
}

/// `scenario` exported for MJX with its ctrl trace into `dir` and replayed
/// in MJX; the path of the replay's CSV.
fn replay(
    root: &Path,
    python: &Path,
    landfish: &Path,
    dir: &Path,
    scenario: &str,
) -> Result<PathBuf> {
    fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let file = |ext: &str| dir.join(format!("{scenario}.{ext}"));
    let (mjcf, trace, run) = (file("xml"), file("ctrl.csv"), file("csv"));
    let export = Command::new(landfish)
        .args([
            "export-mjcf",
            "--scenario",
            scenario,
            "--target",
            "mjx",
            "--out",
        ])
        .arg(&mjcf)
        .arg("--ctrl-trace")
        .arg(&trace)
        .status()
        .context("cannot start landfish")?;
    if !export.success() {
        bail!("{scenario}: export-mjcf failed ({export})");
    }
    let replay = Command::new(python)
        .arg(root.join("xtask/python/mjx_trajectory.py"))
        .arg(&mjcf)
        .arg("--trace")
        .arg(&trace)
        .args(["--sample", "0.01", "--out"])
        .arg(&run)
        .status()
        .context("cannot start the venv's python")?;
    if !replay.success() {
        bail!("{scenario}: the MJX replay failed ({replay})");
    }
    Ok(run)
}
