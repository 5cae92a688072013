//! MuJoCo against the reference at each scenario's dt = 1e-3, over the
//! whole run, sampled every 0.01 s, judged by the gates the comparison
//! builds from [`ACCURACY`]: open loop the limit is the stated agreement,
//! ACCURACY.agreement.limit = 1e-3; closed loop it is that times the
//! scenario's amplification A (`compare::amplification`, a change of θ0 by
//! 1e-8 on the reference).
//!
//! Every number below was measured with
//! `cargo test -p mujoco_model --release --test integration agreement -- --nocapture`,
//! which prints each one.

use compare::gates::GateResult;
use models::Scenario;
use mujoco_model::ACCURACY;

use crate::common::{builtin, judge, measure, random_open_loop};

/// Asserts `value` lies within ±[`BAND`] of `measured`: used where a run
/// is known to exceed its bound, so that the excess is pinned rather than
/// skipped, and where a gate cannot fail; either way a change is noticed.
///
/// The band: two-step's first stage and the random sine gaits moved by at
/// most 6e-5 relative when sampled every 1e-3 s instead of 0.01 s,
/// translated by (3, −2) m, or rotated by +1 or −0.7 rad (θ0 and every
/// θ_d); they, heading-k10 and two-step did not move in five digits with
/// 60 noslip iterations, noslip tolerance 1e-12 or solver tolerance 1e-10.
/// ±5 % is over 500 times that spread, room for another platform's
/// rounding, and still notices a change of the error by a twentieth.
fn assert_at_measured(what: &str, value: f64, measured: f64) {
    let relative = value / measured - 1.0;
    assert!(
        relative.abs() <= BAND,
        "{what}: {value:.5e} is {:+.2} % from the measured {measured:.5e}",
        100.0 * relative
    );
}

const BAND: f64 = 0.05;

fn print_gates(name: &str, amplification: Option<f64>, gates: &[GateResult]) {
    println!("{name}: A = {amplification:?}");
    for g in gates {
        println!(
            "  {:?}: {:.4e} / limit {:.4e} = {:.4}{}",
            g.quantity(),
            g.value(),
            g.limit(),
            g.value() / g.limit(),
            if g.judged() {
                ""
            } else {
                " (cannot fail here)"
            }
        );
    }
}

/// Measured max |ΔJ_LT| / |ΔJ_RW| / |Δθ| at dt = 1e-3 (4 MuJoCo steps a
/// harness step): locked 5.96e-5 / 3.18e-5 / 4.33e-5, sine 1.19e-4 /
/// 6.20e-5 / 2.09e-5, locked-c1-negative 5.60e-5 / 3.37e-5 / 6.33e-5. The
/// other gates, measured: slip over its first-order scale (in the harness
/// step dt) 0.2375 (locked and locked-c1-negative), 0.068 (sine); energy
/// drift 1.17e-5 (locked), 3.23e-5 (locked-c1-negative, 60 s); hinge error
/// ≤ 1.2e-7 rad.
#[test]
fn open_loop_builtins_pass_every_gate_of_the_stated_accuracy() {
    for name in models::builtin_names() {
        let s = builtin(name);
        if s.control.is_closed_loop() {
            continue;
        }
        let judged = judge(&s);
        let d = judged.metrics.max_abs_error;
        print_gates(name, judged.amplification, &judged.gates);
        println!(
            "  |ΔJ_LT| {:.3e}, |ΔJ_RW| {:.3e}, |Δθ| {:.3e}",
            d.j_lt, d.j_rw, d.theta
        );
        for (what, value) in [("|ΔJ_LT|", d.j_lt), ("|ΔJ_RW|", d.j_rw), ("|Δθ|", d.theta)] {
            assert!(
                value <= ACCURACY.agreement.limit,
                "{name}: {what} = {value:e}"
            );
        }
        for g in &judged.gates {
            assert!(!g.exceeded(), "{name}: {g:?}");
        }
    }
}

