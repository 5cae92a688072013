//! The 2 % parameter errors of one sign that MuJoCo's correctness checks
//! do not see on the two-step built-ins when the loop is refined over whole
//! runs (`Steps::Halving`), pinned as measured: the whole runs at dt, dt/2
//! and dt/4 part after the switch, so the shadow windows' extrapolation is
//! loose, and the other sign of each is caught below 0.3 %. Refined over
//! windows restarted at the reference's state (the default), every one of
//! them is caught. If that changes either way, this test fails.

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
        for (settings, expected) in [
            (whole, Verdict::Agrees),
            (Settings::default(), Verdict::Disagrees),
        ] {
            let c = comparison::run(&s, &mutants, &settings).expect("runs");
            for e in &c.engines {
                assert_eq!(
                    e.verdict(),
                    expected,
                    "{scenario} {} ({:?}): {:?}",
                    e.engine,
                    settings.steps,
                    e.gates
                        .iter()
                        .filter(|g| g.binding() && g.exceeded())
                        .map(|g| (g.quantity(), g.ratio()))
                        .collect::<Vec<_>>()
                );
            }
        }
    }
}
