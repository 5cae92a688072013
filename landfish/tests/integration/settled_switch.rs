//! A stage that ends when settled: every engine switches where its own
//! heading first satisfies the settling rule on the step grid, and says so.

use models::{Control, Settle, SwitchCause};

use crate::common::{landfish, stderr};

/// The first 30 s of `two-step`, sampled every step, so that the settling
/// rule can be applied to the rows themselves.
fn two_step_every_step() -> models::Scenario {
    let mut s = models::builtin("two-step").unwrap();
    s.duration = 30.0;
    s.sample = s.dt;
    // Its 40 s deadline lies past the end: without it, the same run.
    if let Control::TwoStep { stages } = &mut s.control {
        stages[0].deadline = None;
    }
    s.validate().unwrap();
    s
}

#[test]
fn each_engine_switches_where_its_own_rows_first_settle() {
    let s = two_step_every_step();
    let Control::TwoStep { stages } = &s.control else {
        panic!("two-step")
    };
    let overshoot = stages[0].theta_d;
    let mut times = Vec::new();
    for name in ["analytic-adaptive", "analytic", "rapier", "mujoco"] {
        let engine = landfish::engines::by_name("--engine", name).unwrap().engine;
        let run = models::run(engine.as_ref(), &s).unwrap();
        let [switch] = run.switches[..] else {
            panic!("{name}: {:?}", run.switches)
        };
        assert_eq!(switch.cause, SwitchCause::Settled, "{name}");
        // The rule applied afresh to the rows, which are the states the
        // engine reached at each grid time before the next step.
        let from_rows = Settle::DEFAULT
            .settling_time(&run.samples, overshoot)
            .unwrap();
        let t = switch.step as f64 * s.dt;
        assert!(
            (t - from_rows).abs() < 0.5 * s.dt,
            "{name}: {t} vs {from_rows}"
        );
        times.push(t);
    }
    // Measured: 23.494 s on the reference, RK4 and MuJoCo, 23.496 s on
    // rapier; the engines' headings differ by ~1e-3 rad, a few steps of
    // the settling heading's drift.
    let spread = times.iter().fold(f64::MIN, |m, t| m.max(*t))
        - times.iter().fold(f64::MAX, |m, t| m.min(*t));
    assert!((23.0..24.0).contains(&times[0]), "{times:?}");
    assert!(spread <= 0.005, "{times:?}");
}

#[test]
fn run_says_where_each_stage_ended_and_why() {
    let o = landfish(&[
        "run",
        "--engine",
        "analytic",
        "--scenario",
        "two-step",
        "--out",
        "/dev/null",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o).trim(),
        "analytic: stage 0 ended at t = 23.494 s (settled)"
    );
    // A deadline before the heading settles ends the stage there.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("early.toml");
    let text = include_str!("../../../models/scenarios/two-step.toml")
        .replace("deadline = 40.0", "deadline = 10.0");
    std::fs::write(&path, text).unwrap();
    let o = landfish(&[
        "run",
        "--scenario",
        path.to_str().unwrap(),
        "--out",
        "/dev/null",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o).trim(),
        "analytic: stage 0 ended at t = 10.000 s (its deadline, not settled)"
    );
    // A trajectory made elsewhere does not record its switch.
    let csv = dir.path().join("run.csv");
    let o = landfish(&[
        "run",
        "--scenario",
        "two-step",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let o = landfish(&[
        "compare",
        "--scenario",
        "two-step",
        "--trajectory",
        csv.to_str().unwrap(),
        "--tolerance",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("has a stage that ends when settled"),
        "{}",
        stderr(&o)
    );
}
