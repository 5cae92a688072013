//! The reference never fails on a valid two-step scenario: the switch is
//! placed by step count (`models::Schedule`), never by accumulated time.
//! When it was placed by time, 820 of the 5,999 two-decimal switch times in
//! (0, 60) s — 0.35, 0.41, 0.57, 0.7, 1.13, … — stopped DOP853 with "step
//! size underflow" on a segment one ulp long.

use analytic::AdaptiveEngine;
use rayon::prelude::*;

#[test]
fn every_two_decimal_switch_time_runs_on_the_reference() {
    let base = models::builtin("two-step-20s").expect("built-in");
    let failures: Vec<String> = (1..6000u32)
        .into_par_iter()
        .filter_map(|hundredths| {
            let mut s = base.clone();
            let until = f64::from(hundredths) / 100.0;
            if let models::Control::TwoStep { stages } = &mut s.control {
                stages[0].until = Some(models::Until::At(until));
            }
            // Half a second past the switch: the switch is under test.
            s.duration = until + 0.5;
            s.validate()
                .expect("a two-decimal until is on the 1 ms grid");
            models::run(&AdaptiveEngine::default(), &s)
                .err()
                .map(|e| format!("until = {until}: {e}"))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} failed: {:?}",
        failures.len(),
        &failures[..failures.len().min(5)]
    );
}
