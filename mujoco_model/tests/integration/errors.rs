//! Failures are reported, in one line naming the cause, never hidden.

use models::{Engine, EngineError};
use mujoco_model::{MjcfError, MujocoEngine, Settings};

use crate::common::builtin;

#[test]
fn an_uncompensable_wheel_is_refused_in_one_line() {
    // A wheel as heavy as the tail leaves the tail body no mass.
    let settings = Settings {
        wheel_mass_fraction: 1.0,
        ..Default::default()
    };
    let err = mujoco_model::compile::build(&builtin("locked"), &settings)
        .err()
        .unwrap();
    assert!(matches!(err, MjcfError::Infeasible(_)), "{err:?}");
    let text = err.to_string();
    assert!(!text.contains('\n'), "{text}");
    assert!(text.contains("tail mass"), "{text}");
}

#[test]
fn a_diverging_run_is_an_error_not_a_silent_reset() {
    // A hinge servo 100x past its explicit stability limit
    // (kp_steps < 2·(2 − kv_steps), Settings::kp_steps): MuJoCo's qacc
    // blows up and MuJoCo resets the data by itself; the engine must report
    // that instead of carrying on from the reset state.
    let engine = MujocoEngine {
        settings: Settings {
            kp_steps: 200.0,
            ..Default::default()
        },
    };
    let mut s = builtin("sine");
    s.duration = 2.0;
    let err = models::run(&engine, &s).expect_err("the run must fail");
    assert!(matches!(err, EngineError::Diverged { .. }), "{err:?}");
    let text = err.to_string();
    assert!(
        !text.contains('\n') && text.starts_with("mujoco:"),
        "{text}"
    );
    println!("{text}");
}

#[test]
fn the_engine_is_named_mujoco() {
    assert_eq!(MujocoEngine::default().name(), "mujoco");
}
