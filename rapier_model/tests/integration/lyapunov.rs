//! The paper's locked-head analysis (Section 4, eqs. 10–12) on both rapier
//! engines, as the claims table judges it: V does not increase where
//! c1·J_LT > 0, V → 0, and V̇ agrees with eq. (12) on the engine's state.

use std::collections::BTreeMap;

use compare::claims::{claim_runs, judge};

use crate::common::engines;

#[test]
fn the_lyapunov_claims_hold_on_both_rapier_engines_and_the_start_is_measured_apart() {
    for e in engines() {
        let runs: BTreeMap<_, _> = claim_runs()
            .into_iter()
            .filter(|(name, _)| name.starts_with("locked-") && name.ends_with("-120s"))
            .map(|(name, s)| {
                let t = models::run(e.engine.as_ref(), &s).expect("the locked runs finish");
                (name.to_string(), (s, t))
            })
            .collect();
        for v in judge(&runs).iter().filter(|v| v.id.starts_with("lyapunov")) {
            println!("{}: {} {}: {}", e.engine.name(), v.id, v.holds, v.evidence);
            assert!(v.holds, "{}: {v:?}", e.engine.name());
        }
        // The start's jump of rapier-impulse's momenta (its servo building
        // the locked head's torque from zero) stays measured: within the
        // servos' settling its V̇ departs from eq. (12) by 3.2e-2 of max |V̇|
        // (measured), over the 1e-2 the rate claim allows outside it.
        if e.engine.name() == "rapier-impulse" {
            let rate = judge(&runs)
                .into_iter()
                .find(|v| v.id == "lyapunov-rate")
                .expect("the rate claim is judged");
            let settling = settling_departure(&rate.evidence, "locked-c1-negative-120s");
            assert!(
                settling > compare::claims::LYAPUNOV_RATE,
                "{settling} in {}",
                rate.evidence
            );
        }
    }
}

/// The departure within the servos' settling the rate claim reports for
/// the run `name`.
fn settling_departure(evidence: &str, name: &str) -> f64 {
    let part = evidence
        .split("; ")
        .find(|p| p.starts_with(&format!("{name}:")))
        .unwrap_or_else(|| panic!("{name} in {evidence}"));
    let (_, after) = part.rsplit_once('(').expect("the settling's figure");
    after
        .split_whitespace()
        .next()
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("a number in {part}"))
}
