//! A mutant judged first on its unmutated engine's refinement
//! (`compare::borrowed`): a failure taken from borrowed runs is one the
//! mutant's own refinement makes too, and a pass is never taken from them.

use compare::comparison::Context;
use compare::gates::Quantity;
use compare::mutant::{Mutant, Param};
use compare::{EngineUnderTest, Settings, Storage, Verdict};
use rapier_model::{RapierEngine, MULTIBODY_ACCURACY};

fn rapier(scales: Vec<(Param, f64)>) -> EngineUnderTest {
    EngineUnderTest {
        engine: Box::new(Mutant::new(Box::new(RapierEngine::default()), scales, None)),
        accuracy: MULTIBODY_ACCURACY,
    }
}

/// On an open loop (`sine`, whole runs) and a closed one (`heading-k5`,
/// restarted windows): mutants of 0.01 % (the power search's first
/// factor) of a trunk and a head parameter, both signs, each caught on
/// borrowed runs only where its own refinement fails its model error; at
/// least one of them is caught so, so that the borrowed path is taken at
/// all. (`cargo xtask measure borrowing` holds it on random scenarios.)
#[test]
fn a_failure_on_borrowed_runs_is_one_on_the_mutants_own() {
    let settings = Settings::default();
    let mut caught_borrowed = 0;
    for name in ["sine", "heading-k5"] {
        let scenario = models::builtin(name).expect("a built-in");
        let context = Context::new(&scenario, Storage::Memory).expect("the reference runs");
        let unmutated = context
            .judge(&rapier(Vec::new()), &settings)
            .expect("it runs");
        assert_eq!(unmutated.verdict(), Verdict::Agrees, "{name}");
        assert!(unmutated.levels.is_some(), "{name}: no runs to borrow");
        for param in [Param::IT, Param::MH] {
            for factor in [1.0001, 0.9999] {
                let mutant = || rapier(vec![(param, factor)]);
                let tried = context
                    .judge_mutant(&mutant(), &unmutated, &settings, &|_| false)
                    .expect("it runs");
                let Some(b) = tried.refinement.as_ref().and_then(|r| r.borrowed) else {
                    continue;
                };
                caught_borrowed += 1;
                assert_eq!(tried.verdict(), Verdict::Disagrees);
                let own = context.judge(&mutant(), &settings).expect("it runs");
                let model = own
                    .gates
                    .iter()
                    .find(|g| g.quantity() == Quantity::ModelError)
                    .expect("a model-error check");
                println!(
                    "{name} {} × {factor}: borrowed (ρ {:.2e}, c {:.2e}), own model error {:.2} × its limit",
                    param.name(),
                    b.relative_effect,
                    b.step_correction,
                    model.ratio()
                );
                assert!(
                    model.exceeded(),
                    "{name} {} × {factor}: {model:?}",
                    param.name()
                );
            }
        }
    }
    assert!(caught_borrowed > 0);
}

/// A mutant too small to fail passes on borrowed runs and is judged again
/// on its own: its refinement is its own, and it agrees.
#[test]
fn a_pass_on_borrowed_runs_is_judged_again_on_the_mutants_own() {
    let settings = Settings::default();
    let scenario = models::builtin("sine").expect("a built-in");
    let context = Context::new(&scenario, Storage::Memory).expect("the reference runs");
    let unmutated = context
        .judge(&rapier(Vec::new()), &settings)
        .expect("it runs");
    let tried = context
        .judge_mutant(
            &rapier(vec![(Param::MT, 1.0 + 1e-9)]),
            &unmutated,
            &settings,
            &|_| false,
        )
        .expect("it runs");
    let refinement = tried.refinement.as_ref().expect("refined");
    assert!(refinement.borrowed.is_none());
    assert!(tried.levels.is_some(), "refined on its own runs");
    assert_eq!(tried.verdict(), Verdict::Agrees);
}
