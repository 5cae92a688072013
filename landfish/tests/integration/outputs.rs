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

/// Standard output on a full disk: one line and exit 1, never a panic.
#[test]
fn a_full_disk_on_standard_output_is_one_line_and_exit_1() {
    for args in [
        &["scenarios"][..],
        &["--version"],
        &["compare", "--scenario", "locked", "--engines", "analytic"],
        &[
            "compare",
            "--scenario",
            "locked",
            "--engines",
            "analytic",
            "--json",
        ],
        &[
            "converge",
            "--scenario",
            "locked",
            "--engines",
            "analytic",
            "--dts",
            "2e-3,1e-3",
        ],
        &["run", "--scenario", "locked"],
    ] {
        let full = fs::File::create("/dev/full").expect("/dev/full exists on Linux");
        let o = Command::new(env!("CARGO_BIN_EXE_landfish"))
            .args(args)
            .stdout(full)
            .output()
            .expect("the landfish binary runs");
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("standard output"), "{args:?}: {err}");
    }
}

/// A reader that stops early (`| head`) ends the output quietly: 700 kB of
/// CSV, far more than a pipe's 64 KiB buffer.
#[test]
fn a_pipe_closed_early_ends_quietly() {
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_landfish"))
        .args(["run", "--scenario", "locked"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the landfish binary runs");
    let mut first = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    // The pipe's read end is dropped here.
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
}

/// A file name the file system refuses fails before the run, exit 2, and
/// leaves nothing behind.
#[test]
fn a_name_too_long_fails_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("x".repeat(300));
    let o = landfish(&[&RUN[..], &[long.to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim().lines().count(), 1);
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0, "nothing left");
}

/// A report replaces an earlier report whole (its stale files go), refuses
/// a directory of the user's own files, and refuses while another report
/// holds the target's lock.
#[test]
fn a_report_replaces_a_report_whole_and_nothing_else() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report");
    // A report written before the marker existed, with a stale CSV.
    fs::create_dir_all(report.join("runs/old")).unwrap();
    fs::write(report.join("index.html"), "old").unwrap();
    fs::write(report.join("metrics.json"), "{}").unwrap();
    fs::write(report.join("runs/old/stale.csv"), "stale").unwrap();
    let out = report.to_str().unwrap();
    let o = landfish(&["report", "--engines", "analytic", "--out", out]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!report.join("runs/old").exists(), "the stale run is gone");
    assert!(report.join(".landfish-report").exists());
    assert!(fs::read_to_string(report.join("index.html"))
        .unwrap()
        .contains("<html"));
    // Nothing but the report and its lock file stands beside it.
    let beside: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(beside.len(), 2, "{beside:?}");

    let mine = dir.path().join("mine");
    fs::create_dir(&mine).unwrap();
    fs::write(mine.join("notes.txt"), "mine").unwrap();
    let o = landfish(&[
        "report",
        "--engines",
        "analytic",
        "--out",
        mine.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim().lines().count(), 1);
    assert_eq!(fs::read_to_string(mine.join("notes.txt")).unwrap(), "mine");

    // util-linux flock holds the lock a concurrent report would take.
    let mut holder = Command::new("flock")
        .arg(dir.path().join(".report.landfish-lock"))
        .args(["sleep", "30"])
        .spawn()
        .expect("flock runs");
    std::thread::sleep(std::time::Duration::from_millis(300));
    let o = landfish(&["report", "--engines", "analytic", "--out", out]);
    holder.kill().unwrap();
    holder.wait().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("another landfish report"),
        "{}",
        stderr(&o)
    );
    assert!(
        report.join(".landfish-report").exists(),
        "the report stays whole"
    );
}

/// Interrupted (SIGINT, SIGTERM) mid-run, `run --out` and `report` leave no
/// temporary file or staging directory behind.
#[test]
fn an_interrupted_run_or_report_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("long.csv");
    let report = dir.path().join("report");
    for (signal, args) in [
        (
            "-INT",
            vec![
                "run",
                "--engine",
                "mujoco",
                "--scenario",
                "sine",
                "--duration",
                "2000",
                "--out",
                csv.to_str().unwrap(),
            ],
        ),
        (
            "-TERM",
            vec![
                "report",
                "--engines",
                "rapier",
                "--out",
                report.to_str().unwrap(),
            ],
        ),
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_landfish"))
            .args(&args)
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("the landfish binary runs");
        std::thread::sleep(std::time::Duration::from_millis(1500));
        let killed = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{args:?}: {status:?}");
        let left: Vec<String> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| !n.ends_with(".landfish-lock"))
            .collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
}

