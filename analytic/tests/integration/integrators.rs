//! The two integrators against each other and against the invariants of the
//! locked head (Section 4).

use crate::common;
use compare::difference::Differences;

use analytic::{AdaptiveEngine, Rk4Engine};
use models::{Control, Scenario, Trajectory};

fn run(engine: &dyn models::Engine, scenario: &Scenario) -> Trajectory {
    models::run(engine, scenario).expect("analytic runs do not fail")
}

/// The worst state or momentum difference between RK4 at `dt` and the
/// reference, sampled every `sample` seconds.
fn rk4_error(scenario: &Scenario, dt: f64, sample: f64) -> f64 {
    let mut s = scenario.clone();
    s.dt = dt;
    s.sample = sample;
    let rk4 = run(&Rk4Engine, &s);
    let reference = run(&AdaptiveEngine::default(), &s);
    let max = Differences::of(&rk4, &reference).summary().max;
    [max.x, max.y, max.theta, max.phi, max.j_lt, max.j_rw]
        .into_iter()
        .fold(0.0, f64::max)
}

#[test]
fn rk4_at_1e3_matches_the_adaptive_reference_on_locked() {
    // The RK4 engine's stated accuracy, over the whole run.
    let scenario = models::builtin("locked").unwrap();
    let error = rk4_error(&scenario, 1e-3, scenario.sample);
    let bound = analytic::RK4_ACCURACY.agreement.limit;
    println!("locked: RK4 dt = 1e-3 vs DOP853: {error:.3e}");
    assert!(
        error <= bound,
        "RK4 differs from the reference by {error:e}"
    );
}

#[test]
fn rk4_is_fourth_order() {
    // Halving dt must divide the error by about 2⁴ = 16. The dts are large
    // enough that the error (≥ 1e-9) stands far above the reference's
    // (≈ 1e-12) and small enough to be in the asymptotic range. A band of
    // ±0.4 on the observed order separates fourth order from third or fifth.
    // `two-step` runs 30 s so that its switch at t = 20 s, where α̇ jumps,
    // is inside: each step must use the law of the stage it belongs to, or
    // the order falls to one.
    for (name, duration) in [("sine", 10.0), ("heading-k5", 10.0), ("two-step", 30.0)] {
        let mut scenario = models::builtin(name).unwrap();
        scenario.duration = duration;
        let dts = [0.04, 0.02, 0.01];
        let errors: Vec<f64> = dts
            .iter()
            .map(|&dt| rk4_error(&scenario, dt, 0.04))
            .collect();
        for pair in errors.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            println!(
                "{name}: error {:.3e} -> {:.3e}, ratio {:.2}, observed order {order:.2}",
                pair[0],
                pair[1],
                pair[0] / pair[1]
            );
            assert!(
                (3.6..=4.4).contains(&order),
                "{name}: observed order {order:.2} is not 4"
            );
        }
    }
}

#[test]
fn kinetic_energy_is_conserved_with_a_locked_head() {
    // With α = 0 the wheel's constraint force does no work, so T is constant.
    let mut rng = common::rng(11);
    let mut scenarios = vec![models::builtin("locked").unwrap()];
    scenarios.extend((0..4).map(|_| common::random_scenario(&mut rng, "locked", 20.0)));
    for scenario in scenarios {
        let trajectory = run(&AdaptiveEngine::default(), &scenario);
        let e0 = trajectory.samples[0].kinetic_energy;
        let drift = trajectory
            .samples
            .iter()
            .map(|s| (s.kinetic_energy - e0).abs() / e0)
            .fold(0.0, f64::max);
        println!(
            "{}: relative kinetic-energy drift {drift:.3e}",
            scenario.name
        );
        assert!(
            drift <= 1e-10,
            "{}: energy drifts by {drift:e}",
            scenario.name
        );
    }
}

/// Largest rise of V from one sample to the next, relative to V(0).
fn largest_rise_of_v(scenario: &Scenario, trajectory: &Trajectory) -> f64 {
    let phi0 = scenario.initial.phi;
    let v: Vec<f64> = trajectory
        .samples
        .iter()
        .map(|s| scenario.params.lyapunov(s.momenta, phi0))
        .collect();
    v.windows(2).map(|w| w[1] - w[0]).fold(f64::MIN, f64::max) / v[0]
}

#[test]
fn lyapunov_function_does_not_increase_where_c1_j_lt_is_positive() {
    // Eq. (12): V̇ = −4c₁/(MD)·J_LT·(…)², so V cannot rise while c₁·J_LT > 0,
    // and J̇_LT = c₁θ̇² keeps that sign once it holds. The slack is rounding:
    // V is a square of numbers of order one, each sample carries ≈1e-12 of
    // integration error.
    let mut rng = common::rng(12);
    let mut checked = 0;
    while checked < 6 {
        let mut scenario = common::random_scenario(&mut rng, "locked", 30.0);
        let c1 = scenario.params.c1(scenario.initial.phi);
        if c1 * scenario.initial.j_lt <= 0.0 {
            scenario.initial.j_lt = -scenario.initial.j_lt;
        }
        let trajectory = run(&AdaptiveEngine::default(), &scenario);
        let rise = largest_rise_of_v(&scenario, &trajectory);
        println!(
            "c1 = {c1:.3}, J_LT0 = {:.3}: largest rise of V / V0 = {rise:.3e}",
            scenario.initial.j_lt
        );
        assert!(rise <= 1e-11, "V rose by {rise:e} of V(0)");
        checked += 1;
    }
}

#[test]
fn lyapunov_function_rises_while_c1_j_lt_is_negative() {
    // The `locked` figure starts with J_LT = −1 < 0 < c₁: eq. (12) then makes
    // V rise until J_LT changes sign, so "V non-increasing for a locked head"
    // holds only where c₁·J_LT > 0, as Section 4 says.
    let scenario = models::builtin("locked").unwrap();
    let trajectory = run(&AdaptiveEngine::default(), &scenario);
    let phi0 = scenario.initial.phi;
    let c1 = scenario.params.c1(phi0);
    let mut checked = 0;
    for w in trajectory.samples.windows(2) {
        let j_lt = 0.5 * (w[0].momenta.j_lt + w[1].momenta.j_lt);
        let dv = scenario.params.lyapunov(w[1].momenta, phi0)
            - scenario.params.lyapunov(w[0].momenta, phi0);
        // Away from J_LT = 0 and from the equilibrium, where V̇ vanishes.
        if j_lt.abs() > 0.05 && dv.abs() > 1e-9 {
            assert_eq!(
                dv > 0.0,
                c1 * j_lt < 0.0,
                "V̇ has the wrong sign at t = {}",
                w[0].state.t
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "too few samples to check ({checked})");
}

#[test]
fn denominator_d_is_positive_for_every_phi() {
    let mut rng = common::rng(13);
    for _ in 0..2000 {
        let params = common::random_params(&mut rng);
        for i in 0..720 {
            let phi = -std::f64::consts::PI + i as f64 * std::f64::consts::PI / 360.0;
            assert!(params.d(phi) > 0.0, "D({phi}) <= 0 for {params:?}");
        }
    }
}

#[test]
fn locked_control_keeps_phi_fixed() {
    let scenario = models::builtin("locked").unwrap();
    assert_eq!(scenario.control, Control::Locked);
    let trajectory = run(&Rk4Engine, &scenario);
    assert!(trajectory
        .samples
        .iter()
        .all(|s| s.state.phi == scenario.initial.phi && s.state.alpha == 0.0));
}
