//! `compare --trajectory` and `report --trajectory`: a trajectory written by
//! someone else's program, judged like an engine's run. The files here come
//! from `landfish run` (the CLI's own CSV is one such file) and are then
//! damaged the ways a hand-made file goes wrong.

use std::fs;
use std::path::Path;

use crate::common::{landfish, stderr, stdout};

/// `landfish run --scenario locked --engine ENGINE` into `path`.
fn run_into(engine: &str, path: &Path) {
    let o = landfish(&[
        "run",
        "--scenario",
        "locked",
        "--engine",
        engine,
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

fn compare(path: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "compare",
        "--scenario",
        "locked",
        "--trajectory",
        path.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    landfish(&args)
}

#[test]
fn a_correct_trajectory_agrees_and_a_wrong_one_does_not() {
    let dir = tempfile::tempdir().unwrap();
    let right = dir.path().join("right.csv");
    let wrong = dir.path().join("wrong.csv");
    run_into("mujoco", &right);
    run_into("mujoco+m_h*1.05", &wrong);
    let o = compare(&right, &["--like", "mujoco", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let engines = v["engines"].as_object().unwrap();
    assert_eq!(
        engines.keys().collect::<Vec<_>>(),
        ["mujoco", "right"],
        "judged beside the engine it is judged like"
    );
    // Its limits are MuJoCo's own figures on locked, not the ones MuJoCo
    // states from the built-ins: the file is MuJoCo's run, so each of its
    // figures is MuJoCo's at dt, at most half its limit (twice MuJoCo's
    // figure at dt, or more where MuJoCo at 2·dt is worse).
    for g in engines["right"]["gates"].as_array().unwrap() {
        if g["family"] == "accuracy" && g["judged"] == true {
            assert!(
                g["basis"].as_str().unwrap().contains("at twice the step"),
                "{g}"
            );
            let (value, limit) = (g["value"].as_f64().unwrap(), g["limit"].as_f64().unwrap());
            assert!(value <= 0.5 * limit * (1.0 + 1e-12), "{g}");
        }
    }
    let gates: Vec<&str> = engines["right"]["gates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["quantity"].as_str().unwrap())
        .collect();
    // The CLI's CSV has tau and hinge_error, so those gates apply too; the
    // agreement is MuJoCo's, in units that carry over (open loop).
    for q in [
        "momentum_heading_relative",
        "torque_error",
        "work_energy_residual",
        "hinge_error",
    ] {
        assert!(gates.contains(&q), "{q} in {gates:?}");
    }
    // A scenario stepped at its sample interval has no step twice its own
    // on its grid, so nothing to judge by: one line naming the flag.
    let fine = dir.path().join("fine.toml");
    let locked = models::builtin("locked").unwrap();
    let text = locked.to_toml().replace("dt = 0.001\n", "dt = 0.01\n");
    assert_ne!(text, locked.to_toml(), "the dt line was rewritten");
    fs::write(&fine, text).unwrap();
    let o = landfish(&[
        "compare",
        "--scenario",
        fine.to_str().unwrap(),
        "--trajectory",
        right.to_str().unwrap(),
        "--like",
        "mujoco",
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(e.contains("--like") && e.contains("twice its step"), "{e}");
    let o = compare(&wrong, &["--like", "mujoco", "--name", "suspect"]);
    assert_eq!(o.status.code(), Some(3), "{}", stdout(&o));
    assert!(stdout(&o).contains("suspect"));
    // One tolerance judges the agreement alone.
    let o = compare(&right, &["--tolerance", "1e-3", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let quantities: Vec<&str> = v["engines"]["right"]["gates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["quantity"].as_str().unwrap())
        .collect();
    assert_eq!(quantities, ["momentum_heading_error"]);
    let o = compare(&right, &["--tolerance", "1e-5"]);
    assert_eq!(o.status.code(), Some(3));
}

#[test]
fn a_damaged_trajectory_is_one_line_naming_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.csv");
    run_into("analytic", &good);
    let text = fs::read_to_string(&good).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let write = |name: &str, lines: Vec<String>| {
        let path = dir.path().join(name);
        fs::write(&path, lines.join("\n") + "\n").unwrap();
        path
    };
    let owned = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let mut missing = owned(&lines);
    missing.remove(5);
    let mut duplicated = owned(&lines);
    duplicated.insert(5, lines[4].to_string());
    // Row `row`'s x (the second column) replaced by `value`.
    let with_x = |row: usize, value: &str| {
        let mut v = owned(&lines);
        let mut cells: Vec<&str> = lines[row].split(',').collect();
        cells[1] = value;
        v[row] = cells.join(",");
        v
    };
    let not_finite = with_x(7, "inf");
    let letters = with_x(3, "1.0x");
    let short: Vec<String> = owned(&lines[..50]);
    let no_alpha: Vec<String> = lines
        .iter()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(5);
            cells.join(",")
        })
        .collect();
    let mut twice = owned(&lines);
    twice[0] = lines[0].replacen("y,", "x,", 1);
    let cases = [
        (write("missing.csv", missing), "line 6, column `t`"),
        (write("duplicated.csv", duplicated), "line 6, column `t`"),
        (write("inf.csv", not_finite), "line 8, column `x`"),
        (write("letters.csv", letters), "line 4, column `x`"),
        (write("short.csv", short), "rows from t = 0.49 are missing"),
        (write("no-alpha.csv", no_alpha), "no column `alpha`"),
        (write("twice.csv", twice), "names column `x` twice"),
    ];
    for (path, needle) in cases {
        let o = compare(&path, &["--like", "rapier"]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {e}", path.display());
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(
            e.contains(needle),
            "{}: `{needle}` not in {e}",
            path.display()
        );
        assert!(stdout(&o).is_empty());
    }
    for (extra, needle) in [
        (&[][..], "give --like ENGINE or --tolerance X"),
        (&["--like", "analytic-adaptive"][..], "is the reference"),
        (&["--like", "nope"][..], "unknown engine `nope`"),
        (&["--tolerance", "-1"][..], "--tolerance"),
        (
            &["--tolerance", "1e-3", "--name", "mujoco"][..],
            "an engine's name",
        ),
        (
            &["--tolerance", "1e-3", "--name", "../x"][..],
            "a trajectory's name",
        ),
    ] {
        let o = compare(&good, extra);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {e}");
        assert!(e.contains(needle), "{extra:?}: `{needle}` not in {e}");
    }
}

#[test]
fn the_report_shows_a_trajectory_beside_the_engines() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("mine.csv");
    run_into("rapier", &csv);
    let out = dir.path().join("report");
    let spec = format!("locked:my-sim={}", csv.display());
    let o = landfish(&[
        "report",
        "--out",
        out.to_str().unwrap(),
        "--engines",
        "analytic",
        "--trajectory",
        &spec,
        "--like",
        "rapier",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let metrics: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let locked = metrics["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == "locked")
        .unwrap();
    assert_eq!(locked["engines"]["my-sim"]["verdict"], "agrees");
    assert!(out.join("runs/locked/my-sim.csv").exists());
    let plot = fs::read_to_string(out.join("plots/locked-j_lt.svg")).unwrap();
    assert!(
        plot.contains("my-sim"),
        "the trajectory is in the plot's legend"
    );
    let bad = format!("sine:my-sim={}", dir.path().join("absent.csv").display());
    let o = landfish(&[
        "report",
        "--out",
        out.to_str().unwrap(),
        "--trajectory",
        &bad,
        "--like",
        "rapier",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("absent.csv"), "{}", stderr(&o));
}