/// SIGKILL at many points of a report over an earlier one leaves the target
/// a whole report every time: the earlier one or the new one.
#[test]
fn a_killed_report_leaves_one_whole_report() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report");
    let out = report.to_str().unwrap();
    let o = landfish(&["report", "--engines", "analytic", "--out", out]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // A whole report: the marker, a page that ends, metrics that parse, and
    // a CSV for every run the metrics list.
    let whole = || -> Result<(), String> {
        let page = fs::read_to_string(report.join("index.html")).map_err(|e| e.to_string())?;
        if !page.trim_end().ends_with("</html>") {
            return Err("index.html is cut".to_string());
        }
        let text = fs::read_to_string(report.join("metrics.json")).map_err(|e| e.to_string())?;
        let m: serde_json::Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
        for s in m["scenarios"].as_array().ok_or("no scenarios")? {
            let name = s["name"].as_str().ok_or("no name")?;
            for engine in s["engines"].as_object().ok_or("no engines")?.keys() {
                let csv = report.join("runs").join(name).join(format!("{engine}.csv"));
                if !csv.exists() {
                    return Err(format!("{} missing", csv.display()));
                }
            }
        }
        if !report.join(".landfish-report").exists() {
            return Err("no marker".to_string());
        }
        Ok(())
    };
    whole().expect("the first report is whole");
    // The analytic-only report takes about 0.5 s, most of it runs, then
    // the write phase; kill it at 25 points across that.
    for k in 0..25u64 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_landfish"))
            .args(["report", "--engines", "analytic", "--out", out])
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("the landfish binary runs");
        std::thread::sleep(std::time::Duration::from_millis(200 + 25 * k));
        let _ = child.kill();
        let _ = child.wait();
        whole().unwrap_or_else(|e| panic!("killed after {} ms: {e}", 200 + 25 * k));
    }
    // The next report sweeps what the killed ones left beside the target.
    let o = landfish(&["report", "--engines", "analytic", "--out", out]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let beside = fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(beside, 2, "the report and its lock file");
}

#[test]
fn a_closed_standard_output_is_one_line_and_exit_1_not_lost_rows() {
    // `>&-` closes descriptor 1; Rust's stdout would take the writes as
    // done and the run would exit 0 with its rows lost.
    for command in [
        "run --scenario locked",
        "scenarios",
        "compare --scenario locked --engines analytic --no-refine",
    ] {
        let o = std::process::Command::new("sh")
            .arg("-c")
            .arg(format!("exec \"$0\" {command} >&-"))
            .arg(env!("CARGO_BIN_EXE_landfish"))
            .output()
            .unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{command}: {e}");
        assert_eq!(
            e.trim(),
            "landfish: standard output is closed (or /dev/null opened read-write): give --out FILE, or --out /dev/null to discard it",
            "{command}"
        );
    }
    // A shell's `> /dev/null` (write-only) is a place to discard output.
    let o = std::process::Command::new("sh")
        .arg("-c")
        .arg("exec \"$0\" run --scenario locked --duration 0.1 > /dev/null")
        .arg(env!("CARGO_BIN_EXE_landfish"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn temporary_files_of_killed_runs_are_swept_by_the_next_write() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let host = String::from_utf8(Command::new("hostname").output().unwrap().stdout).unwrap();
    let host: String = host
        .trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect();
    // Above any pid_max Linux allows (2^22): a process that cannot exist.
    let stale = d.join(format!(".landfish-{host}-2147483646-a1B2c3"));
    let live = d.join(format!(".landfish-{host}-{}-d4E5f6", std::process::id()));
    // The same dead PID on another host of a shared file system: not ours
    // to judge.
    let elsewhere = d.join(".landfish-another-node-2147483646-a1B2c3");
    let other = d.join(".landfish-notes");
    for p in [&stale, &live, &elsewhere, &other] {
        std::fs::write(p, "x").unwrap();
    }
    let out = d.join("run.csv");
    let o = landfish(&[
        "run",
        "--scenario",
        "locked",
        "--duration",
        "0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stale.exists(), "the dead process's file is removed");
    assert!(
        live.exists() && other.exists(),
        "a live writer's file and other names stay"
    );
    assert!(out.is_file());
}
