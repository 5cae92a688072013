//! Open-loop agreement with the analytic reference: with the head locked
//! or driven by a sine gait, max |Δq| / (dt·Ω·V_q) over q = J_LT, J_RW, θ
//! (each quantity's error in units of a first-order engine's per-step
//! defect, summed over how far q travels) against the variants'
//! `accuracy.agreement_relative` (1), the open-loop gate of
//! `compare::gates`; and the absolute errors against the project's
//! open-loop target `accuracy.agreement` (1e-3 at dt = 1e-3).
//!
//! Measured at dt = 1e-3 (rapier 0.36.1, 4 substeps × 1 PGS sweep), as
//! max |ΔJ_LT| / |ΔJ_RW| / |Δθ|:
//! - locked: rapier 3.3e-5 / 2.1e-5 / 1.1e-5, rapier-impulse 1.7e-5 / 2.0e-5 / 2.9e-5;
//! - sine: rapier 1.9e-4 / 1.7e-4 / 1.5e-4, rapier-impulse 1.5e-4 / 1.0e-4 / 2.5e-5;
//! - locked-c1-negative (60 s): rapier 2.6e-4 / 2.0e-4 / 1.7e-4,
//!   rapier-impulse 2.8e-4 / 2.1e-4 / 4.1e-5.
//!
//! One random sine gait exceeds the absolute target at dt = 1e-3 on
//! rapier; the error is rapier's first-order truncation error (it halves
//! with dt, see `convergence`), within the relative limit like every other.

use crate::common::{agreement, agreement_of, builtin_judgements, random_open_loop, Agreement};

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
/// dt = 1e-3: every run is within the relative limit, at 0.065–0.142 of it
/// (measured). Their absolute errors span 3e-5 to 1.2e-3, and
/// random-open-3-1 (a sine gait) on rapier, at max |ΔJ_LT| 1.206e-3
/// (|ΔJ_RW| 9.33e-4, |Δθ| 8.20e-4, relative 0.138), is beyond the absolute
/// target: the gate in absolute units failed a correct engine there.
#[test]
fn random_open_loop_scenarios_agree_in_units_that_carry_over() {
    let agreements = agreements(&random_open_loop(3, 6, 1e-3));
    assert_eq!(agreements.len(), 12);
    let failed = beyond(&agreements);
    assert!(failed.is_empty(), "{failed:#?}");
    let beyond_the_target: Vec<String> = agreements
        .iter()
        .filter(|a| a.max.momentum_heading() > rapier_model::MULTIBODY_ACCURACY.agreement.limit)
        .map(|a| a.to_string())
        .collect();
    assert_eq!(beyond_the_target.len(), 1, "{beyond_the_target:#?}");
    assert!(beyond_the_target[0].starts_with("random-open-3-1 rapier:"));
}

/// The same six random scenarios at dt = 5e-4, where every one is within
/// the relative limit, and within the absolute target too (stated for
/// dt = 1e-3, and the errors halve with dt): random-open-3-1 measured
/// 6.03e-4 on rapier, 4.74e-4 on rapier-impulse.
#[test]
fn random_open_loop_scenarios_agree_at_half_the_step() {
    let agreements = agreements(&random_open_loop(3, 6, 5e-4));
    let failed = beyond(&agreements);
    assert!(failed.is_empty(), "{failed:#?}");
}
