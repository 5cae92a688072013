//! Project chores, run as `cargo xtask <command>` from anywhere in the
//! workspace:
//! - `setup`: makes the workspace ready to build, test and run (fetches the
//!   MuJoCo runtime when it is missing);
//! - `test`: setup, then every test of the workspace;
//! - `report`: setup, then the main job, the cross-validation report;
//! - `fuzz [SECONDS]`: the scenario fuzz target for SECONDS (default 60).

mod fuzz;
mod mujoco_runtime;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::{bail, Context, Result};

const USAGE: &str =
    "usage: cargo xtask <setup | test | report | fuzz [SECONDS]> [args passed on to the command]";

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<()> {
    let mut args = std::env::args().skip(1);
    let command = args.next();
    let rest: Vec<String> = args.collect();
    let root = workspace_root();
    match command.as_deref() {
        Some("setup") => setup(&root),
        Some("test") => {
            setup(&root)?;
            cargo(
                &root,
                &["test", "--workspace", "--release", "--no-fail-fast"],
                &rest,
            )
        }
        Some("report") => {
            setup(&root)?;
            cargo(
                &root,
                &["run", "--release", "--bin", "landfish", "--", "report"],
                &rest,
            )
        }
        Some("fuzz") => fuzz::run(&root, &rest),
        Some(other) => bail!("unknown command `{other}`; {USAGE}"),
        None => bail!("{USAGE}"),
    }
}

fn setup(root: &Path) -> Result<()> {
    mujoco_runtime::ensure(root)
}

/// The workspace root: xtask's own manifest directory's parent. `cargo run`
/// passes the manifest directory at run time; the compile-time one is only
/// the fallback, since it goes stale when the checkout is moved.
fn workspace_root() -> PathBuf {
    let manifest_dir = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    manifest_dir
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

fn cargo(root: &Path, args: &[&str], extra: &[String]) -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let status = Command::new(&cargo)
        .args(args)
        .args(extra)
        .current_dir(root)
        .status()
        .with_context(|| format!("cannot start `{cargo}`"))?;
    if !status.success() {
        bail!("`cargo {}` failed ({status})", args.join(" "));
    }
    Ok(())
}
