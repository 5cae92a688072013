//! The paper's locked-head analysis (Section 4, eqs. 10–12) on both rapier
//! engines, as the claims table judges it: V does not increase where
//! c1·J_LT > 0, V → 0, and V̇ agrees with eq. (12) on the engine's state.

use std::collections::BTreeMap;

use compare::claims::{claim_runs, judge};

use crate::common::engines;

#[test]
fn the_lyapunov_claims_hold_on_rapier_and_are_measured_on_rapier_impulse() {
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
            // rapier-impulse's V̇ on locked-c1-negative departs from eq. (12)
            // by 3.2e-2 of max |V̇| (measured), over the 1e-2 allowed.
            let known = e.engine.name() == "rapier-impulse" && v.id == "lyapunov-rate";
            assert_eq!(v.holds, !known, "{}: {v:?}", e.engine.name());
        }
    }
}
