//! `test`'s `fresh-build` stage: a build with nothing changed compiles
//! nothing, in a fresh clone of the committed tree and in a copy of it
//! without `.git` (whose provenance then says "unknown").
//!
//! `landfish`'s build script records the commit; a path it names in
//! `rerun-if-changed` that does not exist makes cargo rerun it, and so
//! recompile `landfish`, on every build. A fresh clone has no
//! `.git/packed-refs`, a copy without `.git` no git files at all: the two
//! layouts where that went wrong. Each is built twice into the workspace's
//! own target directory (the dependencies are shared, only the workspace's
//! crates compile for the new path), and the second build must report
//! `landfish` as fresh. Worktrees, whose `.git` is a file, are covered by
//! the test of the build script's path logic
//! (`landfish/tests/integration/build_watch.rs`).

use std::path::Path;
use std::process::Command;

use anyhow::{bail, Context, Result};

pub fn run(root: &Path) -> Result<()> {
    let scratch = tempfile_dir(root)?;
    let clone = scratch.join("clone");
    let status = Command::new("git")
        .args(["clone", "--quiet", "--no-hardlinks"])
        .arg(root)
        .arg(&clone)
        .status()
        .context("cannot start git")?;
    if !status.success() {
        bail!("git clone failed ({status})");
    }
    if clone.join(".git/packed-refs").exists() {
        // A clone from a repository with packed refs has them too; the
        // layout under test is the one without.
        std::fs::remove_file(clone.join(".git/packed-refs"))?;
        let head = git_head(root)?;
        let branch = git_branch(&clone)?;
        std::fs::create_dir_all(clone.join(".git/refs/heads"))?;
        std::fs::write(clone.join(format!(".git/refs/heads/{branch}")), head + "\n")?;
    }
    let target = root.join("target");
    twice_fresh(&clone, &target, "a fresh clone")?;
    let copy = scratch.join("copy");
    copy_without_git(&clone, &copy)?;
    twice_fresh(&copy, &target, "a copy without .git")?;
    std::fs::remove_dir_all(&scratch).ok();
    Ok(())
}

/// A scratch directory under `target/` (removed at the end of a passing
/// check, left to look at after a failing one).
fn tempfile_dir(root: &Path) -> Result<std::path::PathBuf> {
    let dir = root.join("target/fresh-build-check");
    if dir.exists() {
        std::fs::remove_dir_all(&dir).with_context(|| format!("cannot clear {}", dir.display()))?;
    }
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    Ok(dir)
}

fn git_head(root: &Path) -> Result<String> {
    git_out(root, &["rev-parse", "HEAD"])
}

fn git_branch(root: &Path) -> Result<String> {
    git_out(root, &["symbolic-ref", "--short", "HEAD"])
}

fn git_out(dir: &Path, args: &[&str]) -> Result<String> {
    let out = Command::new("git")
        .arg("--no-optional-locks")
        .args(args)
        .current_dir(dir)
        .output()
        .context("cannot start git")?;
    if !out.status.success() {
        bail!("git {} failed in {}", args.join(" "), dir.display());
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Every file of `from` but `.git`, copied into `to`.
fn copy_without_git(from: &Path, to: &Path) -> Result<()> {
    let status = Command::new("cp")
        .arg("-a")
        .arg(from)
        .arg(to)
        .status()
        .context("cannot start cp")?;
    if !status.success() {
        bail!("cp failed ({status})");
    }
    std::fs::remove_dir_all(to.join(".git")).context("cannot remove the copy's .git")?;
    Ok(())
}

/// Builds `landfish` in `dir` twice; the second must compile nothing.
fn twice_fresh(dir: &Path, target: &Path, layout: &str) -> Result<()> {
    build(dir, target, layout)?;
    let second = build(dir, target, layout)?;
    let compiled: Vec<&str> = second
        .lines()
        .filter(|l| l.trim_start().starts_with("Compiling") || l.contains("Running `"))
        .collect();
    if !compiled.is_empty() {
        bail!(
            "{layout}: the second build with nothing changed still compiled: {}",
            compiled.join("; ")
        );
    }
    if !second.contains("Fresh landfish") {
        bail!("{layout}: the second build did not report landfish fresh:\n{second}");
    }
    eprintln!("xtask: {layout}: the second build compiled nothing");
    Ok(())
}

/// `cargo build --release -v -p landfish` in `dir`, its standard error.
fn build(dir: &Path, target: &Path, layout: &str) -> Result<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let out = Command::new(&cargo)
        .args(["build", "--release", "-v", "-p", "landfish"])
        .env("CARGO_TARGET_DIR", target)
        // The workspace's own MuJoCo runtime (the copy has none): the same
        // absolute directory the workspace's config gives, so mujoco-rs is
        // not rebuilt for it.
        .env(
            "MUJOCO_DYNAMIC_LINK_DIR",
            target
                .parent()
                .expect("target/ is inside the workspace")
                .join(".mujoco/lib"),
        )
        .current_dir(dir)
        .output()
        .with_context(|| format!("cannot start `{cargo}`"))?;
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    if !out.status.success() {
        bail!("{layout}: cargo build failed ({}):\n{stderr}", out.status);
    }
    Ok(stderr)
}
