//! Records what the binary was built from, for the provenance record of
//! every JSON output and report (`src/provenance.rs`): the git commit and
//! whether the work tree differed from it, rustc, the target, and the
//! versions of rapier2d-f64 and mujoco-rs in the workspace's Cargo.lock.
//! Outside a git checkout the commit is "unknown".

use std::process::Command;

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("landfish lives one level below the workspace root")
        .to_path_buf();
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .current_dir(&root)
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
    // The commit moves with HEAD and the index; an edit not yet staged
    // shows in the members' sources.
    for path in [
        ".git/HEAD",
        ".git/index",
        ".git/refs",
        ".git/packed-refs",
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
