//! `--out` never replaces what is not a file of ours: a device node or a
//! FIFO is written through, a symbolic link is followed and stays.

use std::fs;
use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::process::Command;

use crate::common::{landfish, stderr};

const RUN: [&str; 6] = [
    "run",
    "--engine",
    "analytic",
    "--scenario",
    "locked",
    "--out",
];

#[test]
fn a_device_node_stays_a_device_node() {
    let dir = tempfile::tempdir().unwrap();
    let null = dir.path().join("null");
    // A character device like /dev/null (1, 3), made where a failure
    // cannot harm the machine's own.
    let made = Command::new("mknod")
        .arg(&null)
        .args(["c", "1", "3"])
        .status()
        .expect("mknod runs");
    assert!(made.success(), "mknod needs root, which the tests run as");
    let o = landfish(&[&RUN[..], &[null.to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let kind = fs::symlink_metadata(&null).unwrap().file_type();
    assert!(kind.is_char_device(), "{kind:?}");
    assert_eq!(
        fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file left"
    );
}

#[test]
fn a_fifo_is_written_through() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            fs::File::open(&fifo)
                .unwrap()
                .read_to_string(&mut text)
                .unwrap();
            text
        })
    };
    let o = landfish(&[&RUN[..], &[fifo.to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = reader.join().unwrap();
    assert!(
        text.starts_with("t,x,y,theta"),
        "{}",
        &text[..text.len().min(80)]
    );
    assert_eq!(text.lines().count(), 2002, "a header and 2001 rows");
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn a_symlink_is_followed_and_stays() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("data.csv");
    fs::write(&target, "old").unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("data.csv", &link).unwrap();
    let o = landfish(&[&RUN[..], &[link.to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(fs::read_to_string(&target)
        .unwrap()
        .starts_with("t,x,y,theta"));
    assert_eq!(
        fs::read_dir(dir.path()).unwrap().count(),
        2,
        "no temporary file left"
    );
}
