//! The Python virtual environment the checks that need Python share:
//! `target/python-venv`, made with `python3 -m venv` and filled from PyPI
//! with the pinned versions of `xtask/python/requirements.txt`. Remade
//! when the requirements change (a copy of them is kept beside it).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

/// The environment's Python interpreter, made and filled if need be.
pub fn ensure(root: &Path) -> Result<PathBuf> {
    let venv = root.join("target/python-venv");
    let python = venv.join("bin/python");
    let wanted = root.join("xtask/python/requirements.txt");
    let requirements =
        fs::read_to_string(&wanted).with_context(|| format!("cannot read {}", wanted.display()))?;
    let installed = venv.join("requirements.installed");
    if python.exists() && fs::read_to_string(&installed).ok().as_deref() == Some(&requirements) {
        return Ok(python);
    }
    if venv.exists() {
        fs::remove_dir_all(&venv)
            .with_context(|| format!("cannot remove the stale {}", venv.display()))?;
    }
    eprintln!(
        "xtask: making {} with the pinned Python packages",
        venv.display()
    );
    run(
        Command::new("python3").args(["-m", "venv"]).arg(&venv),
        "python3 -m venv",
    )?;
    run(
        Command::new(&python)
            .args([
                "-m",
                "pip",
                "install",
                "--quiet",
                "--disable-pip-version-check",
                "-r",
            ])
            .arg(&wanted),
        "pip install",
    )?;
    fs::write(&installed, requirements)
        .with_context(|| format!("cannot write {}", installed.display()))?;
    Ok(python)
}

fn run(command: &mut Command, what: &str) -> Result<()> {
    let output = command
        .output()
        .with_context(|| format!("cannot start `{what}` (is python3 with venv installed?)"))?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let last = stderr
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("");
        bail!("`{what}` failed ({}): {last}", output.status);
    }
    Ok(())
}
