//! A check a step error alone can fail, confirmed at a quarter of the step
//! (`compare::gates::unconfirmed`): a correct engine whose loop settles
//! late at dt is the paper's landfish, and says where it was judged.

use compare::comparison::{Context, EngineOutcome};
use compare::gates::{Confirmation, GateResult, Quantity};
use compare::{EngineUnderTest, Settings, Storage, Verdict};
use models::Scenario;
use rapier_model::{RapierEngine, MULTIBODY_ACCURACY};

fn rapier() -> EngineUnderTest {
    EngineUnderTest {
        engine: Box::new(RapierEngine::default()),
        accuracy: MULTIBODY_ACCURACY,
    }
}

/// A family scenario's rapier judged without the confirmation, where only
/// its final heading fails, and with it, where it agrees: both outcomes,
/// and the confirmation the agreement stands on.
fn settles_late(name: &str) -> (Scenario, EngineOutcome, EngineOutcome) {
    let scenario = models::family::named(name).expect("a family scenario");
    let context = Context::new(&scenario, Storage::Auto).expect("the reference runs");
    let unconfirmed = context
        .judge(
            &rapier(),
            &Settings {
                confirm: false,
                ..Settings::default()
            },
        )
        .expect("it runs");
    let failed: Vec<Quantity> = unconfirmed
        .gates
        .iter()
        .filter(|g| g.binding() && g.exceeded())
        .map(|g| g.quantity())
        .collect();
    assert_eq!(failed, [Quantity::FinalHeadingError]);
    let outcome = context
        .judge(&rapier(), &Settings::default())
        .expect("it runs");
    assert_eq!(outcome.verdict(), Verdict::Agrees);
    (scenario, unconfirmed, outcome)
}

fn confirmation(outcome: &EngineOutcome) -> &Confirmation {
    outcome
        .refinement
        .as_ref()
        .and_then(|r| r.confirmation.as_ref())
        .expect("confirmed at a finer step")
}

fn final_heading(outcome: &EngineOutcome) -> &GateResult {
    outcome
        .gates
        .iter()
        .find(|g| g.quantity() == Quantity::FinalHeadingError)
        .expect("a final heading check")
}

/// `family-two-step-fixed-202`, a calibration seed of the random family
/// (found among seeds 60–299 by running every closed loop's rapier at its
/// defaults): rapier's heading settles outside the 0.02 rad band at
/// dt = 1e-3 and inside it at dt/4, the only check that fails at dt. Its
/// verdict stands on the quarter step: it agrees, the final heading judged
/// there, and the value at dt stays in the check's basis. Without the
/// confirmation the same run disagrees on that check alone, so the test
/// fails if the confirmation is not made or not used.
#[test]
fn a_loop_that_settles_late_at_dt_is_judged_at_a_quarter_of_it() {
    let (scenario, unconfirmed, outcome) = settles_late("family-two-step-fixed-202");
    let quarter = confirmation(&outcome);
    assert_eq!(quarter.dt, scenario.dt / 4.0);
    assert!(quarter.coarser.is_none());
    let heading = final_heading(&outcome);
    assert_eq!(heading.passed(), Some(true));
    assert!(
        heading.basis().starts_with("judged at dt/4"),
        "{}",
        heading.basis()
    );
    let at_dt = final_heading(&unconfirmed).value();
    assert!(
        heading.basis().contains(&format!("{at_dt:.2e}")),
        "{}",
        heading.basis()
    );
}

/// `family-two-step-fixed-1000606`, the one false alarm of 360 validation
/// seeds judged with the quarter step alone: rapier's heading ends 0.33
/// rad off at dt = 1e-3 against the 0.02 band, 4.05e-2 at dt/4 (fallen
/// eightfold, a step error's trend, still outside the band) and inside it
/// at dt/16. The seed sets no number here: the cut a value must fall by
/// and the depth are [`compare::gates::STEP_ERROR_FALL`] and
/// [`compare::gates::CONFIRMATION_QUARTERS`], and the test fails if the
/// comparison stops at the quarter or does not stand on the sixteenth.
#[test]
fn a_loop_still_settling_late_at_a_quarter_of_dt_is_judged_at_a_sixteenth() {
    let (scenario, unconfirmed, outcome) = settles_late("family-two-step-fixed-1000606");
    let sixteenth = confirmation(&outcome);
    assert_eq!(
        (sixteenth.divisor(), sixteenth.dt),
        (16, scenario.dt / 16.0)
    );
    let quarter = sixteenth
        .coarser
        .as_deref()
        .expect("through the quarter step");
    let at_quarter = quarter
        .gates
        .iter()
        .find(|g| g.quantity() == Quantity::FinalHeadingError)
        .expect("a final heading check at dt/4");
    let at_dt = final_heading(&unconfirmed).value();
    assert!(at_quarter.exceeded(), "{}", at_quarter.basis());
    assert!(compare::gates::fell_like_a_step_error(
        at_dt,
        at_quarter.value()
    ));
    let heading = final_heading(&outcome);
    assert_eq!(heading.passed(), Some(true));
    for said in [
        "judged at dt/16".to_string(),
        format!("{at_dt:.2e}"),
        format!("{:.2e} at dt/4", at_quarter.value()),
    ] {
        assert!(
            heading.basis().contains(&said),
            "{said}: {}",
            heading.basis()
        );
    }
}
