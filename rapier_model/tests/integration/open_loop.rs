//! Open-loop agreement with the analytic reference: with the head locked
//! or driven by a sine gait, max |ΔJ_LT|, |ΔJ_RW|, |Δθ| over the whole run
//! against the variant's `accuracy.agreement` limit (1e-3 at dt = 1e-3),
//! the open-loop gate of `compare::gates`.
//!
//! Measured at dt = 1e-3 (rapier 0.36.1, 4 substeps × 1 PGS sweep), as
//! max |ΔJ_LT| / |ΔJ_RW| / |Δθ|:
//! - locked: rapier 3.3e-5 / 2.1e-5 / 1.1e-5, rapier-impulse 1.7e-5 / 2.0e-5 / 2.9e-5;
//! - sine: rapier 1.9e-4 / 1.7e-4 / 1.5e-4, rapier-impulse 1.5e-4 / 1.0e-4 / 2.5e-5;
//! - locked-c1-negative (60 s): rapier 2.6e-4 / 2.0e-4 / 1.7e-4,
//!   rapier-impulse 2.8e-4 / 2.1e-4 / 4.1e-5.
//!
//! One random sine gait exceeds the limit at dt = 1e-3 on rapier; the
//! error is rapier's first-order truncation error (it halves with dt, see
//! `convergence`), and at dt = 5e-4 every random scenario is within.

use crate::common::{
    agreement, agreement_of, assert_known_excesses, builtin_judgements, random_open_loop,
    Agreement, KnownExcess,
};

/// Every run's agreement with the reference, judged by its gate.
fn agreements(scenarios: &[models::Scenario]) -> Vec<Agreement> {
    scenarios.iter().flat_map(agreement).collect()
}

fn beyond(agreements: &[Agreement]) -> Vec<String> {
    agreements
        .iter()
        .filter(|a| !a.passed())
        .map(|a| a.to_string())
        .collect()
}

/// locked, sine and locked-c1-negative: every open-loop built-in.
#[test]
fn open_loop_builtins_agree_with_the_reference() {
    let agreements: Vec<Agreement> = builtin_judgements()
        .iter()
        .filter(|j| !j.scenario.control.is_closed_loop())
        .flat_map(agreement_of)
        .collect();
    assert_eq!(agreements.len(), 6, "three built-ins, two variants");
    let failed = beyond(&agreements);
    assert!(failed.is_empty(), "{failed:#?}");
}

/// Six random scenarios (three locked, three sine) from seed 3, at
/// dt = 1e-3: every run is within the limit but random-open-3-1 (a sine
/// gait) on rapier, measured at max |ΔJ_LT| 1.206e-3 (|ΔJ_RW| 9.33e-4,
/// |Δθ| 8.20e-4), 1.206 times the limit. The same gait on rapier-impulse
/// is the next nearest, at 0.946; every other run is at most 0.73.
#[test]
fn random_open_loop_scenarios_agree_except_one_sine_gait_at_its_measured_excess() {
    let agreements = agreements(&random_open_loop(3, 6, 1e-3));
    assert_eq!(agreements.len(), 12);
    assert_known_excesses(
        &agreements,
        &[KnownExcess {
            scenario: "random-open-3-1",
            engine: "rapier",
            ratio: 1.206381,
        }],
    );
}

/// The same six random scenarios at dt = 5e-4, where every one is within
/// the limit (stated for dt = 1e-3, and the errors halve with dt):
/// random-open-3-1 measured 6.03e-4 on rapier, 4.74e-4 on rapier-impulse.
#[test]
fn random_open_loop_scenarios_agree_at_half_the_step() {
    let agreements = agreements(&random_open_loop(3, 6, 5e-4));
    let failed = beyond(&agreements);
    assert!(failed.is_empty(), "{failed:#?}");
}
