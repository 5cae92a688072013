//! docs/results.md's generated tables are what `cargo xtask results`
//! writes from the committed stored runs in docs/results-data/, and a
//! table edited by hand (or a stored run changed without rewriting the
//! page) fails the check, naming the table.

use std::path::Path;
use std::process::{Command, Output};

use crate::workspace;

fn results(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .arg("results")
        .args(args)
        .current_dir(workspace::root())
        .output()
        .expect("xtask runs")
}

#[test]
fn the_committed_tables_are_their_stored_runs() {
    let o = results(&["--check"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

#[test]
fn a_table_edited_by_hand_or_a_changed_run_fails_the_check() {
    let docs = workspace::root().join("docs");
    let tmp = tempfile::tempdir().unwrap();
    copy_dir(&docs.join("results-data"), &tmp.path().join("results-data"));
    let page = std::fs::read_to_string(docs.join("results.md")).unwrap();
    let dir = tmp.path().to_str().unwrap();

    // One digit of the power table, changed by hand.
    let start = page.find("<!-- results:power").expect("the power table");
    let at = start + page[start..].find("| locked |").expect("its locked row");
    let row_end = at + page[at..].find('\n').unwrap();
    let edited_row = page[at..row_end].replacen("0.010", "0.011", 1);
    assert_ne!(edited_row, page[at..row_end], "the row has a 0.010 to edit");
    let edited = format!("{}{edited_row}{}", &page[..at], &page[row_end..]);
    std::fs::write(tmp.path().join("results.md"), &edited).unwrap();
    let o = results(&["--check", "--docs", dir]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "a hand edit passed the check");
    assert!(stderr.contains("the tables power differ"), "{stderr}");

    // Rewriting puts the run's number back, and the check passes again.
    let o = results(&["--docs", dir]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(tmp.path().join("results.md")).unwrap(),
        page
    );

    // A stored run that changed under an unchanged page fails too.
    let calibration = tmp
        .path()
        .join("results-data/calibration-set/calibration.md");
    let text = std::fs::read_to_string(&calibration).unwrap();
    std::fs::write(&calibration, text.replacen("| rapier |", "| rapier* |", 1)).unwrap();
    let o = results(&["--check", "--docs", dir]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "a changed run passed the check");
    assert!(stderr.contains("calibration-set"), "{stderr}");
}
