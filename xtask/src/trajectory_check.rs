//! `cargo xtask test-trajectory`: `landfish compare --trajectory` on a
//! trajectory no project code produced. The exported MJCF of the built-in
//! `locked` is run in the official `mujoco` Python package from its
//! keyframe (xtask/python/mujoco_trajectory.py) and must agree with the
//! reference by MuJoCo's own gates (exit 0); the same landfish with m_h
//! 5 % larger, exported and run the same way, must not (exit 3).

use std::fs;
use std::path::Path;
use std::process::Command;

use anyhow::{bail, Context, Result};

/// The scenario, the parameter scaled and by how much.
const SCENARIO: &str = "locked";
const SCALED: (&str, f64) = ("m_h", 1.05);

pub fn run(root: &Path) -> Result<()> {
    let python = crate::python_env::ensure(root)?;
    crate::cargo(root, &["build", "--release", "--bin", "landfish"], &[])?;
    let landfish = root.join("target/release/landfish");
    let dir = root.join("target/trajectory-check");
    fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;

    let source = root.join(format!("models/scenarios/{SCENARIO}.toml"));
    let text =
        fs::read_to_string(&source).with_context(|| format!("cannot read {}", source.display()))?;
    let scaled_toml = dir.join("scaled.toml");
    fs::write(&scaled_toml, scaled(&text)?)
        .with_context(|| format!("cannot write {}", scaled_toml.display()))?;

    let mut failures = Vec::new();
    for (label, scenario, expected) in [
        ("as exported", SCENARIO.to_string(), 0),
        ("m_h × 1.05", scaled_toml.display().to_string(), 3),
    ] {
        let stem = if expected == 0 { "official" } else { "scaled" };
        let mjcf = dir.join(format!("{stem}.xml"));
        let csv = dir.join(format!("{stem}.csv"));
        let export = Command::new(&landfish)
            .args(["export-mjcf", "--scenario", &scenario, "--out"])
            .arg(&mjcf)
            .status()
            .context("cannot start landfish")?;
        if !export.success() {
            bail!("{label}: export-mjcf failed ({export})");
        }
        let simulated = Command::new(&python)
            .arg(root.join("xtask/python/mujoco_trajectory.py"))
            .arg(&mjcf)
            .args(["--duration", "20", "--sample", "0.01", "--out"])
            .arg(&csv)
            .status()
            .context("cannot start the venv's python")?;
        if !simulated.success() {
            bail!("{label}: the MuJoCo Python run failed ({simulated})");
        }
        let name = format!("python-mujoco-{stem}");
        let code = judge(
            &landfish,
            SCENARIO,
            &csv,
            &name,
            &["--like", "mujoco"],
            label,
        )?;
        if code != expected {
            failures.push(format!("{label}: exit {code}, expected {expected}"));
        }
    }
    if !failures.is_empty() {
        bail!("{}", failures.join("; "));
    }
    Ok(())
}

/// `landfish compare --scenario SCENARIO --trajectory CSV --name NAME
/// JUDGE…`, its output passed on; the exit code, also printed under `label`.
pub fn judge(
    landfish: &Path,
    scenario: &str,
    csv: &Path,
    name: &str,
    judge_by: &[&str],
    label: &str,
) -> Result<i32> {
    let compared = Command::new(landfish)
        .args(["compare", "--scenario", scenario, "--trajectory"])
        .arg(csv)
        .args(["--name", name])
        .args(judge_by)
        .output()
        .context("cannot start landfish")?;
    print!("{}", String::from_utf8_lossy(&compared.stdout));
    eprint!("{}", String::from_utf8_lossy(&compared.stderr));
    let code = compared.status.code().unwrap_or(-1);
    eprintln!("xtask: {label}: `landfish compare --trajectory` exited {code}");
    Ok(code)
}

/// The scenario text with `SCALED`'s parameter multiplied and a new name.
fn scaled(text: &str) -> Result<String> {
    let (param, factor) = SCALED;
    let mut found = false;
    let lines: Vec<String> = text
        .lines()
        .map(|line| {
            let key = line.split('=').next().unwrap_or("").trim();
            if key == param {
                if let Some(value) = line
                    .split('=')
                    .nth(1)
                    .and_then(|v| v.split('#').next())
                    .and_then(|v| v.trim().parse::<f64>().ok())
                {
                    found = true;
                    return format!("{param} = {}", value * factor);
                }
            }
            if key == "name" {
                return format!("name = \"{SCENARIO}-{param}-scaled\"");
            }
            line.to_string()
        })
        .collect();
    if !found {
        bail!("{SCENARIO}.toml has no `{param} = NUMBER` line to scale");
    }
    Ok(lines.join("\n") + "\n")
}
