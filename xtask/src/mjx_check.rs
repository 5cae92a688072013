//! `cargo xtask test-mjx`: the `mjx` export verified in MJX itself. For
//! `locked` and `sine`, `landfish export-mjcf --target mjx --ctrl-trace`
//! writes the file and the command of every MuJoCo step; MJX (JAX on the
//! CPU, 64-bit) replays it from the keyframe (xtask/python/mjx_trajectory.py);
//! `landfish compare --trajectory --tolerance 1e-3` (the open-loop target)
//! must accept the run. The agreement is printed for the README's table.
//! `cargo xtask report` puts the same replays into the report
//! ([`report_args`]).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

const SCENARIOS: [&str; 2] = ["locked", "sine"];
/// The project's open-loop target at dt = 1e-3 (MuJoCo's stated agreement).
const TOLERANCE: &str = "1e-3";

pub fn run(root: &Path) -> Result<()> {
    let python = crate::python_env::ensure(root)?;
    crate::cargo(root, &["build", "--release", "--bin", "landfish"], &[])?;
    let landfish = root.join("target/release/landfish");
    let dir = root.join("target/mjx-check");
    let mut failures = Vec::new();
    for scenario in SCENARIOS {
        let run = replay(root, &python, &landfish, &dir, scenario)?;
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

/// The report's MJX rows: `locked` and `sine` replayed in MJX into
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
