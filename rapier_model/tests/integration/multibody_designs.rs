//! The two multibody trees of `rapier_model::multibody` give the same run:
//! the free-rooted tail (with its angle coordinate seeded, the default) and
//! a chain rooted at the ground through two sliders and a revolute joint,
//! which never uses rapier's free joint. Their agreement shows the seeded
//! free root is the same system, not a second approximation.

use compare::difference::Differences;
use models::run;
use rapier_model::{MultibodyRoot, RapierEngine};

use crate::common::builtin;

/// Largest difference between the two trees (in J_LT, J_RW, θ) allowed.
/// Measured: 0.0 on all three scenarios, bit for bit — the massless sliders
/// add exact zeros to the mass matrix and their world-aligned axes give the
/// tail the same jacobian as the free joint's. The bound leaves room for
/// rounding only, should a rapier version order the sums differently.
const TREES_DIFFERENCE: f64 = 1e-12;

#[test]
fn free_root_and_ground_chain_agree() {
    for name in ["locked", "sine", "heading-k5"] {
        let scenario = builtin(name, 1e-3);
        let free = run(&RapierEngine::default(), &scenario).expect("runs");
        let chain_engine = RapierEngine {
            root: MultibodyRoot::GroundChain,
            ..RapierEngine::default()
        };
        let chain = run(&chain_engine, &scenario).expect("runs");
        let d = Differences::of(&chain, &free);
        println!("{name}: free root vs ground chain {:?}", d.summary().max);
        assert!(
            d.momentum_heading() <= TREES_DIFFERENCE,
            "{name}: {:?}",
            d.summary().max
        );
    }
}
