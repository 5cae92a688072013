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

/// Where the coarse steps do not stand: on heading-k10 (amplification
/// 2.8e4) the runs at 5·dt pass the asymptotic test yet extrapolate wrong,
/// and correct engines disagree. Measured: rapier's median shadow-window
/// error at 1.71 of its limit, MuJoCo's final hinge rate at 1.22 (MuJoCo's
/// contact is softer at a coarser step); both agree with dt/2 and dt/4.
/// If this stops failing, the coarse plan may be worth measuring again.
#[test]
fn in_a_fast_closed_loop_the_coarse_steps_raise_false_alarms() {
    let halving = compare("heading-k10", "rapier,mujoco", "halving", &[]);
    let coarse = compare("heading-k10", "rapier,mujoco", "coarse", &[]);
    for (_, verdict) in verdicts(&halving) {
        assert_eq!(verdict, "agrees");
    }
    let failed = |engine: &str| -> Vec<String> {
        coarse["engines"][engine]["gates"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|g| g["binding"] == true && g["passed"] == false)
            .map(|g| g["quantity"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(failed("rapier"), ["shadow_median_model_error"]);
    assert_eq!(failed("mujoco"), ["final_hinge_rate"]);
}

#[test]
fn a_switch_off_the_coarse_steps_falls_back_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("switch.toml");
    let s = models::builtin("two-step-20s").unwrap();
    let text = s.to_toml().replace("until = 20.0\n", "until = 1.003\n");
    assert_ne!(text, s.to_toml(), "the switch was moved");
    std::fs::write(&path, text).unwrap();
    let v = compare(
        path.to_str().unwrap(),
        "rapier",
        "coarse",
        &["--duration", "3"],
    );
    let why = v["engines"]["rapier"]["model_error"]["fallback"]
        .as_str()
        .unwrap();
    assert!(why.contains("cannot be run at 5·dt, 2·dt, dt"), "{why}");
}
