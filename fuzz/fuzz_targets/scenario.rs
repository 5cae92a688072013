//! Scenario parsing and validation on arbitrary input: whatever
//! `Scenario::from_toml` accepts must keep the promises validation makes to
//! the engines, and nothing may panic.

#![no_main]

use libfuzzer_sys::fuzz_target;
use models::scenario::{MAX_SAMPLES, MAX_STEPS};
use models::Scenario;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Scenario::from_toml(text, "fuzz") {
        Ok(scenario) => check(&scenario),
        Err(e) => {
            let message = e.to_string();
            // One line, and no control character that would garble it on a
            // terminal (a carriage return, an escape sequence).
            assert!(
                !message.chars().any(char::is_control),
                "error is not one clean line: {message:?}"
            );
        }
    }
});

/// The invariants an accepted scenario carries.
fn check(s: &Scenario) {
    let p = &s.params;
    for (name, v) in [
        ("m_t", p.m_t),
        ("m_h", p.m_h),
        ("i_t", p.i_t),
        ("i_h", p.i_h),
        ("a", p.a),
        ("b", p.b),
    ] {
        assert!(v.is_finite() && v > 0.0, "accepted params.{name} = {v}");
    }
    for (name, v) in [("duration", s.duration), ("dt", s.dt), ("sample", s.sample)] {
        assert!(v.is_finite() && v > 0.0, "accepted {name} = {v}");
    }
    assert!(!s.name.trim().is_empty(), "accepted an empty name");

    // Timing: whole steps within the limits, and the sample steps run from
    // 0 to the last step in strides of at most `steps_per_sample`.
    let (steps, every) = (s.steps(), s.steps_per_sample());
    assert!((1..=MAX_STEPS).contains(&steps), "steps() = {steps}");
    assert!(
        (1..=steps).contains(&every),
        "steps_per_sample() = {every} of {steps}"
    );
    assert!(steps / every <= MAX_SAMPLES, "{steps} / {every} rows");
    let rel = |a: f64, b: f64| (a - b).abs() <= 2e-9 * a.abs().max(b.abs());
    assert!(
        rel(steps as f64 * s.dt, s.duration),
        "{steps} steps of {} != {}",
        s.dt,
        s.duration
    );
    assert!(
        rel(every as f64 * s.dt, s.sample),
        "{every} steps of {} != {}",
        s.dt,
        s.sample
    );
    let expected_rows = steps / every + 1 + u64::from(steps % every != 0);
    if expected_rows <= 100_000 {
        let at = s.sample_steps();
        assert_eq!(at.len() as u64, expected_rows);
        assert_eq!(at.first(), Some(&0));
        assert_eq!(at.last(), Some(&steps));
        assert!(at.windows(2).all(|w| w[0] < w[1] && w[1] - w[0] <= every));
    }

    // The controller can be evaluated over the whole run.
    let schedule = s.schedule();
    for step in [0, steps / 2, steps] {
        let _ = schedule.law_at(step);
        let _ = schedule.stage_at(step);
    }

    // The first output row is finite: state, momenta and kinetic energy.
    let state = s.initial.state(p);
    assert!(
        state.first_non_finite().is_none(),
        "initial state {state:?}"
    );
    let j = p.momenta(&state);
    assert!(
        j.j_lt.is_finite() && j.j_rw.is_finite(),
        "initial momenta {j:?}"
    );
    assert!(
        state.kinetic_energy(p).is_finite(),
        "initial kinetic energy"
    );

    // Round trip through the shared schema.
    let text = s.to_toml();
    let again = Scenario::from_toml(&text, "fuzz round trip")
        .unwrap_or_else(|e| panic!("to_toml output rejected: {e}\n{text}"));
    assert_eq!(&again, s, "round trip changed the scenario:\n{text}");
}
