//! rapier-impulse at rapier's default of one PGS sweep per substep leaves
//! an error that does not fall with dt on a locked run, and the
//! model-error check sees it. Four sweeps remove it, which places it in
//! the solver's residual, not in the joint's model of the landfish.
//!
//! The scenario is validation seed 1 000 884 of the calibration study,
//! where this was found (`docs/results.md` gives where in the run the
//! error sits), cut to its first 2 s: the error is in place by then. It
//! sets no number; it pins what was measured.

use compare::comparison::{Context, EngineOutcome};
use compare::gates::Quantity;
use compare::{EngineUnderTest, Settings, Storage, Verdict};
use models::Scenario;
use rapier_model::{RapierImpulseEngine, SolverSettings, IMPULSE_ACCURACY};

fn locked_run(dt: f64) -> Scenario {
    let mut scenario =
        models::family::named("family-locked-c1-positive-1000884").expect("a family scenario");
    scenario.duration = 2.0;
    scenario.dt = dt;
    scenario
}

fn judged(scenario: &Scenario, pgs_iterations: usize) -> EngineOutcome {
    let engine = EngineUnderTest {
        engine: Box::new(RapierImpulseEngine {
            settings: SolverSettings {
                pgs_iterations,
                ..SolverSettings::default()
            },
        }),
        accuracy: IMPULSE_ACCURACY,
    };
    Context::new(scenario, Storage::Auto)
        .expect("the reference runs")
        .judge(&engine, &Settings::default())
        .expect("it runs")
}

fn model_error(outcome: &EngineOutcome) -> f64 {
    outcome
        .gates
        .iter()
        .find(|g| g.quantity() == Quantity::ModelError)
        .expect("a model-error check")
        .value()
}

fn failed(outcome: &EngineOutcome) -> Vec<Quantity> {
    outcome
        .gates
        .iter()
        .filter(|g| g.binding() && g.exceeded())
        .map(|g| g.quantity())
        .collect()
}

#[test]
fn one_pgs_sweep_leaves_an_error_that_does_not_fall_with_dt() {
    let default_sweeps = SolverSettings::default().pgs_iterations;
    assert_eq!(default_sweeps, 1, "rapier's default changed: re-measure");
    let at = |dt: f64| judged(&locked_run(dt), default_sweeps);
    let (coarse, fine) = (at(1e-3), at(5e-4));
    let (e_coarse, e_fine) = (model_error(&coarse), model_error(&fine));
    println!("model error at one sweep: {e_coarse:.3e} (dt 1e-3), {e_fine:.3e} (dt 5e-4)");
    for outcome in [&coarse, &fine] {
        assert_eq!(outcome.verdict(), Verdict::Disagrees);
        assert_eq!(failed(outcome), [Quantity::ModelError]);
    }
    // A step error would halve with dt; this stays within 20 %.
    assert!(
        (e_fine / e_coarse - 1.0).abs() < 0.2,
        "{e_coarse:.3e} → {e_fine:.3e}"
    );
    // Four sweeps: an agreement, and the error at least ten times smaller.
    for dt in [1e-3, 5e-4] {
        let swept = judged(&locked_run(dt), 4);
        println!(
            "model error at four sweeps, dt {dt}: {:.3e}",
            model_error(&swept)
        );
        assert_eq!(swept.verdict(), Verdict::Agrees, "dt {dt}");
        assert!(model_error(&swept) < 0.1 * e_coarse, "dt {dt}");
    }
}