/// Measured, agreement gate (max |ΔJ_LT|, |ΔJ_RW|, |Δθ| over 1e-3·A), at
/// 4 MuJoCo steps a harness step: heading-k5 0.0736 / 1.327 (A = 1327) =
/// 0.055; heading-k10 2.874 / 28.44 (A = 2.844e4) = 0.101; two-step-20s
/// 5.024 / 35.37 (A = 3.537e4) = 0.142 (at one step: 0.372, 0.267, 0.129);
/// two-step (switching once settled) 2.763 / 23.80 (A = 2.380e4) = 0.116.
/// On heading-k10 and both two-steps the limit exceeds the range the
/// reference sweeps, so the gate cannot fail there and says so; for those
/// the test pins the measured value instead (±[`BAND`]), the
/// only way a change would be noticed. Final headings are within the
/// settling band: 1.9e-3 rad (heading-k5), 2.1e-3 rad (heading-k10).
#[test]
fn closed_loop_builtins_pass_every_gate_of_the_stated_accuracy_times_the_amplification() {
    let vacuous_measured = [
        ("heading-k10", 2.874),
        ("two-step", 2.763),
        ("two-step-20s", 5.024),
    ];
    for name in models::builtin_names() {
        let s = builtin(name);
        if !s.control.is_closed_loop() {
            continue;
        }
        let judged = judge(&s);
        print_gates(name, judged.amplification, &judged.gates);
        for g in &judged.gates {
            assert!(!g.exceeded(), "{name}: {g:?}");
        }
        let agreement = judged.agreement();
        match vacuous_measured.iter().find(|(n, _)| *n == name) {
            Some((_, measured)) => {
                assert!(!agreement.judged(), "{name}: {agreement:?}");
                assert_at_measured(name, agreement.value(), *measured);
            }
            None => assert!(agreement.judged(), "{name}: {agreement:?}"),
        }
    }
}

/// two-step up to its switch at t = 20 s, where the head spins up fastest.
/// The first 20 s of two-step: its first stage's heading law alone (a
/// stage that would switch at the run's end is refused as input).
fn two_step_first_stage() -> Scenario {
    let mut s = builtin("two-step-20s");
    s.name = "two-step (first stage)".to_string();
    s.duration = 20.0;
    let models::Control::TwoStep { stages } = &s.control else {
        panic!("two-step is a two-step controller")
    };
    s.control = models::Control::Heading {
        k: stages[0].k,
        theta_d: stages[0].theta_d,
    };
    s.validate().expect("a valid scenario");
    s
}

/// On two-step's first 20 s, where the head spins up fastest, MuJoCo at
/// one step a harness step exceeded the amplified accuracy (1.747 × the
/// limit 1e-3·A, A = 366.7: its first-order error per unit time is larger
/// there than in the open-loop runs the bound was read from). At 4 steps a
/// harness step (the physics step rapier takes) it is within it: measured
/// 0.1567 against 0.3667, 0.427 of the limit.
#[test]
fn two_step_first_stage_is_within_the_amplified_accuracy() {
    let s = two_step_first_stage();
    let judged = judge(&s);
    print_gates(&s.name, judged.amplification, &judged.gates);
    let agreement = judged.agreement();
    assert!(agreement.judged(), "{agreement:?}");
    assert!(!agreement.exceeded(), "{agreement:?}");
    assert_at_measured(&s.name, agreement.value() / agreement.limit(), 0.4275);
}

/// Seeds of `random_open_loop`: even ones lock the head, odd ones drive it
/// with a sine gait.
const LOCKED_SEEDS: [u64; 3] = [2, 4, 6];
const SINE_SEEDS: [u64; 3] = [1, 3, 7];

/// Measured max |ΔJ_LT|, |ΔJ_RW|, |Δθ| 1.22e-5, 1.76e-5, 2.09e-5 (seeds 2,
/// 4, 6).
#[test]
fn random_locked_scenarios_agree_within_the_stated_accuracy() {
    for seed in LOCKED_SEEDS {
        let s = random_open_loop(seed);
        let d = measure(&s).max_abs_error;
        println!("{}: {d:?}", s.name);
        assert!(
            d.momentum_heading() <= ACCURACY.agreement.limit,
            "{}: {d:?}",
            s.name
        );
    }
}

