//! Verdicts derived from the checks, on real runs of the analytic RK4
//! engine (the only engine this crate knows besides the reference): not
//! judged is never passed, a comparison with nothing judged is
//! inconclusive, and the accuracy figures bind only where held.

use compare::comparison;
use compare::gates::{Family, Quantity};
use compare::mutant::{Mutant, Param};
use compare::verdict::Counts;
use compare::{EngineUnderTest, Policy, Settings, Verdict};
use models::{Accuracy, Convergence, Measured};

fn rk4(accuracy: Accuracy) -> EngineUnderTest {
    EngineUnderTest {
        engine: Box::new(analytic::Rk4Engine),
        accuracy,
    }
}

fn short(name: &str) -> models::Scenario {
    let mut s = models::builtin(name).unwrap();
    s.duration = 4.0;
    s
}

/// RK4 at rounding level: its agreement is its correctness claim, and a
/// mutant fails it.
#[test]
fn an_engine_at_rounding_level_agrees_and_its_mutant_does_not() {
    let s = short("sine");
    let engines = [
        rk4(analytic::RK4_ACCURACY),
        EngineUnderTest {
            engine: Box::new(Mutant::new(
                Box::new(analytic::Rk4Engine),
                vec![(Param::MH, 1.001)],
                None,
            )),
            accuracy: analytic::RK4_ACCURACY,
        },
    ];
    let c = comparison::run(&s, &engines, &Settings::default()).unwrap();
    let (right, wrong) = (&c.engines[0], &c.engines[1]);
    assert_eq!(right.verdict(), Verdict::Agrees, "{:?}", right.gates);
    assert_eq!(wrong.verdict(), Verdict::Disagrees, "{:?}", wrong.gates);
    let agreement = right
        .gates
        .iter()
        .find(|g| g.quantity() == Quantity::MomentumHeadingError)
        .unwrap();
    assert_eq!(agreement.family(), Family::Correctness);
    // The torque check would compare the model's torque with itself.
    let torque = right
        .gates
        .iter()
        .find(|g| g.quantity() == Quantity::TorqueError)
        .unwrap();
    assert!(!torque.judged() && torque.passed().is_none(), "{torque:?}");
}

/// An engine that states a step error, compared without its refinement:
/// every correctness check is not judged, none counts as passed, and the
/// verdict is inconclusive; held to its accuracy, the figures decide.
#[test]
fn without_refinement_an_engine_with_a_step_error_is_inconclusive_unless_held() {
    let s = short("locked");
    let stated = Accuracy {
        agreement_relative: Some(Measured::new(1.0, "test")),
        convergence: Some(Convergence {
            order: 1,
            model_error: Measured::new(0.0, "test"),
        }),
        ..analytic::RK4_ACCURACY
    };
    let settings = Settings {
        refine: false,
        ..Settings::default()
    };
    let c = comparison::run(&s, &[rk4(stated)], &settings).unwrap();
    let e = &c.engines[0];
    assert_eq!(e.verdict(), Verdict::Inconclusive, "{:?}", e.gates);
    let binding = Counts::of(e.gates.iter().filter(|g| g.binding()));
    assert_eq!((binding.judged, binding.passed), (0, 0), "{binding:?}");
    assert!(binding.not_judged >= 3, "{binding:?}");
    assert!(e
        .gates
        .iter()
        .filter(|g| g.family() == Family::Accuracy)
        .all(|g| !g.binding()));

    let held = Settings {
        policy: Policy {
            hold_accuracy: true,
        },
        ..settings
    };
    let c = comparison::run(&s, &[rk4(stated)], &held).unwrap();
    assert_eq!(c.engines[0].verdict(), Verdict::Agrees);
    // A figure held and exceeded disagrees: the same run against an
    // impossible position figure.
    let impossible = Accuracy {
        position: Some(Measured::new(0.0, "test")),
        ..stated
    };
    let c = comparison::run(&s, &[rk4(impossible)], &held).unwrap();
    assert_eq!(c.engines[0].verdict(), Verdict::Disagrees);
    let c = comparison::run(&s, &[rk4(impossible)], &settings).unwrap();
    assert_eq!(
        c.engines[0].verdict(),
        Verdict::Inconclusive,
        "a figure not held decides nothing"
    );
}

/// The line states the verdict, the count of judged checks and what was
/// not judged, by name.
#[test]
fn the_verdict_line_names_what_was_not_judged() {
    let s = short("locked");
    let stated = Accuracy {
        convergence: Some(Convergence {
            order: 1,
            model_error: Measured::new(0.0, "test"),
        }),
        ..analytic::RK4_ACCURACY
    };
    let settings = Settings {
        refine: false,
        ..Settings::default()
    };
    let c = comparison::run(&s, &[rk4(stated)], &settings).unwrap();
    let line = compare::verdict::line(&c.engines[0], &s.name);
    assert!(
        line.starts_with("analytic: inconclusive on locked"),
        "{line}"
    );
    assert!(line.contains("0 checks judged"), "{line}");
    assert!(
        line.contains("3 not judged (no runs at dt/2 and dt/4): model error, shadow window model error, median shadow window model error"),
        "{line}"
    );
}
