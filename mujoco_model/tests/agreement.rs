//! MuJoCo against the analytic reference (DOP853 at 1e-12) at each
//! scenario's dt = 1e-3, over the whole run, sampled every 0.01 s.

mod common;

use common::{agreement, builtin, random_open_loop, reference};
use models::Scenario;

/// The open-loop target for max |ΔJ_LT| (kg·m/s), |ΔJ_RW|
/// (kg·m²/s) and |Δθ| (rad). Measured at dt = 1e-3 (see the report):
/// locked 2.2e-4 / 1.2e-4 / 1.8e-4, sine 4.8e-4 / 2.5e-4 / 8.5e-5,
/// locked-c1-negative 2.1e-4 / 1.5e-4 / 3.8e-4.
const OPEN_LOOP_TOLERANCE: f64 = 1e-3;

#[test]
fn open_loop_builtins_agree_with_the_reference_to_1e3() {
    for name in models::builtin_names() {
        let s = builtin(name);
        if s.control.is_closed_loop() {
            continue;
        }
        let a = agreement(&s);
        println!("{name}: {a:?}");
        assert!(
            a.j_lt <= OPEN_LOOP_TOLERANCE,
            "{name}: |ΔJ_LT| = {:e}",
            a.j_lt
        );
        assert!(
            a.j_rw <= OPEN_LOOP_TOLERANCE,
            "{name}: |ΔJ_RW| = {:e}",
            a.j_rw
        );
        assert!(
            a.theta <= OPEN_LOOP_TOLERANCE,
            "{name}: |Δθ| = {:e}",
            a.theta
        );
    }
}

// Closed loop: a pointwise 1e-3 is not a meaningful target, because the loop
// amplifies any difference. The tolerance is derived from the loop's own
// sensitivity, measured on the reference:
//
//   G_q = max_t |q(θ0 + δ) − q(θ0)| / δ,  δ = 1e-6 rad,  q ∈ {J_LT, J_RW, θ}
//
// (linear: G changes by < 1 % from δ = 1e-6 to 1e-5; of the five initial
// values θ, φ, α, J_LT, J_RW, θ is the one the loop amplifies most, so G_θ0
// bounds the others; `cargo run --release -p mujoco_model --example sensitivity` prints the table).
// MuJoCo's modelling error is taken as equivalent to a heading error no
// larger than the open-loop target, ε = 1e-3 rad (MuJoCo's open-loop |Δθ|
// is ≤ 4e-4, 2.5 times inside it); propagated by the loop it gives
// |Δq| ≤ G_q·ε. The G_q below were measured so; the test re-measures them
// and fails if they moved by > 2 %.
//
// Measured |Δq| / (G_q·ε) on the full runs: heading-k5 0.20 / 0.37 / 0.21,
// heading-k10 0.28 / 0.27 / 0.30, two-step 0.35 / 0.13 / 0.25 (J_LT / J_RW /
// θ). The equivalence is a model, not a theorem: on two-step's first stage
// alone (to the switch at 20 s, where G is smaller) the ratios are 1.3 /
// 1.7 / 1.7, see the ignored test below. And for two-step over 60 s,
// G·ε (10.8, 35) exceeds the momenta themselves (|J| ≤ 5.7): the bound holds
// but says little; the two runs part by O(1) after the switch.
const HEADING_ERROR_EQUIVALENT: f64 = 1e-3;

