//! The 2 % parameter errors of one sign that MuJoCo's correctness checks
//! do not see on the two-step built-ins when the loop is refined over whole
//! runs (`Steps::Halving`), pinned as measured: the whole runs at dt, dt/2
//! and dt/4 part after the switch, so the shadow windows' extrapolation is
//! loose, and the other sign of each is caught below 0.3 %. Refined over
//! windows restarted at the reference's state (the default), every one of
//! them is caught. If that changes either way, this test fails.

use compare::gates::Quantity;
use compare::mutant::{Mutant, Param};
use compare::{comparison, EngineUnderTest, Settings, Verdict};
use mujoco_model::{MujocoEngine, ACCURACY};

use crate::common::builtin;

/// (built-in, parameter, factor): each measured to agree over whole runs.
const KNOWN: [(&str, Param, f64); 4] = [
    ("two-step", Param::IH, 0.98),
    ("two-step", Param::MT, 1.02),
    ("two-step-20s", Param::MT, 1.02),
    ("two-step-20s", Param::B, 0.98),
];

#[test]
fn the_two_step_misses_of_whole_runs_are_caught_over_restarted_windows() {
    for scenario in ["two-step", "two-step-20s"] {
        let s = builtin(scenario);
        // The scenario's mutants side by side, one comparison.
        let mutants: Vec<EngineUnderTest> = KNOWN
            .iter()
            .filter(|(name, _, _)| *name == scenario)
            .map(|&(_, param, factor)| EngineUnderTest {
                engine: Box::new(Mutant::new(
                    Box::new(MujocoEngine::default()),
                    vec![(param, factor)],
                    None,
                )),
                accuracy: ACCURACY,
            })
            .collect();
        let whole = Settings {
            steps: compare::Steps::Halving,
            ..Settings::default()
        };
        let c = comparison::run(&s, &mutants, &whole).expect("runs");
        for e in &c.engines {
            assert_eq!(e.verdict(), Verdict::Agrees, "{scenario} {}", e.engine);
        }
        // Over restarted windows, beside MuJoCo itself: on `two-step` it
        // fails its own model error (1.04 × its limit, a known limit), so a
        // mutant's disagreement says something only where its model error
        // stands well above the unmutated engine's. Measured with `landfish
        // compare --scenario two-step --engines
        // 'mujoco,mujoco+i_h*0.98,mujoco+m_t*1.02'` (and two-step-20s with
        // m_t*1.02, b*0.98): the mutants at 283–605 × their limits, MuJoCo
        // at 0.96–1.04, so the factor 3 below is far from both.
        let mut both = vec![EngineUnderTest {
            engine: Box::new(MujocoEngine::default()),
            accuracy: ACCURACY,
        }];
        both.extend(mutants);
        let c = comparison::run(&s, &both, &Settings::default()).expect("runs");
        let model = |e: &comparison::EngineOutcome| {
            e.gates
                .iter()
                .find(|g| g.quantity() == Quantity::ModelError)
                .map(|g| g.ratio())
                .expect("a model-error check")
        };
        let unmutated = model(&c.engines[0]);
        for e in &c.engines[1..] {
            assert_eq!(e.verdict(), Verdict::Disagrees, "{scenario} {}", e.engine);
            assert!(
                model(e) > 1.0 && model(e) > FAR_ABOVE * unmutated,
                "{scenario} {}: model error at {:.3} of its limit, MuJoCo itself at {unmutated:.3}",
                e.engine,
                model(e)
            );
        }
    }
}

/// How many times the unmutated engine's model error (as a fraction of its
/// limit) a mutant's must reach to count as caught beside it.
const FAR_ABOVE: f64 = 3.0;
