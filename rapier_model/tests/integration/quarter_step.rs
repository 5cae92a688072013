//! A check a step error alone can fail, confirmed at a quarter of the step
//! (`compare::gates::unconfirmed`): a correct engine whose loop settles
//! late at dt is the paper's landfish, and says where it was judged.

use compare::comparison::Context;
use compare::gates::Quantity;
use compare::{EngineUnderTest, Settings, Storage, Verdict};
use rapier_model::{RapierEngine, MULTIBODY_ACCURACY};

fn rapier() -> EngineUnderTest {
    EngineUnderTest {
        engine: Box::new(RapierEngine::default()),
        accuracy: MULTIBODY_ACCURACY,
    }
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
    let scenario = models::family::named("family-two-step-fixed-202").expect("a family scenario");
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
    let confirmation = outcome
        .refinement
        .as_ref()
        .and_then(|r| r.confirmation.as_ref())
        .expect("confirmed at a quarter of the step");
    assert_eq!(confirmation.dt, scenario.dt / 4.0);
    let heading = outcome
        .gates
        .iter()
        .find(|g| g.quantity() == Quantity::FinalHeadingError)
        .expect("a final heading check");
    assert_eq!(heading.passed(), Some(true));
    assert!(
        heading.basis().starts_with("judged at dt/4"),
        "{}",
        heading.basis()
    );
    let at_dt = unconfirmed
        .gates
        .iter()
        .find(|g| g.quantity() == Quantity::FinalHeadingError)
        .expect("a final heading check");
    assert!(
        heading.basis().contains(&format!("{:.2e}", at_dt.value())),
        "{}",
        heading.basis()
    );
}
