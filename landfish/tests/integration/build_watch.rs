//! The build script's choice of git files to watch: only paths that exist,
//! since cargo reruns a build script for a missing one on every build.

#[path = "../../build_support/git_watch.rs"]
mod git_watch;

use std::fs;

#[test]
fn a_checkout_without_packed_refs_watches_no_missing_file() {
    let dir = tempfile::tempdir().unwrap();
    let git = dir.path().join(".git");
    fs::create_dir_all(git.join("refs/heads")).unwrap();
    fs::write(git.join("HEAD"), "ref: refs/heads/main\n").unwrap();
    fs::write(git.join("index"), "").unwrap();
    let watched = git_watch::watched(&git, &git);
    assert_eq!(
        watched,
        [git.join("HEAD"), git.join("index"), git.join("refs")]
    );
    fs::write(git.join("packed-refs"), "").unwrap();
    assert_eq!(git_watch::watched(&git, &git).len(), 4);
}

#[test]
fn a_worktree_watches_its_own_head_and_index_and_the_shared_refs() {
    let dir = tempfile::tempdir().unwrap();
    let common = dir.path().join("main/.git");
    let own = common.join("worktrees/side");
    fs::create_dir_all(&own).unwrap();
    fs::create_dir_all(common.join("refs")).unwrap();
    fs::write(own.join("HEAD"), "ref: refs/heads/side\n").unwrap();
    fs::write(own.join("index"), "").unwrap();
    fs::write(common.join("packed-refs"), "").unwrap();
    let watched = git_watch::watched(&own, &common);
    assert_eq!(
        watched,
        [
            own.join("HEAD"),
            own.join("index"),
            common.join("refs"),
            common.join("packed-refs")
        ]
    );
    assert!(watched.iter().all(|p| p.exists()));
}

#[test]
fn nothing_is_watched_where_no_git_directory_exists() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join(".git");
    assert!(git_watch::watched(&missing, &missing).is_empty());
}
