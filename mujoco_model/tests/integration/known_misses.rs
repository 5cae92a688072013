//! The 2 % parameter errors of one sign that MuJoCo's correctness checks
//! do not see on the two-step built-ins, pinned as measured (the power
//! table in docs/results.md, "Detection power", and the known limits): the
//! runs at dt, dt/2 and dt/4 part after the switch, so the shadow windows'
//! extrapolation is loose, and the other sign of each is caught below
//! 0.3 %. If one of them starts to be caught, this test fails and the known
//! limit is to be revisited.

use compare::mutant::{Mutant, Param};
use compare::{comparison, EngineUnderTest, Settings, Verdict};
use mujoco_model::{MujocoEngine, ACCURACY};

use crate::common::builtin;

/// (built-in, parameter, factor): each measured to agree.
const KNOWN: [(&str, Param, f64); 4] = [
    ("two-step", Param::IH, 0.98),
    ("two-step", Param::MT, 1.02),
    ("two-step-20s", Param::MT, 1.02),
    ("two-step-20s", Param::B, 0.98),
];

#[test]
fn the_known_two_step_misses_still_agree() {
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
        let c = comparison::run(&s, &mutants, &Settings::default()).expect("runs");
        for e in &c.engines {
            assert_eq!(
                e.verdict(),
                Verdict::Agrees,
                "{scenario} {}: {:?}",
                e.engine,
                e.gates
                    .iter()
                    .filter(|g| g.binding() && g.exceeded())
                    .map(|g| g.quantity())
                    .collect::<Vec<_>>()
            );
        }
    }
}
