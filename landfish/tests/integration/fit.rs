//! `landfish fit`: mutants of the real engines recovered at dt → 0, a
//! trajectory made elsewhere fitted, and bad input refused in one line.

use serde_json::Value;

use crate::common::{landfish, stderr, stdout};

/// `landfish fit --json` with `args`; the output and its refined fit.
fn fit_json(args: &[&str]) -> Value {
    let mut all = vec!["fit", "--json"];
    all.extend_from_slice(args);
    let o = landfish(&all);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

/// The refined estimate of `param`: its factor and 95 % interval.
fn estimate(v: &Value, param: &str) -> (f64, [f64; 2]) {
    let e = v["refined"]["estimates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["param"] == param)
        .unwrap_or_else(|| panic!("no estimate of {param}: {v:#}"));
    let i = e["interval"].as_array().unwrap();
    (
        e["factor"].as_f64().unwrap(),
        [i[0].as_f64().unwrap(), i[1].as_f64().unwrap()],
    )
}

#[test]
fn mutants_of_the_real_engines_are_recovered_at_zero_step() {
    for (engine, truth) in [
        ("rapier+m_h*1.013", [("m_h", 1.013), ("b", 1.0), ("a", 1.0)]),
        ("mujoco+b*0.991", [("m_h", 1.0), ("b", 0.991), ("a", 1.0)]),
        (
            "rapier-impulse+a*0.99",
            [("m_h", 1.0), ("b", 1.0), ("a", 0.99)],
        ),
    ] {
        let v = fit_json(&["--scenario", "sine", "--duration", "10", "--engine", engine]);
        for (param, factor) in truth {
            let (estimate, [lo, hi]) = estimate(&v, param);
            assert!(
                (estimate - factor).abs() < 1e-3,
                "{engine} {param}: {estimate}"
            );
            assert!(
                lo <= factor && factor <= hi,
                "{engine} {param}: [{lo}, {hi}]"
            );
        }
        // The head split is unseen in every run, and derived.
        let unseen = v["refined"]["fits"][2]["identification"]["unseen"]
            .as_array()
            .unwrap();
        assert!(unseen.iter().all(|u| u["derived"] == true), "{unseen:#?}");
    }
}

#[test]
fn a_trajectory_made_elsewhere_is_fitted_at_its_own_step() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("heavy-head.csv");
    let o = landfish(&[
        "run",
        "--scenario",
        "sine",
        "--duration",
        "5",
        "--engine",
        "analytic+m_h*1.05",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = fit_json(&[
        "--scenario",
        "sine",
        "--duration",
        "5",
        "--trajectory",
        path.to_str().unwrap(),
        "--params",
        "m_h",
    ]);
    let e = &v["fit"]["identification"]["estimates"][0];
    assert_eq!(e["param"], "m_h");
    assert!((e["factor"].as_f64().unwrap() - 1.05).abs() < 1e-6, "{e:#}");
    assert_eq!(v["subject"], "heavy-head");
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    for (args, says) in [
        (
            vec![
                "--scenario",
                "sine",
                "--engine",
                "rapier",
                "--params",
                "m_x",
            ],
            "--params: `m_x` is not a parameter",
        ),
        (
            vec![
                "--scenario",
                "sine",
                "--engine",
                "rapier",
                "--window",
                "0.015",
            ],
            "--window: 0.015 s must be a whole number of samples",
        ),
        (vec!["--scenario", "sine", "--engine", "nope"], "nope"),
    ] {
        let mut all = vec!["fit"];
        all.extend_from_slice(&args);
        let o = landfish(&all);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(says), "{err}");
    }
}

#[test]
fn a_fit_that_does_not_converge_names_its_last_step_and_residual_and_exits_1() {
    // Started at the scenario's parameters, a 5 % head-mass mutant's fit
    // needs more than two Levenberg–Marquardt steps: held to two, it stops
    // unconverged.
    let o = landfish(&[
        "fit",
        "--scenario",
        "sine",
        "--duration",
        "10",
        "--engine",
        "rapier+m_h*1.05",
        "--no-refine",
        "--max-iterations",
        "2",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains(
            "the fit did not converge in 2 iterations: its last step changed a log-factor by"
        ) && err.contains("the residual's root mean square is"),
        "{err}"
    );
    // A bound of none is bad input, not a fit that failed.
    let o = landfish(&[
        "fit",
        "--scenario",
        "sine",
        "--engine",
        "rapier",
        "--max-iterations",
        "0",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("--max-iterations"), "{err}");
}

#[test]
fn a_run_in_which_nothing_moves_identifies_nothing_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rest.toml");
    let mut rest = models::builtin("locked").unwrap();
    rest.name = "rest".into();
    rest.duration = 2.0;
    rest.initial.j_lt = 0.0;
    rest.initial.j_rw = 0.0;
    std::fs::write(&path, rest.to_toml()).unwrap();
    let o = landfish(&[
        "fit",
        "--scenario",
        path.to_str().unwrap(),
        "--engine",
        "rapier",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("the run identifies none of m_t, m_h, i_t, i_h, a, b"),
        "{out}"
    );
    assert!(!out.contains("factor at dt"), "{out}");
}