/// These random gaits, faster than the paper's, exceeded the open-loop
/// bound of 1e-3 at dt = 1e-3 with one MuJoCo step a harness step (1.19e-3,
/// 2.86e-3, 2.10e-3: MuJoCo's first-order Euler error, not slip). At 4
/// steps a harness step they are within it: measured 2.95e-4 (seed 1),
/// 7.13e-4 (seed 3), 5.31e-4 (seed 7), a quarter of before.
#[test]
fn random_sine_gaits_agree_within_the_stated_accuracy_at_dt_1e3() {
    let measured = [2.954e-4, 7.127e-4, 5.312e-4];
    // Every seed is run and printed before any assertion, so one run
    // reports all the measured values.
    let values: Vec<(String, f64)> = SINE_SEEDS
        .iter()
        .map(|&seed| {
            let s = random_open_loop(seed);
            let d = measure(&s).max_abs_error;
            println!("{}: {d:?}", s.name);
            (s.name, d.momentum_heading())
        })
        .collect();
    for ((name, value), measured) in values.iter().zip(measured) {
        assert!(value <= &ACCURACY.agreement.limit, "{name}: {value:e}");
        assert_at_measured(name, *value, measured);
    }
}

/// Measured max |ΔJ_LT|, |ΔJ_RW|, |Δθ| at dt = 2.5e-4: 2.95e-4, 7.13e-4,
/// 5.31e-4 (seeds 1, 3, 7).
#[test]
fn random_sine_gaits_agree_within_the_stated_accuracy_at_quarter_dt() {
    for seed in SINE_SEEDS {
        let mut s = random_open_loop(seed);
        s.dt /= 4.0;
        let d = measure(&s).max_abs_error;
        println!("{} at dt = {}: {d:?}", s.name, s.dt);
        assert!(
            d.momentum_heading() <= ACCURACY.agreement.limit,
            "{}: {d:?}",
            s.name
        );
    }
}

/// MuJoCo's model error over windows restarted at the reference's state on
/// the closed-loop built-ins, as a fraction of its limit (the model error
/// it states from the open-loop built-ins + 3 × the extrapolation's
/// uncertainty + 1e-3 × the step error), pinned as measured (±[`BAND`]):
/// 0.376 (heading-k5), 0.604 (heading-k10), 0.964 (two-step-20s) and 1.045
/// (two-step). On `two-step` its soft wheel departs from the paper's wheel
/// by more than it states: 1.30e-4 with an uncertainty of 5.6e-6, so the
/// excess stays as dt → 0 (a finding, and a known limit).
#[test]
fn closed_loop_model_error_over_restarted_windows_as_measured() {
    let measured = [
        ("heading-k5", 0.3757),
        ("heading-k10", 0.6039),
        ("two-step", 1.0449),
        ("two-step-20s", 0.9644),
    ];
    for (name, ratio) in measured {
        let engines = [compare::EngineUnderTest {
            engine: Box::new(mujoco_model::MujocoEngine::default()),
            accuracy: mujoco_model::ACCURACY,
        }];
        let c = compare::comparison::run(&builtin(name), &engines, &compare::Settings::default())
            .expect("runs");
        let e = &c.engines[0];
        let r = e.refinement.as_ref().expect("refined");
        assert_eq!(r.restarted_windows, Some(compare::shadow::DEFAULT_WINDOW));
        assert!(r.trajectory.asymptotic, "{name}: {:?}", r.trajectory);
        let g = e
            .gates
            .iter()
            .find(|g| g.quantity() == compare::gates::Quantity::ModelError)
            .expect("a model-error check");
        assert!(g.judged(), "{name}: {g:?}");
        assert_at_measured(name, g.ratio(), ratio);
        let expected = if g.exceeded() {
            compare::Verdict::Disagrees
        } else {
            compare::Verdict::Agrees
        };
        assert_eq!(e.verdict(), expected, "{name}");
    }
}
