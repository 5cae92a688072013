//! Records what the binary was built from, for the provenance record of
//! every JSON output and report (`src/provenance.rs`): the git commit and
//! whether the work tree differed from it, rustc, the target, and the
//! versions of rapier2d-f64 and mujoco-rs in the workspace's Cargo.lock.
//! Outside a git checkout the commit is "unknown".
//!
//! Git is only read: `--no-optional-locks` keeps `git status` from
//! refreshing `.git/index`, which would make the next build stale.

#[path = "build_support/git_watch.rs"]
mod git_watch;

use std::path::PathBuf;
use std::process::Command;

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("landfish lives one level below the workspace root")
        .to_path_buf();
    let git = |args: &[&str]| {
        Command::new("git")
            .arg("--no-optional-locks")
            .args(args)
            .current_dir(&root)
            // A tree without its own `.git` must not take the commit of a
            // repository that happens to enclose it.
            .env("GIT_CEILING_DIRECTORIES", root.parent().unwrap_or(&root))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let commit = git(&["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".to_string());
    let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
        .map_or("unknown".to_string(), |s| (!s.is_empty()).to_string());
    println!("cargo:rustc-env=LANDFISH_GIT_COMMIT={commit}");
    println!("cargo:rustc-env=LANDFISH_GIT_DIRTY={dirty}");
    // The commit moves with HEAD, the refs and the index; an edit not yet
    // staged shows in the members' sources. Only paths that exist are
    // named: cargo reruns the script for a missing one on every build.
    let git_path =
        |arg: &str| git(&["rev-parse", "--path-format=absolute", arg]).map(PathBuf::from);
    if let (Some(git_dir), Some(common_dir)) = (git_path("--git-dir"), git_path("--git-common-dir"))
    {
        for path in git_watch::watched(&git_dir, &common_dir) {
            println!("cargo:rerun-if-changed={}", path.display());
        }
    }
    for path in [
        "Cargo.lock",
        "models",
        "analytic",
        "compare",
        "rapier_model",
        "mujoco_model",
        "landfish/src",
    ] {
        println!("cargo:rerun-if-changed={}", root.join(path).display());
    }
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    let version = Command::new(rustc)
        .arg("--version")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".to_string());
    println!("cargo:rustc-env=LANDFISH_RUSTC={version}");
    println!(
        "cargo:rustc-env=LANDFISH_TARGET={}",
        std::env::var("TARGET").unwrap_or_default()
    );
    let lock = std::fs::read_to_string(root.join("Cargo.lock")).unwrap_or_default();
    for (package, var) in [
        ("rapier2d-f64", "LANDFISH_RAPIER2D"),
        ("mujoco-rs", "LANDFISH_MUJOCO_RS"),
    ] {
        println!("cargo:rustc-env={var}={}", locked_version(&lock, package));
    }
}

/// The version Cargo.lock gives `package`.
fn locked_version(lock: &str, package: &str) -> String {
    let needle = format!("name = \"{package}\"\nversion = \"");
    lock.split("[[package]]\n")
        .find_map(|block| block.strip_prefix(&needle))
        .and_then(|rest| rest.split('"').next())
        .unwrap_or("unknown")
        .to_string()
}
