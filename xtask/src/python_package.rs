//! The Python package's tests, a stage of `cargo xtask test`: `python/`
//! installed into the shared virtual environment (`target/python-venv`)
//! the way docs/python.md tells users to, `pip install ./python` (with the
//! pinned maturin already there instead of a fresh build environment, so
//! that nothing but PyPI's pinned files is fetched), then `pytest
//! python/tests` against the release `landfish` binary.

use std::path::Path;
use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::python_env;

pub fn run(root: &Path) -> Result<()> {
    let python = python_env::ensure(root)?;
    let bin_dir = python
        .parent()
        .context("the venv's python has a directory")?;
    let venv = bin_dir.parent().context("the venv's bin has a parent")?;
    // The tests compare the package with the CLI.
    crate::cargo(root, &["build", "--release", "--bin", "landfish"], &[])?;
    let path = match std::env::var_os("PATH") {
        Some(p) => {
            let mut dirs = vec![bin_dir.to_path_buf()];
            dirs.extend(std::env::split_paths(&p));
            std::env::join_paths(dirs).context("PATH")?
        }
        None => bin_dir.as_os_str().to_owned(),
    };
    let status = Command::new(&python)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "--no-build-isolation",
            "--force-reinstall",
            "--no-deps",
        ])
        .arg(root.join("python"))
        .env("PATH", &path)
        .env("VIRTUAL_ENV", venv)
        .current_dir(root)
        .status()
        .context("cannot start pip")?;
    if !status.success() {
        bail!("`pip install ./python` failed ({status})");
    }
    // Installed without its dependencies (the pinned ones are there): check
    // that they satisfy what pyproject.toml asks of them.
    let status = Command::new(&python)
        .args(["-m", "pip", "check", "--disable-pip-version-check"])
        .status()
        .context("cannot start pip")?;
    if !status.success() {
        bail!("`pip check` failed ({status}): python/pyproject.toml's dependencies are not met by the pinned packages");
    }
    // The venv's pytest, not `python -m pytest`: that would put the working
    // directory on sys.path, and python/landfish (without its compiled
    // extension) could shadow the installed package.
    let status = Command::new(bin_dir.join("pytest"))
        .args(["-q", "-p", "no:cacheprovider"])
        .arg(root.join("python/tests"))
        .env("PATH", &path)
        .env("VIRTUAL_ENV", venv)
        .env("LANDFISH_BIN", root.join("target/release/landfish"))
        .env("MPLBACKEND", "Agg")
        .current_dir(root)
        .status()
        .context("cannot start pytest")?;
    if !status.success() {
        bail!("pytest python/tests failed ({status})");
    }
    Ok(())
}
