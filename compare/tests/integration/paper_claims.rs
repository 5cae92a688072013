//! The paper's claims on the analytic engines. Every claim must hold except
//! the ones listed in `KNOWN_NOT_HOLDING`, which the README's known limits
//! list and docs/results.md (*The paper's claims*) reports with these same
//! numbers; if one of them starts to hold, or any other stops holding, this
//! test fails and both must be revisited.

use std::collections::BTreeMap;

use compare::claims::{claim_runs, judge};
use models::Engine;

/// Claims that do not hold with the default parameters, measured on the
/// reference: two-step control never settles back to θ_d = 0, whether it
/// switches to k = 1 once settled on the overshoot (at 23.494 s: θ ends at
/// −1.42 rad, φ̇ at −3.49 rad/s at 60 s) or at a fixed 20 s (θ ends at
/// 1.02 rad, φ̇ at −4.11 rad/s).
const KNOWN_NOT_HOLDING: &[&str] = &["two-step-rest", "two-step-20s-rest"];

fn check(engine: &dyn Engine) {
    let runs: BTreeMap<_, _> = claim_runs()
        .into_iter()
        .map(|(name, scenario)| {
            let trajectory = models::run(engine, &scenario).expect("analytic runs finish");
            (name.to_string(), (scenario, trajectory))
        })
        .collect();
    let mut wrong = Vec::new();
    for v in judge(&runs) {
        let expected = !KNOWN_NOT_HOLDING.contains(&v.id);
        println!(
            "{}: [{}] {} — {}: {}",
            engine.name(),
            v.id,
            v.claim,
            if v.holds { "holds" } else { "DOES NOT HOLD" },
            v.evidence
        );
        if v.holds != expected {
            wrong.push(v.id);
        }
    }
    assert!(
        wrong.is_empty(),
        "{}: claims with an unexpected verdict: {wrong:?}",
        engine.name()
    );
}

#[test]
fn paper_claims_on_the_reference() {
    check(&analytic::AdaptiveEngine::default());
}

#[test]
fn paper_claims_on_rk4() {
    check(&analytic::Rk4Engine);
}
