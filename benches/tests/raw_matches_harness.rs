//! The raw loops of the benches reproduce their harness engines bit for
//! bit, so that `rapier/raw` and `mujoco/raw` time the same computation as
//! `rapier/harness` and `mujoco/harness`. A change to either engine that
//! the raw loop does not follow fails here, under `cargo xtask test`,
//! instead of only when the benches run.

use benches::{check_raw_matches_harness, BENCH_DT};

/// What the `engines` and `profile` benches time: one second of `sine` at
/// dt = 1e-3.
#[test]
fn raw_loops_match_their_engines_on_the_bench_scenario() {
    check_raw_matches_harness(&benches::scenario(BENCH_DT));
}

/// A closed loop through its switch of law: `two-step-20s` to one second past
/// its switch at 20 s, so that the raw loops' command follows the heading
/// and the schedule as the engines' does.
#[test]
fn raw_loops_match_their_engines_through_a_closed_loop_switch() {
    let mut scenario = models::builtin("two-step-20s").expect("`two-step-20s` is built in");
    scenario.duration = 21.0;
    scenario.sample = 1.0;
    scenario
        .validate()
        .expect("21 s of `two-step-20s` is a valid scenario");
    check_raw_matches_harness(&scenario);
}
