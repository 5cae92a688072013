//! Convergence: the difference from the analytic reference falls at first
//! order as dt is halved (2e-3 → 1e-3 → 5e-4), for both variants, in open
//! loop (locked, sine) and closed loop (heading-k5); so do the lateral slip
//! and, with the head locked, the kinetic-energy drift.
//!
//! Observed order log2(E(dt)/E(dt/2)) of max(|ΔJ_LT|, |ΔJ_RW|, |Δθ|):
//! 1.00 (locked, sine) for both variants, 0.96–0.98 (heading-k5, rapier)
//! and 1.01–1.02 (heading-k5, rapier-impulse); slip and KE drift 1.00.
//! rapier is semi-implicit Euler, first order: the asserted minimum, 0.9,
//! allows for the closed loop still approaching its asymptotic constant at
//! these steps.

use compare::difference::max_momentum_heading_error;
use models::{run, Engine, Scenario, Trajectory};

use crate::common::{builtin, engines, reference};

const DTS: [f64; 3] = [2e-3, 1e-3, 5e-4];
const MIN_ORDER: f64 = 0.9;

/// The difference from the reference, max lateral slip and max KE drift
/// of one run.
fn errors(engine: &dyn Engine, scenario: &Scenario, reference: &Trajectory) -> [f64; 3] {
    let traj = run(engine, scenario).expect("rapier runs");
    let difference = max_momentum_heading_error(&traj, reference);
    let slip = traj
        .samples
        .iter()
        .map(|s| s.lateral_slip.abs())
        .fold(0.0, f64::max);
    let ke0 = traj.samples[0].kinetic_energy;
    let drift = traj
        .samples
        .iter()
        .map(|s| (s.kinetic_energy - ke0).abs())
        .fold(0.0, f64::max);
    [difference, slip, drift]
}

fn orders(errors: &[[f64; 3]], which: usize) -> Vec<f64> {
    errors
        .windows(2)
        .map(|w| (w[0][which] / w[1][which]).log2())
        .collect()
}

fn assert_first_order(name: &str, check_ke: bool) {
    let scenarios: Vec<(Scenario, Trajectory)> = DTS
        .iter()
        .map(|&dt| {
            let scenario = builtin(name, dt);
            let reference = reference(&scenario);
            (scenario, reference)
        })
        .collect();
    for under_test in engines() {
        let engine = under_test.engine.as_ref();
        let errors: Vec<[f64; 3]> = scenarios
            .iter()
            .map(|(scenario, reference)| errors(engine, scenario, reference))
            .collect();
        let mut checked = vec![("difference", 0), ("slip", 1)];
        if check_ke {
            checked.push(("KE drift", 2));
        }
        for (quantity, which) in checked {
            let p = orders(&errors, which);
            let values: Vec<String> = errors.iter().map(|e| format!("{:.3e}", e[which])).collect();
            println!(
                "{name} {}: {quantity} at dt {DTS:?} {values:?}, orders {p:.3?}",
                engine.name()
            );
            assert!(
                p.iter().all(|&p| p >= MIN_ORDER),
                "{name} on {}: {quantity} order {p:?} below {MIN_ORDER}",
                engine.name()
            );
        }
    }
}

#[test]
fn locked_converges_at_first_order() {
    assert_first_order("locked", true);
}

#[test]
fn sine_converges_at_first_order() {
    assert_first_order("sine", false);
}

#[test]
fn heading_k5_converges_at_first_order() {
    assert_first_order("heading-k5", false);
}
