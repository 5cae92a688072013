//! `landfish calibrate` as CI runs it: a fixed validation subset with no
//! false alarm, resumed without running anything again, and bad input
//! refused in one line.

use crate::common::{landfish, stderr, stdout};

/// The validation subset CI holds the verdicts to: the first 24 validation
/// seeds, four of each control kind, every physics engine at its defaults.
/// A disagreement is allowed only where it persists at a quarter of the
/// step (a finding: the engine's landfish differs from the paper's there);
/// one that goes away is a false alarm, and fails this test. (Until closed
/// loops were refined over windows restarted at the reference's state,
/// MuJoCo's largest shadow window on `family-heading-1000017` was one.)
const SUBSET: &str = "24";

#[test]
fn the_validation_subset_has_no_false_alarm_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let args = [
        "calibrate",
        "--set",
        "validation",
        "--count",
        SUBSET,
        "--no-mutants",
        "--json",
        "--out",
        out,
    ];
    let o = landfish(&args);
    println!(
        "{}",
        std::fs::read_to_string(dir.path().join("calibration.md")).unwrap_or_default()
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let summary = &v["calibration"];
    assert_eq!(summary["scenarios"], 24);
    let engines = summary["engines"].as_array().unwrap();
    assert_eq!(engines.len(), 3);
    for e in engines {
        let name = e["engine"].as_str().unwrap();
        let alarms: Vec<(String, String)> = e["false_alarm_scenarios"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| {
                let checks: Vec<&str> = a[1]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|q| q.as_str().unwrap())
                    .collect();
                (a[0].as_str().unwrap().to_string(), checks.join(","))
            })
            .collect();
        assert_eq!(alarms, [], "{name}: {e}");
        // As measured: the reference integrates all 24, and every engine
        // has a check it could fail on each.
        assert_eq!(e["scenarios"], 24, "{e}");
        assert_eq!(e["inconclusive"], 0, "{e}");
    }
    // --strict fails on a false alarm only: none here, so it exits 0; with
    // one engine's record turned into a disagreement that went away at a
    // quarter of the step, the same summary exits 3 and names it.
    let mut strict = args.to_vec();
    strict.push("--strict");
    let o = landfish(&strict);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let alarmed = tempfile::tempdir().unwrap();
    let records = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|f| f.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "jsonl"))
        .expect("the study's records");
    let mut lines: Vec<String> = std::fs::read_to_string(&records)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect();
    let mut first: serde_json::Value = serde_json::from_str(&lines[0]).unwrap();
    let scenario = first["scenario"].as_str().unwrap().to_string();
    let engine = &mut first["engines"][0];
    engine["verdict"] = "disagrees".into();
    engine["failed"] = serde_json::json!(["model_error"]);
    engine["persists"] = false.into();
    let alarm = (scenario, engine["engine"].as_str().unwrap().to_string());
    lines[0] = first.to_string();
    std::fs::write(
        alarmed.path().join(records.file_name().unwrap()),
        lines.join("\n") + "\n",
    )
    .unwrap();
    let o = landfish(&[
        "calibrate",
        "--set",
        "validation",
        "--count",
        SUBSET,
        "--no-mutants",
        "--summarize",
        "--strict",
        "--out",
        alarmed.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(
        stdout(&o).contains(&format!("{} false alarms: {}", alarm.1, alarm.0)),
        "{}",
        stdout(&o)
    );
    // A second run finds every seed done and runs none of them again.
    let again = landfish(&args);
    assert_eq!(again.status.code(), Some(0), "{}", stderr(&again));
    assert!(
        stderr(&again).contains("0 scenarios in") && stderr(&again).contains("24 were already in"),
        "{}",
        stderr(&again)
    );
    let v2: serde_json::Value = serde_json::from_str(&stdout(&again)).unwrap();
    assert_eq!(v2["calibration"], v["calibration"]);
}

#[test]
fn bad_calibrate_input_is_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for args in [
        vec![
            "calibrate",
            "--set",
            "validation",
            "--count",
            "0",
            "--out",
            out,
        ],
        vec![
            "calibrate",
            "--set",
            "validation",
            "--shard",
            "2/2",
            "--out",
            out,
        ],
        vec!["calibrate", "--set", "nowhere", "--out", out],
        vec![
            "calibrate",
            "--set",
            "validation",
            "--engines",
            "analytic-adaptive",
            "--out",
            out,
        ],
        vec![
            "calibrate",
            "--set",
            "validation",
            "--summarize",
            "--out",
            out,
        ],
    ] {
        let o = landfish(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert_eq!(
            stderr(&o).trim().lines().count(),
            1,
            "{args:?}: {}",
            stderr(&o)
        );
    }
}
