//! Debian packages the checks need, installed with apt-get where missing:
//! the checks that use it are meant for CI and disposable machines, run as
//! root with Debian's package mirror reachable.

use std::process::Command;

use anyhow::{bail, Result};

/// Installs `packages` (without recommends), refreshing the package lists
/// once if the first attempt fails.
pub fn install(packages: &[&str]) -> Result<()> {
    let install = || {
        Command::new("apt-get")
            .args(["install", "-y", "--no-install-recommends"])
            .args(packages)
            .env("DEBIAN_FRONTEND", "noninteractive")
            .status()
    };
    let ok = install().is_ok_and(|s| s.success())
        || (Command::new("apt-get")
            .arg("update")
            .status()
            .is_ok_and(|s| s.success())
            && install().is_ok_and(|s| s.success()));
    if !ok {
        bail!(
            "cannot install {} with apt-get (it needs root and Debian's package mirror)",
            packages.join(" ")
        );
    }
    Ok(())
}
