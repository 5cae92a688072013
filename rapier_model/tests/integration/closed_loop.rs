//! Closed-loop agreement with the analytic reference: heading control
//! feeds rapier's own heading back, so rapier's small errors are amplified
//! by the loop itself and the open-loop limit cannot be expected. Each run
//! is judged by the closed-loop gate of `compare::gates`: max |ΔJ_LT|,
//! |ΔJ_RW|, |Δθ| against the variant's `accuracy.agreement` limit (1e-3)
//! times the scenario's amplification A, the growth per radian of a 1e-8
//! change of θ0 on the reference (`compare::amplification`). Where that
//! limit exceeds the range the reference sweeps, the gate cannot fail and
//! says so (`vacuous`).
//!
//! Measured at dt = 1e-3, A / limit / range swept, then max |ΔJ_LT|,
//! |ΔJ_RW|, |Δθ| (each run's largest is J_RW) on rapier and rapier-impulse:
//! - heading-k5: 1.33e3 / 1.33 / 6.18; 6.5e-2 and 6.3e-2 (0.049 and 0.048
//!   of the limit);
//! - heading-k10: 2.84e4 / 28.4 / 9.25, cannot fail; 2.37 and 2.27;
//! - two-step: 3.54e4 / 35.4 / 10.2, cannot fail; 0.64 and 5.45.
//!
//! heading-k10 and two-step amplify so strongly that a comparison over the
//! whole run cannot discriminate; the test counts the gates that can fail
//! rather than pretending otherwise.

use crate::common::{
    agreement, agreement_of, assert_known_excesses, builtin_judgements, random_closed_loop,
    Agreement, KnownExcess,
};

fn agreements(scenarios: &[models::Scenario]) -> Vec<Agreement> {
    scenarios.iter().flat_map(agreement).collect()
}

/// Asserts every run within its gate and every gate able to fail.
fn assert_within_discriminating_gates(agreements: &[Agreement]) {
    let failed: Vec<String> = agreements
        .iter()
        .filter(|a| !a.passed() || a.vacuous)
        .map(|a| a.to_string())
        .collect();
    assert!(failed.is_empty(), "{failed:#?}");
}

/// heading-k5, heading-k10, two-step and two-step-20s (every closed-loop
/// built-in).
#[test]
fn closed_loop_builtins_are_within_the_amplified_limit() {
    let agreements: Vec<Agreement> = builtin_judgements()
        .iter()
        .filter(|j| j.scenario.control.is_closed_loop())
        .flat_map(agreement_of)
        .collect();
    assert_eq!(agreements.len(), 8, "four built-ins, two variants");
    let failed: Vec<String> = agreements
        .iter()
        .filter(|a| !a.passed())
        .map(|a| a.to_string())
        .collect();
    assert!(failed.is_empty(), "{failed:#?}");
    // heading-k5 on both variants; heading-k10 and two-step cannot fail.
    let discriminating = agreements.iter().filter(|a| !a.vacuous).count();
    assert_eq!(discriminating, 2, "gates that can fail");
}

/// Four random heading-control scenarios (20 s) from seed 5 in the paper's
/// regime, starting at most 0.8 rad off the target heading as the
/// built-ins do, at dt = 1e-3; every gate can fail. Measured A: 236, 118,
/// 2.27e3, 360. The nearest to its limit is random-closed-5-3 on
/// rapier-impulse, at 0.79 (max |ΔJ_RW| 0.286 against 1e-3 × 360); the
/// others are at most 0.66 (random-closed-5-1 on rapier). Held to a bound
/// per quantity instead, G_q × 1e-3 with G_q the growth of q alone (from a
/// 1e-6 change of θ0), the same run exceeded its J_LT and θ bounds: 2.49e-2
/// against 1.60e-2, 3.02e-3 against 2.77e-3. The gate judges the largest of
/// the three against the largest growth, and by that it is within.
#[test]
fn random_closed_loop_scenarios_are_within_the_amplified_limit() {
    let agreements = agreements(&random_closed_loop(5, 4, 1e-3, 0.8));
    assert_eq!(agreements.len(), 8);
    assert_within_discriminating_gates(&agreements);
}

/// The same four random scenarios at dt = 5e-4, where the errors at
/// dt = 1e-3 halve: random-closed-5-3 on rapier-impulse at 0.40 of its
/// limit, every run at most that.
#[test]
fn random_closed_loop_scenarios_are_within_the_amplified_limit_at_half_the_step() {
    let agreements = agreements(&random_closed_loop(5, 4, 5e-4, 0.8));
    assert_within_discriminating_gates(&agreements);
}

/// The same seed with any heading error up to 3.5 rad, at dt = 1e-3.
/// Scenario 2 starts 2.45 rad off and spins the head up to 15.9 rad/s on
/// the reference (whose KE reaches 575 J); rapier's first-order error grows
/// with speed (its head reaches 28 rad/s and its KE 1960 J;
/// rapier-impulse 24 rad/s and 1400 J, with lateral slips of 0.16 and
/// 0.086 m/s), and both leave the limit: max |ΔJ_RW| 72.1 (rapier) and
/// 59.8 (rapier-impulse) against 1e-3 × A = 18.2, ratios 3.953 and 3.278.
/// The gate's premise, an engine error of the open-loop size, does not
/// hold at those speeds. The excess falls with dt: ratios 1.39 and 1.34
/// at dt = 5e-4, 0.82 and 0.59 at 2.5e-4. The other three are within:
/// random-closed-5-0 as above, random-closed-5-1 (A = 2.59e4) at 0.58 and
/// 0.56, random-closed-5-3 (A = 2.48e5) at 0.10 and 0.08 of a limit that
/// cannot fail.
#[test]
fn fast_spinning_closed_loop_runs_exceed_the_amplified_limit_by_their_measured_excess() {
    let agreements = agreements(&random_closed_loop(5, 4, 1e-3, 3.5));
    assert_eq!(agreements.len(), 8);
    assert_known_excesses(
        &agreements,
        &[
            KnownExcess {
                scenario: "random-closed-5-2",
                engine: "rapier",
                ratio: 3.953423,
            },
            KnownExcess {
                scenario: "random-closed-5-2",
                engine: "rapier-impulse",
                ratio: 3.278379,
            },
        ],
    );
}
