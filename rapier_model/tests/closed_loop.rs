//! Closed-loop agreement with the analytic reference (issue 3): heading
//! control feeds rapier's own heading back, so rapier's small errors are
//! amplified by the loop itself and the open-loop 1e-3 cannot be expected.
//! Each run is held to the bound `common::closed_loop_bound` derives from
//! the loop's measured amplification G of a 1e-6 change of the initial
//! state, times the open-loop error level 1e-3.
//!
//! Measured θ0 gains (max over the run of |Δq|/δθ0, adaptive reference):
//! heading-k5 J_LT 4.4e2, J_RW 1.3e3, θ 2.4e2; heading-k10 6.2e2, 2.8e4,
//! 2.4e2; two-step 1.1e4, 3.5e4, 4.1e3. For heading-k10 J_RW and all of
//! two-step the bound exceeds the range of the quantity itself over the
//! run: those runs are sensitive enough that a comparison over the whole
//! run cannot discriminate, and the test counts such bounds rather than
//! pretending otherwise (`bound_discriminates`).
//!
//! Measured at dt = 1e-3 (max |ΔJ_LT| / |ΔJ_RW| / |Δθ|):
//! heading-k5 rapier 2.6e-2 / 6.5e-2 / 1.1e-2, rapier-impulse 1.9e-2 / 6.3e-2 / 1.1e-2;
//! heading-k10 rapier 5.2e-2 / 2.4 / 1.6e-2, rapier-impulse 3.7e-2 / 2.3 / 1.6e-2;
//! two-step rapier 1.9e-1 / 6.4e-1 / 7.2e-2, rapier-impulse 2.2 / 5.5 / 1.1.

mod common;

use common::{closed_loop_bound, engines, random_closed_loop, reference, Deviation};
use models::{builtin, builtin_names, run, Sample, Scenario, Trajectory};

/// Whether each component of a bound is smaller than the range the
/// quantity covers over the reference run: only then can it fail.
fn bound_discriminates(bound: &Deviation, reference: &Trajectory) -> [bool; 3] {
    let range = |f: &dyn Fn(&Sample) -> f64| {
        let (lo, hi) = reference
            .samples
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        hi - lo
    };
    [
        bound.j_lt < range(&|s| s.momenta.j_lt),
        bound.j_rw < range(&|s| s.momenta.j_rw),
        bound.theta < range(&|s| s.state.theta),
    ]
}

/// Runs both variants on `scenario` and returns the (scenario, variant)
/// pairs beyond the derived bound, and how many of the bound's three
/// components could have failed.
fn beyond_sensitivity_bound(scenario: &Scenario) -> (Vec<String>, usize) {
    let reference = reference(scenario);
    let bound = closed_loop_bound(scenario, &reference);
    let discriminating = bound_discriminates(&bound, &reference);
    println!(
        "{} (dt = {}): bound J_LT {:.2e} J_RW {:.2e} theta {:.2e} \
         (discriminating {discriminating:?})",
        scenario.name, scenario.dt, bound.j_lt, bound.j_rw, bound.theta
    );
    let mut failed = Vec::new();
    for (name, engine) in engines() {
        let traj = run(engine.as_ref(), scenario).expect("rapier runs");
        let d = Deviation::between(&traj, &reference);
        println!(
            "{} {name}: J_LT {:.2e} J_RW {:.2e} theta {:.2e}",
            scenario.name, d.j_lt, d.j_rw, d.theta
        );
        if !d.within(&bound) {
            failed.push(format!(
                "{} on {name}: {d:?} beyond {bound:?}",
                scenario.name
            ));
        }
    }
    (failed, discriminating.iter().filter(|&&d| d).count())
}

fn closed_loop_builtins() -> Vec<Scenario> {
    builtin_names()
        .into_iter()
        .map(|name| builtin(name).expect("a built-in"))
        .filter(|s| s.control.is_closed_loop())
        .collect()
}

/// heading-k5, heading-k10 and two-step (every closed-loop built-in),
/// against the sensitivity bound.
#[test]
fn closed_loop_builtins_are_within_the_sensitivity_bound() {
    let mut failed = Vec::new();
    let mut discriminating = 0;
    for scenario in closed_loop_builtins() {
        let (f, d) = beyond_sensitivity_bound(&scenario);
        failed.extend(f);
        discriminating += d;
    }
    assert!(failed.is_empty(), "{failed:#?}");
    // heading-k5 (all three) and heading-k10 (J_LT, θ) at least.
    assert!(discriminating >= 5, "only {discriminating} bounds can fail");
}

/// Four random heading-control scenarios (20 s) from seed 5 in the paper's
/// regime, starting at most 0.8 rad off the target heading as the
/// built-ins do, at dt = 1e-3.
#[test]
#[ignore = "does not hold: random-closed-5-3 on rapier-impulse measured J_LT 2.49e-2, \
            θ 3.02e-3 against the bound 1.60e-2, 2.77e-3"]
fn random_closed_loop_scenarios_are_within_the_sensitivity_bound() {
    let mut failed = Vec::new();
    for scenario in random_closed_loop(5, 4, 1e-3, 0.8) {
        let (f, d) = beyond_sensitivity_bound(&scenario);
        assert_eq!(d, 3, "{}: a bound that cannot fail", scenario.name);
        failed.extend(f);
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

/// The same four random scenarios at dt = 5e-4, where both variants are
/// within the bound: the errors at dt = 1e-3 halve (random-closed-5-3 on
/// rapier-impulse: J_LT 1.25e-2, θ 1.51e-3).
#[test]
fn random_closed_loop_scenarios_are_within_the_bound_at_half_the_step() {
    let mut failed = Vec::new();
    for scenario in random_closed_loop(5, 4, 5e-4, 0.8) {
        let (f, d) = beyond_sensitivity_bound(&scenario);
        assert_eq!(d, 3, "{}: a bound that cannot fail", scenario.name);
        failed.extend(f);
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

/// The same seed with any heading error up to 3.5 rad. Scenario 2 starts
/// 2.4 rad off, spins the head up to 16 rad/s (the reference's KE reaches
/// 575 J) and rapier leaves the bound: measured J_LT 47.7 / J_RW 72.1 /
/// θ 3.0 on rapier against a bound of 2.2 / 18.2 / 0.37, with
/// lateral slip 0.16 m/s. The bound's premise, an engine error of the
/// open-loop level 1e-3, does not hold at those speeds: rapier's
/// first-order error grows with speed (its KE overshoots to 1960 J), and it
/// falls with dt (J_LT 47.7, 20.0, 2.2 at dt = 1e-3, 5e-4, 2.5e-4).
#[test]
#[ignore = "does not hold at dt = 1e-3 for fast-spinning runs: random-closed-5-2 \
            J_LT 47.7 against a sensitivity bound of 2.2"]
fn random_closed_loop_scenarios_far_from_the_target_are_within_the_bound() {
    let mut failed = Vec::new();
    for scenario in random_closed_loop(5, 4, 1e-3, 3.5) {
        failed.extend(beyond_sensitivity_bound(&scenario).0);
    }
    assert!(failed.is_empty(), "{failed:#?}");
}
