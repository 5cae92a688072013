//! The fit on runs whose parameters are known: the reduced model's own RK4
//! run of a mutant, so that the residual at the truth is rounding and every
//! estimate must land on the mutant's factor.

use compare::fit::{self, symmetry, Options};
use compare::mutant::{Mutant, Param};
use models::Scenario;

/// A mutant run of `name`, shortened to `duration` (s).
fn mutant_run(
    name: &str,
    duration: f64,
    scales: Vec<(Param, f64)>,
) -> (Scenario, models::Trajectory) {
    let s = Scenario {
        duration,
        ..models::builtin(name).unwrap()
    };
    let m = Mutant::new(Box::new(analytic::Rk4Engine), scales, None);
    let run = models::run(&m, &s).unwrap();
    (s, run)
}

#[test]
fn every_control_kind_identifies_what_the_table_says_and_recovers_the_mutant() {
    // One scenario of each control kind; two-step shortened past its first
    // switch (20 s) so that both stages are in the run.
    for (name, duration) in [
        ("locked", 10.0),
        ("locked-c1-negative", 10.0),
        ("sine", 10.0),
        ("heading-k5", 10.0),
        ("two-step-20s", 25.0),
    ] {
        for torque in [false, true] {
            let (s, run) = mutant_run(name, duration, vec![(Param::MH, 1.02), (Param::A, 0.99)]);
            let f = fit::fit(
                &s,
                &run,
                &Options {
                    params: Param::ALL.to_vec(),
                    window: 1.0,
                    torque,
                    max_iterations: compare::fit::DEFAULT_MAX_ITERATIONS,
                },
            )
            .unwrap();
            let id = &f.identification;
            let derived = symmetry::symmetries(&s, &s.params, torque);
            let what = format!("{name} with τ {torque}: {id:#?}");
            // The SVD sees exactly the directions the derivation leaves.
            assert_eq!(id.unseen.len(), derived.len(), "{what}");
            assert!(id.unseen.iter().all(|u| u.derived), "{what}");
            assert_eq!(id.combinations.len(), 6 - derived.len(), "{what}");
            assert_eq!(id.coefficients.len(), 6 - derived.len(), "{what}");
            // The held parameters are not mutated, so the fit with them
            // held lands on the mutant itself: m_h 1.02, a 0.99, the rest 1,
            // to the reduced model's RK4 error at dt = 1e-3.
            for e in &id.estimates {
                let truth = match e.param {
                    Param::MH => 1.02,
                    Param::A => 0.99,
                    _ => 1.0,
                };
                assert!((e.factor - truth).abs() < 1e-8, "{:?}: {what}", e.param);
            }
            assert!(
                !id.held.contains(&Param::MH) && !id.held.contains(&Param::A),
                "{what}"
            );
        }
    }
}

#[test]
fn a_subset_of_parameters_is_fitted_with_the_rest_at_the_scenario_values() {
    let (s, run) = mutant_run("sine", 5.0, vec![(Param::MH, 1.05)]);
    let f = fit::fit(
        &s,
        &run,
        &Options {
            params: vec![Param::MH],
            window: 1.0,
            torque: false,
            max_iterations: compare::fit::DEFAULT_MAX_ITERATIONS,
        },
    )
    .unwrap();
    let id = &f.identification;
    assert!(id.unseen.is_empty() && id.held.is_empty(), "{id:#?}");
    assert_eq!(id.estimates.len(), 1);
    assert!((id.estimates[0].factor - 1.05).abs() < 1e-8, "{id:#?}");
    assert!((id.estimates[0].value - 2.1).abs() < 1e-7, "{id:#?}");
}

#[test]
fn a_window_off_the_sample_grid_is_refused() {
    let (s, run) = mutant_run("sine", 1.0, vec![]);
    let e = fit::fit(
        &s,
        &run,
        &Options {
            params: vec![Param::MH],
            window: 0.015,
            torque: false,
            max_iterations: compare::fit::DEFAULT_MAX_ITERATIONS,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("whole number of samples"), "{e}");
}
