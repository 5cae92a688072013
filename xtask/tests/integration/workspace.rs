//! The workspace as the architecture tests see it: its root, and what
//! `cargo metadata` says of its members (no dependency is resolved, so
//! nothing is fetched or built).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use serde_json::Value;

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace root")
        .to_path_buf()
}

/// `cargo metadata --format-version 1 --no-deps` of the workspace, run once.
pub fn metadata() -> &'static Value {
    static METADATA: OnceLock<Value> = OnceLock::new();
    METADATA.get_or_init(|| metadata_of(&root().join("Cargo.toml")))
}

/// `cargo metadata --format-version 1 --no-deps` of the package or
/// workspace of `manifest` (the fuzz crate stands outside the workspace).
pub fn metadata_of(manifest: &Path) -> Value {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .arg("--manifest-path")
        .arg(manifest)
        .output()
        .expect("cargo metadata runs");
    assert!(
        output.status.success(),
        "cargo metadata of {} failed: {}",
        manifest.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("cargo metadata prints JSON")
}

/// The workspace's members, each as it appears in the metadata.
pub fn members() -> Vec<&'static Value> {
    let metadata = metadata();
    let ids = metadata["workspace_members"]
        .as_array()
        .expect("workspace_members");
    let members: Vec<&Value> = metadata["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .filter(|p| ids.contains(&p["id"]))
        .collect();
    assert_eq!(members.len(), ids.len(), "every member has its package");
    members
}

pub fn name(package: &Value) -> &str {
    package["name"].as_str().expect("a package has a name")
}

/// The directory of a package's Cargo.toml.
pub fn package_dir(package: &Value) -> PathBuf {
    Path::new(package["manifest_path"].as_str().expect("manifest_path"))
        .parent()
        .expect("a manifest sits in its package")
        .to_path_buf()
}

/// Every `.rs` file under `dir`, sorted.
pub fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// `path` relative to the workspace root, for messages.
pub fn shown(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}
