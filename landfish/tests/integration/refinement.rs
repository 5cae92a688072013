//! `compare --refinement coarse`: the model-error checks refined from two
//! coarser steps on the sample grid instead of dt/2 and dt/4. Measured
//! here against the halving refinement on the built-ins, where it stands
//! and where it does not (it is not the default for that reason).

use serde_json::Value;

use crate::common::{landfish, stderr, stdout};

fn compare(scenario: &str, engines: &str, refinement: &str, extra: &[&str]) -> Value {
    let mut args = vec![
        "compare",
        "--scenario",
        scenario,
        "--engines",
        engines,
        "--refinement",
        refinement,
        "--json",
    ];
    args.extend_from_slice(extra);
    let o = landfish(&args);
    assert!(
        matches!(o.status.code(), Some(0 | 3)),
        "{scenario} {refinement}: {}",
        stderr(&o)
    );
    serde_json::from_str(&stdout(&o)).expect("JSON")
}

fn verdicts(v: &Value) -> Vec<(String, String)> {
    v["engines"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(name, e)| (name.clone(), e["verdict"].as_str().unwrap().to_string()))
        .collect()
}

#[test]
fn in_open_loop_the_coarse_steps_give_the_halving_verdicts() {
    for scenario in ["locked", "sine"] {
        let engines = "rapier,rapier-impulse,mujoco";
        let halving = compare(scenario, engines, "halving", &[]);
        let coarse = compare(scenario, engines, "coarse", &[]);
        assert_eq!(verdicts(&halving), verdicts(&coarse), "{scenario}");
        for (name, e) in coarse["engines"].as_object().unwrap() {
            let refinement = &e["model_error"];
            assert_eq!(
                refinement["trajectory"]["steps"],
                serde_json::json!([5.0, 2.0, 1.0]),
                "{scenario} {name}: 5·dt and 2·dt on the 10-step sample grid"
            );
            assert!(refinement["fallback"].is_null(), "{scenario} {name}");
        }
    }
}

#[test]
fn a_grid_without_coarser_steps_falls_back_and_says_why() {
    let v = compare(
        "sine",
        "rapier",
        "coarse",
        &["--duration", "2", "--sample", "0.001"],
    );
    let refinement = &v["engines"]["rapier"]["model_error"];
    assert_eq!(
        refinement["trajectory"]["steps"],
        serde_json::json!([1.0, 0.5, 0.25])
    );
    let why = refinement["fallback"].as_str().unwrap();
    assert!(why.contains("no two coarser steps"), "{why}");
}

/// Where the coarse steps do not stand: in a closed loop the runs at 5·dt
/// can pass the asymptotic test yet extrapolate wrong. Measured before
/// closed loops were left to dt/2 and dt/4: on heading-k10 (amplification
/// 2.8e4) rapier's median shadow-window error at 1.71 of its limit and
/// MuJoCo's final hinge rate at 1.22 (its contact is softer at a coarser
/// step), and false alarms on the calibration set's heading and settled
/// two-step scenarios, where halving has none (docs/results.md). So a closed loop refines by
/// halving, says so, and keeps the halving verdicts.
#[test]
fn a_closed_loop_refines_by_halving_and_says_why() {
    let halving = compare("heading-k10", "rapier,mujoco", "halving", &[]);
    let coarse = compare("heading-k10", "rapier,mujoco", "coarse", &[]);
    assert_eq!(verdicts(&halving), verdicts(&coarse));
    for (name, e) in coarse["engines"].as_object().unwrap() {
        let refinement = &e["model_error"];
        assert_eq!(
            refinement["trajectory"]["steps"],
            serde_json::json!([1.0, 0.5, 0.25]),
            "{name}"
        );
        let why = refinement["fallback"].as_str().unwrap();
        assert!(why.contains("a closed loop"), "{name}: {why}");
    }
}
