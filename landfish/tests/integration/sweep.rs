//! `landfish sweep`: the same bytes whatever the threads or shards, a
//! killed sweep resumed to the same files, shards merged or refused, and
//! bad specs refused in one line.

use std::fs;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use crate::common::{landfish, stderr, stdout};

/// A 2 × 2 gait map of two cycles at ω = 2 and 3 rad/s (about 6 and 4 s).
const GAITS: &str = r#"
name = "tiny-gaits"
base = "sine"
[gait]
cycles = 2
[[axes]]
key = "phi_amplitude"
values = [0.4, 0.8]
[[axes]]
key = "omega"
values = [2.0, 3.0]
"#;

fn spec(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn sweep(args: &[&str]) -> std::process::Output {
    let mut all = vec!["sweep"];
    all.extend_from_slice(args);
    landfish(&all)
}

fn files(dir: &Path) -> (Vec<u8>, Vec<u8>) {
    (
        fs::read(dir.join("cells.csv")).unwrap(),
        fs::read(dir.join("cells.json")).unwrap(),
    )
}

#[test]
fn threads_and_shards_give_the_same_bytes_and_merge_refuses_bad_sets() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let gaits = spec(d, "gaits.toml", GAITS);
    let run = |out: &str, extra: &[&str]| {
        let out = d.join(out).display().to_string();
        let mut args = vec!["--spec", &gaits, "--engines", "rapier", "--out", &out];
        args.extend_from_slice(extra);
        let o = sweep(&args);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    run("one", &["--threads", "1"]);
    run("two", &["--threads", "2"]);
    run("s0", &["--shard", "0/2", "--threads", "1"]);
    run("s1", &["--shard", "1/2", "--threads", "2"]);
    let p = |name: &str| d.join(name).display().to_string();
    let o = sweep(&["merge", &p("s1"), &p("s0"), "--out", &p("merged")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let one = files(&d.join("one"));
    assert_eq!(one, files(&d.join("two")), "1 thread vs 2");
    assert_eq!(one, files(&d.join("merged")), "merged shards vs whole");
    // What ran each shard, beside the cells and outside their identity.
    let runs = |dir: &str| -> usize {
        let text = fs::read_to_string(d.join(dir).join("provenance.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["schema_version"], 2);
        v["runs"].as_array().unwrap().len()
    };
    assert_eq!((runs("one"), runs("s0"), runs("merged")), (1, 1, 2));

    let csv = String::from_utf8(one.0).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(rows[0].starts_with("cell,engine,status,phi_amplitude,omega,duration,"));
    assert!(rows[0].contains(",j_lt_gain_per_cycle,turn_per_cycle,advance,"));
    assert!(!rows[0].contains("settling_time"), "open loop: {}", rows[0]);
    let keys: Vec<String> = rows[1..]
        .iter()
        .map(|r| r.split(',').take(3).collect::<Vec<_>>().join(","))
        .collect();
    assert_eq!(
        keys,
        [0, 0, 1, 1, 2, 2, 3, 3]
            .iter()
            .zip(["analytic-adaptive", "rapier"].iter().cycle())
            .map(|(c, e)| format!("{c},{e},ok"))
            .collect::<Vec<_>>()
    );

    // A shard's half, a shard given twice, a whole sweep, another spec.
    let refused = |args: &[&str], needle: &str| {
        let o = sweep(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            e.contains(needle) && e.trim().lines().count() == 1,
            "{args:?}: {e}"
        );
    };
    refused(
        &["merge", &p("s0"), "--out", &p("m1")],
        "missing shards of 2: 1/2",
    );
    refused(
        &["merge", &p("s0"), &p("s0"), "--out", &p("m2")],
        "shard 0/2 given twice",
    );
    refused(&["merge", &p("one"), "--out", &p("m3")], "not a shard");
    let other = spec(d, "other.toml", &GAITS.replace("cycles = 2", "cycles = 3"));
    let o = sweep(&[
        "--spec",
        &other,
        "--engines",
        "rapier",
        "--shard",
        "1/2",
        "--out",
        &p("o1"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    refused(
        &["merge", &p("s0"), &p("o1"), "--out", &p("m4")],
        "shards of different sweeps",
    );
}

#[test]
fn a_killed_sweep_resumes_to_the_files_an_uninterrupted_one_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // Twelve cells of 10 s on rapier and MuJoCo: a few seconds on one
    // thread, long enough to be killed in the middle.
    let text = r#"
        name = "resume"
        base = "heading-k5"
        set = { duration = 10.0 }
        [[axes]]
        key = "control.k"
        from = 2.0
        to = 8.0
        steps = 12
    "#;
    let s = spec(d, "resume.toml", text);
    let whole = d.join("whole").display().to_string();
    let args = |out: &str| -> Vec<String> {
        [
            "sweep",
            "--spec",
            &s,
            "--engines",
            "rapier,mujoco",
            "--threads",
            "1",
            "--out",
            out,
        ]
        .map(String::from)
        .to_vec()
    };
    let o = landfish(&args(&whole).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));

    let cut = d.join("cut");
    let mut child = Command::new(env!("CARGO_BIN_EXE_landfish"))
        .args(args(&cut.display().to_string()))
        .spawn()
        .unwrap();
    let journal = cut.join("journal.jsonl");
    let deadline = Instant::now() + Duration::from_secs(120);
    let lines = |p: &Path| fs::read(p).map_or(0, |b| b.iter().filter(|c| **c == b'\n').count());
    while lines(&journal) < 3 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = fs::read(&journal).unwrap();
    let done = lines(&journal);
    assert!(
        (3..12).contains(&done) && !cut.join("cells.csv").exists(),
        "killed after {done} of 12 cells: the test needs a kill mid-sweep"
    );

    let mut resume = args(&cut.display().to_string());
    resume.push("--resume".into());
    let o = landfish(&resume.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(files(&cut), files(&d.join("whole")));
    let after = fs::read(&journal).unwrap();
    assert!(
        after.starts_with(&before),
        "the finished cells are kept, not run again"
    );
    assert_eq!(lines(&journal), 12);
    // Both runs that worked on it are on record, the killed one too.
    let v: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(cut.join("provenance.json")).unwrap()).unwrap();
    assert_eq!(v["runs"].as_array().unwrap().len(), 2, "{v}");

    // Resuming with other engines is another sweep: refused.
    let mut other = args(&cut.display().to_string());
    other[4] = "rapier".into();
    other.push("--resume".into());
    let o = landfish(&other.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("holds a different sweep (engines"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_cell_that_diverges_is_a_row_and_the_sweep_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // α0 = Φω = 0.8 and 1.6: the second cell passes max_alpha at t = 0.
    let s = spec(
        d,
        "d.toml",
        &GAITS
            .replace("base = \"sine\"", "base = \"sine\"\nmax_alpha = 1.0")
            .replace("values = [2.0, 3.0]", "values = [2.0]"),
    );
    let out = d.join("out").display().to_string();
    let o = sweep(&["--spec", &s, "--engines", "rapier", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = fs::read_to_string(d.join("out/cells.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(
        rows[0].starts_with("0,analytic-adaptive,ok,0.4,2.0,"),
        "{}",
        rows[0]
    );
    assert!(
        rows[2].starts_with("1,analytic-adaptive,diverged,0.8,2.0,0.0,")
            && rows[2].ends_with("|alpha| passed max_alpha = 1 rad/s at t = 0 s (alpha = 1.6000)"),
        "{}",
        rows[2]
    );
}

#[test]
fn bad_specs_and_targets_are_one_line_and_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let good = spec(d, "good.toml", GAITS);
    let bad_key = spec(d, "bad.toml", &GAITS.replace("\"omega\"", "\"omegaa\""));
    let mine = d.join("mine");
    fs::create_dir(&mine).unwrap();
    fs::write(mine.join("notes.txt"), "mine").unwrap();
    let out = d.join("out").display().to_string();
    let mine = mine.display().to_string();
    for (args, needle) in [
        (
            vec!["--spec", "nope", "--out", &out],
            "no built-in sweep of that name",
        ),
        (
            vec!["--spec", &bad_key, "--out", &out],
            "`omegaa` is not a key of the scenario",
        ),
        (
            vec!["--spec", &good, "--out", &mine],
            "neither empty nor a landfish sweep",
        ),
        (
            vec!["--spec", &good, "--out", &out, "--shard", "2/2"],
            "--shard: `2/2`",
        ),
        (
            vec!["--spec", &good, "--out", &out, "--threads", "0"],
            "--threads",
        ),
        (
            vec![
                "--spec",
                &good,
                "--out",
                &out,
                "--engines",
                "analytic-adaptive",
            ],
            "is the reference",
        ),
        (
            vec!["--spec", &good, "--out", &out, "--engines", "nope"],
            "unknown engine `nope`",
        ),
    ] {
        let o = sweep(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            e.contains(needle) && e.trim().lines().count() == 1,
            "{args:?}: {e}"
        );
    }
    assert_eq!(
        fs::read_to_string(d.join("mine/notes.txt")).unwrap(),
        "mine"
    );
    // What a sweep killed before its marker leaves (its lock) is no user's
    // file: the directory is taken.
    let left = d.join("left");
    fs::create_dir(&left).unwrap();
    fs::write(left.join(".landfish-sweep.lock"), "").unwrap();
    let o = sweep(&[
        "--spec",
        &good,
        "--engines",
        "rapier",
        "--out",
        left.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let list = sweep(&["--list"]);
    assert!(list.status.success());
    for name in ["gaits ", "two-step-design "] {
        assert!(stdout(&list).contains(name), "{}", stdout(&list));
    }
}

/// A settings map on both scenario kinds, short: the default, a setting,
/// a refused one (MuJoCo's soft default contact under the model's load)
/// and a mutant.
const SETTINGS: &str = r#"
name = "tiny-settings"
base = ["sine", "heading-k5"]
set = { duration = 2.0 }
engines = ["mujoco", "mujoco[defaults,preload=1e4]", "rapier[substeps=2]", "mujoco+m_h*1.02"]
"#;

#[test]
fn a_settings_map_records_each_engine_on_each_scenario_and_a_failed_cell_with_its_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let s = spec(d, "settings.toml", SETTINGS);
    let p = |name: &str| d.join(name).display().to_string();
    let o = sweep(&["--spec", &s, "--out", &p("whole")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_slice(&fs::read(d.join("whole").join("cells.json")).unwrap()).unwrap();
    assert_eq!(v["axes"], serde_json::json!(["base", "engine"]));
    assert_eq!(v["settings_map"], true);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 8, "one row a cell: 2 scenarios × 4 engines");
    let row = |cell: usize| &rows[cell];
    // The refused model is a row, with why, on both scenarios.
    for cell in [1, 5] {
        assert_eq!(row(cell)["status"], "failed", "{}", row(cell));
        assert!(
            row(cell)["detail"]
                .as_str()
                .unwrap()
                .contains("cannot rest on the ground"),
            "{}",
            row(cell)
        );
        assert!(row(cell).get("settings").is_none());
    }
    // The default agrees on both, with a first-order creep; its model error
    // is extrapolated and checked.
    for cell in [0, 4] {
        let f = &row(cell)["settings"];
        assert_eq!(row(cell)["status"], "ok");
        assert_eq!(f["verdict"], "agrees", "{f}");
        assert_eq!(f["model_error_passed"], true, "{f}");
        let (m, step) = (
            f["model_error"].as_f64().unwrap(),
            f["step_error"].as_f64().unwrap(),
        );
        assert!(
            m > 0.0 && m < step,
            "model error {m} below the step error {step}"
        );
        let c: Vec<f64> = f["creep"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(
            c[0] > c[1] && c[1] > c[2] && f["creep_falls"] == true,
            "{f}"
        );
        assert!(f["cost"].as_f64().unwrap() > 0.0);
        assert!(f["shadow"].as_f64().unwrap() > 0.0);
    }
    // The mutant's model error is caught on the open loop.
    assert_eq!(
        row(3)["settings"]["model_error_passed"],
        false,
        "{}",
        row(3)
    );
    assert_eq!(row(3)["engine"], "mujoco+m_h*1.02");
    // The CSV names each column once: the axis `engine` is the engine.
    let csv = String::from_utf8(fs::read(d.join("whole").join("cells.csv")).unwrap()).unwrap();
    let head = csv.lines().next().unwrap();
    assert!(
        head.starts_with("cell,engine,status,base,duration,step_error,model_error,"),
        "{head}"
    );
    assert_eq!(head.matches("engine").count(), 1, "{head}");
    assert_eq!(csv.lines().count(), 9);

    // Shards of a map merge into one row a cell.
    for i in 0..2 {
        let o = sweep(&[
            "--spec",
            &s,
            "--out",
            &p(&format!("s{i}")),
            "--shard",
            &format!("{i}/2"),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let o = sweep(&["merge", &p("s0"), &p("s1"), "--out", &p("merged")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let merged: serde_json::Value =
        serde_json::from_slice(&fs::read(d.join("merged").join("cells.json")).unwrap()).unwrap();
    let engines = |v: &serde_json::Value| -> Vec<String> {
        v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["engine"].to_string())
            .collect()
    };
    assert_eq!(engines(&merged), engines(&v));
}

#[test]
fn a_bad_engine_in_a_spec_is_one_line_naming_its_place() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let out = d.join("out").display().to_string();
    for (engines, needle) in [
        (
            r#"["mujoco", "mujoco[impratio=-1]"]"#,
            "engines[1]: `mujoco[impratio=-1]`: mujoco's `impratio` must be a number > 0",
        ),
        (r#"["mujoco[nosuch=1]"]"#, "engines[0]: `mujoco[nosuch=1]`"),
        (r#"["bullet"]"#, "engines[0]: unknown engine `bullet`"),
        (
            r#"["analytic-adaptive"]"#,
            "engines[0]: `analytic-adaptive` is the reference",
        ),
        (r#"["mujoco[impratio=10"]"#, "engines[0]"),
    ] {
        let s = spec(
            d,
            "bad.toml",
            &format!("name = \"bad\"\nbase = \"sine\"\nengines = {engines}\n"),
        );
        let o = sweep(&["--spec", &s, "--out", &out]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{engines}: {e}");
        assert!(e.contains(needle), "{engines}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(!Path::new(&out).join("cells.csv").exists());
    }
    // A spec that lists its engines takes no --engines.
    let s = spec(d, "ok.toml", SETTINGS);
    let o = sweep(&["--spec", &s, "--out", &out, "--engines", "rapier"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("lists its own engines"),
        "{}",
        stderr(&o)
    );
}
