//! Which files of a git checkout the build script watches, so that the
//! recorded commit follows HEAD without rebuilding when nothing changed.
//!
//! Cargo reruns a build script whenever a path it names in
//! `rerun-if-changed` is missing, so only paths that exist are named: a
//! checkout without `packed-refs` (a fresh clone that never packed) or a
//! tree without `.git` at all would otherwise rebuild on every command.
//! Shared by `build.rs` and the test of its path logic.

use std::path::{Path, PathBuf};

/// The files in the git directories that move when a commit is made, a
/// branch is switched or the index changes, of those that exist.
///
/// `git_dir` is the checkout's own git directory (`.git`, or
/// `.git/worktrees/NAME` for a linked worktree, where `.git` is a file);
/// `common_dir` holds the refs shared by every worktree (the same as
/// `git_dir` in a plain checkout).
pub fn watched(git_dir: &Path, common_dir: &Path) -> Vec<PathBuf> {
    let candidates = [
        git_dir.join("HEAD"),
        git_dir.join("index"),
        common_dir.join("refs"),
        common_dir.join("packed-refs"),
    ];
    let mut paths: Vec<PathBuf> = candidates.into_iter().filter(|p| p.exists()).collect();
    paths.dedup();
    paths
}