/// (scenario, duration override (s), G_J_LT, G_J_RW, G_θ) measured with
/// δ = 1e-6.
type Case = (&'static str, Option<f64>, [f64; 3]);

const SENSITIVITY: &[Case] = &[
    ("heading-k5", None, [435.4, 1328.0, 241.3]),
    ("heading-k10", None, [615.7, 28440.0, 241.2]),
    ("two-step", None, [10810.0, 35380.0, 4144.0]),
];

/// two-step up to its switch time.
const TWO_STEP_FIRST_STAGE: Case = ("two-step", Some(20.0), [122.5, 366.7, 64.89]);

fn sensitivity(s: &Scenario, delta: f64) -> [f64; 3] {
    let base = reference(s);
    let mut p = s.clone();
    p.initial.theta += delta;
    let perturbed = reference(&p);
    let d = common::differences(&perturbed, &base);
    [d.j_lt / delta, d.j_rw / delta, d.theta / delta]
}

fn check_closed_loop(case: &Case) {
    let (name, duration, measured) = case;
    let mut s = builtin(name);
    if let Some(d) = duration {
        s.duration = *d;
    }
    let g = sensitivity(&s, 1e-6);
    for (live, recorded) in g.iter().zip(measured) {
        assert!(
            (live / recorded - 1.0).abs() < 0.02,
            "{name}: sensitivity {live} no longer the recorded {recorded}"
        );
    }
    let a = agreement(&s);
    let tol = measured.map(|g| g * HEADING_ERROR_EQUIVALENT);
    println!(
        "{name} ({} s): {a:?}, tolerances {tol:?}, ratios {:.2} {:.2} {:.2}",
        s.duration,
        a.j_lt / tol[0],
        a.j_rw / tol[1],
        a.theta / tol[2]
    );
    assert!(
        a.j_lt <= tol[0],
        "{name}: |ΔJ_LT| = {:e} > {:e}",
        a.j_lt,
        tol[0]
    );
    assert!(
        a.j_rw <= tol[1],
        "{name}: |ΔJ_RW| = {:e} > {:e}",
        a.j_rw,
        tol[1]
    );
    assert!(
        a.theta <= tol[2],
        "{name}: |Δθ| = {:e} > {:e}",
        a.theta,
        tol[2]
    );
}

#[test]
fn closed_loop_builtins_agree_within_the_sensitivity_derived_tolerance() {
    for case in SENSITIVITY {
        check_closed_loop(case);
    }
}

/// Fails: measured |ΔJ_LT| 0.158, |ΔJ_RW| 0.641, |Δθ| 0.109 against
/// G·ε = 0.122, 0.367, 0.065 (ratios 1.3, 1.7, 1.7). In this stage the head
/// spins up fastest, and MuJoCo's first-order error per unit time is larger
/// than the open-loop runs' that ε was read from.
#[test]
#[ignore = "fails: on two-step's first 20 s MuJoCo's error is 1.3-1.7x the sensitivity-derived bound"]
fn two_step_first_stage_agrees_within_the_sensitivity_derived_tolerance() {
    check_closed_loop(&TWO_STEP_FIRST_STAGE);
}

#[test]
fn every_closed_loop_builtin_has_a_recorded_sensitivity() {
    for name in models::builtin_names() {
        if builtin(name).control.is_closed_loop() {
            assert!(
                SENSITIVITY.iter().any(|(n, ..)| *n == name),
                "{name}: measure its sensitivity (examples/sensitivity.rs) and add it"
            );
        }
    }
}

/// Seeds of `random_open_loop`: even ones lock the head, odd ones drive it
/// with a sine gait.
const LOCKED_SEEDS: [u64; 3] = [2, 4, 6];
const SINE_SEEDS: [u64; 3] = [1, 3, 7];

#[test]
fn random_locked_scenarios_agree_to_1e3() {
    for seed in LOCKED_SEEDS {
        let s = random_open_loop(seed);
        let a = agreement(&s);
        println!("{}: {a:?}", s.name);
        assert!(
            a.j_lt.max(a.j_rw).max(a.theta) <= OPEN_LOOP_TOLERANCE,
            "{}: {a:?}",
            s.name
        );
    }
}

/// Fails: at dt = 1e-3 these random gaits (faster than the paper's) reach
/// max |ΔJ_LT| 1.2e-3, 2.9e-3, 2.0e-3 (seeds 1, 3, 7). The excess is
/// MuJoCo's first-order Euler integration error, not slip (a smaller slip
/// by a 1.5x faster friction correction left |ΔJ| unchanged); it halves
/// with dt, see `random_sine_scenarios_agree_to_1e3_at_quarter_dt`.
#[test]
#[ignore = "fails at dt = 1e-3: measured max |ΔJ| up to 2.9e-3 on fast random gaits (first-order integration error)"]
fn random_sine_scenarios_agree_to_1e3() {
    // Every seed is run and printed before any assertion, so one run reports
    // all the measured values.
    let worst: Vec<(String, f64)> = SINE_SEEDS
        .iter()
        .map(|&seed| {
            let s = random_open_loop(seed);
            let a = agreement(&s);
            println!("{}: {a:?}", s.name);
            (s.name, a.j_lt.max(a.j_rw).max(a.theta))
        })
        .collect();
    for (name, w) in worst {
        assert!(w <= OPEN_LOOP_TOLERANCE, "{name}: max difference {w:e}");
    }
}

#[test]
fn random_sine_scenarios_agree_to_1e3_at_quarter_dt() {
    for seed in SINE_SEEDS {
        let mut s = random_open_loop(seed);
        s.dt /= 4.0;
        let a = agreement(&s);
        println!("{} at dt = {}: {a:?}", s.name, s.dt);
        assert!(
            a.j_lt.max(a.j_rw).max(a.theta) <= OPEN_LOOP_TOLERANCE,
            "{}: {a:?}",
            s.name
        );
    }
}
