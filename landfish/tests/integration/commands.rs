//! `compare`, `converge`, `report` and `export-mjcf` as a user runs them,
//! on the real engines.

use crate::common::{landfish, stderr, stdout};

#[test]
fn compare_agrees_on_locked_and_prints_json() {
    let o = landfish(&["compare", "--scenario", "locked", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(v["name"], "locked");
    assert_eq!(v["schema_version"], 2);
    assert_eq!(v["provenance"]["mujoco_library"], "3.17.0");
    for engine in ["analytic", "rapier", "rapier-impulse", "mujoco"] {
        let e = &v["engines"][engine];
        assert_eq!(e["verdict"], "agrees", "{engine}: {e}");
        let summary = e["summary"].as_str().unwrap();
        assert!(
            summary.starts_with(&format!("{engine}: the paper's landfish on locked — ")),
            "{summary}"
        );
        assert!(
            e["max_abs_error"]["j_lt"].as_f64().unwrap() >= 0.0,
            "{engine}"
        );
    }
}

#[test]
fn compare_exits_3_when_a_check_fails() {
    let o = landfish(&[
        "compare",
        "--scenario",
        "locked",
        "--duration",
        "5",
        "--engines",
        "analytic+m_h*1.001",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stdout(&o).contains("EXCEEDS"));
    assert!(stdout(&o).contains("analytic+m_h*1.001: NOT the paper's landfish on locked"));
    assert_eq!(stderr(&o).trim().lines().count(), 1);
}

/// RK4's agreement at rounding level is stated at dt = 1e-3: at dt = 0.1
/// there is no basis for it, so nothing that could fail is judged, and the
/// comparison is inconclusive (exit 4), not passed and not failed.
#[test]
fn compare_exits_4_when_nothing_could_be_judged() {
    let o = landfish(&[
        "compare",
        "--scenario",
        "locked",
        "--engines",
        "analytic",
        "--dt",
        "0.1",
        "--sample",
        "0.1",
    ]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("not judged (stated at dt = 1e-3"), "{out}");
    assert!(out.contains("analytic: inconclusive on locked"), "{out}");
    assert_eq!(stderr(&o).trim().lines().count(), 1);
}

/// A mutant of RK4 (the reduced equations with I_h 2 % too large) is
/// caught on the closed loop where pointwise agreement cannot fail, and its
/// name appears in the output as given.
#[test]
fn a_mutant_engine_is_caught_and_named_as_given() {
    let o = landfish(&[
        "compare",
        "--scenario",
        "heading-k10",
        "--duration",
        "10",
        "--engines",
        "analytic,analytic+i_h*1.02",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(v["engines"]["analytic"]["verdict"], "agrees");
    assert_eq!(v["engines"]["analytic+i_h*1.02"]["verdict"], "disagrees");
    for bad in ["analytic+q*2", "analytic+i_h", "analytic-adaptive+i_h*1.1"] {
        let o = landfish(&["compare", "--scenario", "locked", "--engines", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        assert_eq!(stderr(&o).trim().lines().count(), 1, "{bad}");
    }
}

/// The detection power of RK4 over 2 s of `sine`: every parameter is
/// caught at the smallest error searched (RK4's gate is 1e-9), and a
/// parameter the run does not depend on would say so.
#[test]
fn power_finds_a_threshold_for_every_parameter() {
    let o = landfish(&[
        "power",
        "--scenario",
        "sine",
        "--duration",
        "2",
        "--engines",
        "analytic",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(v["schema_version"], 2);
    assert!(
        v["provenance"]["landfish"].is_string(),
        "{}",
        v["provenance"]
    );
    let params = v["power"][0]["params"].as_array().expect("params");
    assert_eq!(params.len(), 6);
    for p in params {
        assert_eq!(p["undetectable"], false, "{p}");
        assert_eq!(p["threshold"].as_f64(), Some(1e-4), "{p}");
    }
}

#[test]
fn compare_and_converge_refuse_bad_input_with_exit_2() {
    for args in [
        vec![
            "compare",
            "--scenario",
            "locked",
            "--engines",
            "analytic,bullet",
        ],
        vec!["compare", "--scenario", "nothing"],
        vec!["converge", "--scenario", "locked", "--dts", "1e-3,zero"],
        vec!["converge", "--scenario", "locked", "--dts", "1e-3"],
        vec!["converge", "--scenario", "locked", "--dts", "1e-3,1.5e-12"],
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

#[test]
fn converge_reports_fourth_order_for_rk4() {
    let o = landfish(&[
        "converge",
        "--scenario",
        "heading-k5",
        "--engines",
        "analytic",
        "--dts",
        "0.02,0.01,0.005",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["schema_version"], 2);
    let order = v["studies"][0]["fitted_order"].as_f64().unwrap();
    // Measured 3.96–3.98 per halving on heading-k5 (analytic/tests/integrators.rs).
    assert!((3.6..4.4).contains(&order), "order {order}");
}

#[test]
fn export_mjcf_writes_a_deterministic_file_and_refuses_bad_targets() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.xml");
    let b = dir.path().join("b.xml");
    for path in [&a, &b] {
        let o = landfish(&[
            "export-mjcf",
            "--scenario",
            "sine",
            "--out",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let text = std::fs::read(&a).unwrap();
    assert_eq!(
        text,
        std::fs::read(&b).unwrap(),
        "export is not byte-deterministic"
    );
    let text = String::from_utf8(text).unwrap();
    assert!(text.contains("<key name=\"initial\""), "no keyframe");
    for args in [
        vec![
            "export-mjcf",
            "--scenario",
            "sine",
            "--out",
            "/no/such/dir/a.xml",
        ],
        vec![
            "export-mjcf",
            "--scenario",
            "sine",
            "--out",
            dir.path().to_str().unwrap(),
        ],
        vec!["export-mjcf", "--scenario", "sine", "--out", "model.txt"],
        vec!["export-mjcf", "--scenario", "nothing", "--out", "model.xml"],
        vec![
            "export-mjcf",
            "--scenario",
            "sine",
            "--target",
            "genesis",
            "--out",
            "model.xml",
        ],
    ] {
        let o = landfish(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o).trim().lines().count(), 1, "{args:?}");
    }
}

/// The `mjx` target leaves out the noslip pass MJX does not implement and
/// says so; the control trace has one row per MuJoCo step, 4 a harness
/// step, and with the head locked holds the initial hinge angle.
#[test]
fn export_mjcf_for_mjx_writes_the_file_and_its_control_trace() {
    let dir = tempfile::tempdir().unwrap();
    let (xml, trace) = (dir.path().join("m.xml"), dir.path().join("ctrl.csv"));
    let o = landfish(&[
        "export-mjcf",
        "--scenario",
        "locked",
        "--duration",
        "1",
        "--target",
        "mjx",
        "--out",
        xml.to_str().unwrap(),
        "--ctrl-trace",
        trace.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&xml).unwrap();
    assert!(text.contains("noslip_iterations=\"0\""), "{text}");
    assert!(text.contains("no noslip pass"));
    let rows: Vec<String> = std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect();
    assert_eq!(rows[0], "ctrl_phi,ctrl_alpha");
    assert_eq!(rows.len() - 1, 1000 * 4, "one row per MuJoCo step");
    let phi0 = models::builtin("locked").unwrap().initial.phi;
    for row in &rows[1..] {
        let (phi, alpha) = row.split_once(',').unwrap();
        assert_eq!(phi.parse::<f64>().unwrap(), phi0);
        assert_eq!(alpha.parse::<f64>().unwrap(), 0.0);
    }
}

#[test]
fn report_refuses_an_output_that_is_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("taken");
    std::fs::write(&file, "x").unwrap();
    let o = landfish(&["report", "--out", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--out"));
}

#[test]
fn report_covers_every_builtin_on_every_engine() {
    let dir = tempfile::tempdir().unwrap();
    let o = landfish(&["report", "--out", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("metrics.json")).unwrap())
            .unwrap();
    // What made it: the build, the libraries actually loaded, the machine.
    assert_eq!(metrics["schema_version"], 2);
    let p = &metrics["provenance"];
    let commit = p["git_commit"].as_str().unwrap();
    assert!(
        commit.len() == 40 && commit.chars().all(|c| c.is_ascii_hexdigit()),
        "built from a git checkout: {p}"
    );
    assert_eq!(p["mujoco_library"], "3.17.0", "{p}");
    assert_eq!(p["rapier2d"], "0.36.1", "{p}");
    assert!(
        p["threads"].as_u64().is_some_and(|n| n >= 1) && p["time"].is_string(),
        "{p}"
    );
    let scenarios = metrics["scenarios"].as_array().unwrap();
    let names: Vec<&str> = scenarios
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, models::builtin_names());
    for s in scenarios {
        for engine in ["analytic", "rapier", "rapier-impulse", "mujoco"] {
            let e = &s["engines"][engine];
            assert!(
                e["max_abs_error"]["j_lt"].is_number(),
                "{} {engine}: {e}",
                s["name"]
            );
            assert!(e["verdict"].is_string());
            let csv = dir
                .path()
                .join("runs")
                .join(s["name"].as_str().unwrap())
                .join(format!("{engine}.csv"));
            assert!(csv.is_file(), "{}", csv.display());
        }
    }
    assert_eq!(
        metrics["claims"].as_object().unwrap().len(),
        5,
        "claims on every engine and the reference"
    );
    // A study takes its runs at dt, dt/2 and dt/4 from the comparisons:
    // it equals one that makes every run itself, all but the wall times.
    let o = landfish(&[
        "converge",
        "--scenario",
        "sine",
        "--engines",
        "rapier",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let fresh: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let without_cost = |study: &serde_json::Value| {
        let mut study = study.clone();
        for p in study["points"].as_array_mut().unwrap() {
            p.as_object_mut().unwrap().remove("cost");
        }
        study
    };
    let shared = metrics["convergence"]["sine"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["engine"] == "rapier")
        .unwrap();
    assert_eq!(without_cost(shared), without_cost(&fresh["studies"][0]));
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    // The page opens with its summary, whose counts are the JSON's.
    let summary_at = html.find("<h2 id=\"summary\">").expect("a summary");
    assert!(summary_at < html.find("<h2>Gates</h2>").expect("a gate table"));
    let runs: usize = scenarios
        .iter()
        .map(|s| s["engines"].as_object().unwrap().len())
        .sum();
    let engines = || {
        scenarios
            .iter()
            .flat_map(|s| s["engines"].as_object().unwrap().values())
    };
    let count = |field: &str| -> u64 {
        engines()
            .map(|e| e["checks"][field].as_u64().unwrap())
            .sum()
    };
    assert!(
        html.contains(&format!("<strong>{runs} runs</strong>")),
        "run count"
    );
    assert!(
        html.contains(&format!(
            "correctness checks: <strong>{} of {} judged pass</strong>, {} not judged",
            count("passed"),
            count("judged"),
            count("not_judged")
        )),
        "check counts"
    );
    // Every engine that does not simply agree has its verdict line there.
    for e in engines().filter(|e| e["verdict"] != "agrees") {
        let line = e["summary"]
            .as_str()
            .unwrap()
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        assert!(html.contains(&line), "{line}");
    }
    // Self-contained: no scripts, nothing fetched from elsewhere. The SVG
    // namespace is a name, not an address that is fetched.
    let html = html.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
    for banned in [
        "<script", "http://", "https://", "<link", "@import", "src=\"",
    ] {
        assert!(!html.contains(banned), "index.html contains {banned}");
    }
    assert!(
        html.matches("<svg").count() >= 4 * names.len() + 6,
        "figures missing"
    );
    assert!(html.ends_with("</html>\n"), "index.html is not complete");
    assert!(
        html.contains("<p class=\"provenance\">Made by landfish "),
        "provenance line"
    );
    // An animation per scenario, SMIL only (no script was allowed above).
    assert_eq!(
        html.matches("class=\"animation\"").count(),
        names.len(),
        "animations"
    );
    assert!(
        html.contains("<animate attributeName=\"x1\""),
        "SMIL elements"
    );
    // Compact tables: a mark and the decisive number per gate cell, the
    // gates and the claims' evidence one click away; every figure has its
    // sentence.
    assert!(html.contains("<details><summary>✓ "), "compact gate cells");
    assert!(
        html.contains("<details><summary><b>holds</b></summary>"),
        "compact claim cells"
    );
    assert_eq!(
        html.matches("<figure>").count(),
        html.matches("<figcaption>").count(),
        "a caption under every figure"
    );
    // The gait map and the two-step design map: their sections, one map per
    // figure (and engine), and the cells as a sweep writes them.
    for (id, name) in [
        ("gaits", "gaits-small"),
        ("two-step-design", "two-step-design-small"),
    ] {
        assert!(html.contains(&format!("<h2 id=\"{id}\">")), "{id} section");
        let csv = std::fs::read_to_string(dir.path().join("sweeps").join(name).join("cells.csv"))
            .unwrap();
        let sweep = models::Sweep::resolve(name).unwrap();
        assert_eq!(
            csv.lines().count(),
            1 + sweep.cells.len() * 5,
            "{name}: a row per cell on the reference and the four engines"
        );
    }
    let plots = dir.path().join("plots");
    for engine in ["analytic", "rapier", "rapier-impulse", "mujoco"] {
        for stem in [
            format!("gaits-small-j_lt_gain_per_cycle-{engine}"),
            format!("two-step-design-small-settling-{engine}"),
        ] {
            assert!(plots.join(format!("{stem}.svg")).is_file(), "{stem}");
        }
    }
    let raw = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    assert!(raw.contains("<svg"));
}

#[test]
fn a_failed_engine_run_is_marked_and_the_others_go_on() {
    // At dt = 0.04 (MuJoCo's physics step 0.01 s) MuJoCo's wheel contact
    // cannot carry its preload, so its model refuses to build; rapier and
    // RK4 still run. Held to its accuracy at dt, the run at dt must finish:
    // MuJoCo's run failed, and the comparison exits 3.
    let args = [
        "compare",
        "--scenario",
        "locked",
        "--dt",
        "0.04",
        "--sample",
        "0.04",
        "--duration",
        "2",
        "--json",
        "--engines",
        "analytic,rapier,mujoco",
    ];
    let mut held = args.to_vec();
    held.push("--hold-accuracy");
    let o = landfish(&held);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let mujoco = &v["engines"]["mujoco"];
    assert_eq!(mujoco["verdict"], "run_failed");
    assert!(
        mujoco["failure"].as_str().unwrap().contains("mujoco"),
        "{mujoco}"
    );
    for engine in ["analytic", "rapier"] {
        assert!(
            v["engines"][engine]["max_abs_error"]["j_lt"].is_number(),
            "{engine} lost"
        );
        assert!(v["engines"][engine]["failure"].is_null());
    }
    // Not held, MuJoCo is judged at a quarter of the step, where its model
    // builds, and the outcome says what its run at dt did.
    let o = landfish(&args);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let mujoco = &v["engines"]["mujoco"];
    assert!(mujoco["failure"].is_null(), "{mujoco}");
    assert_ne!(mujoco["verdict"], "run_failed");
    assert_eq!(mujoco["failed_at_dt"]["judged_at"], 0.01);
    assert!(
        mujoco["failed_at_dt"]["failure"]
            .as_str()
            .unwrap()
            .contains("the wheel cannot rest on the ground"),
        "{mujoco}"
    );
    assert!(
        mujoco["summary"].as_str().unwrap().contains("at dt/4"),
        "{mujoco}"
    );
}
