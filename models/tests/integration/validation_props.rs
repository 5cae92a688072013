//! Property tests of scenario validation: what it rejects is named, what it
//! accepts survives the shared TOML schema, and the timing rules accept
//! exactly the whole-step cases.
//!
//! Every scenario here goes through its TOML text (`to_toml`, then
//! `from_toml`), the path a user's file takes.

use models::scenario::{MAX_SAMPLES, MAX_STEPS};
use models::{Control, Initial, ModelError, Params, Scenario, Stage, Until};
use proptest::prelude::*;

const PARAM_NAMES: [&str; 6] = ["m_t", "m_h", "i_t", "i_h", "a", "b"];

fn set_param(p: &mut Params, index: usize, value: f64) {
    match index {
        0 => p.m_t = value,
        1 => p.m_h = value,
        2 => p.i_t = value,
        3 => p.i_h = value,
        4 => p.a = value,
        _ => p.b = value,
    }
}

/// A positive value over twelve decades, 1e-6 to 1e6.
fn positive() -> impl Strategy<Value = f64> {
    (-6.0..6.0f64).prop_map(|e| 10f64.powf(e))
}

fn valid_params() -> impl Strategy<Value = Params> {
    [
        positive(),
        positive(),
        positive(),
        positive(),
        positive(),
        positive(),
    ]
    .prop_map(|v| Params {
        m_t: v[0],
        m_h: v[1],
        i_t: v[2],
        i_h: v[3],
        a: v[4],
        b: v[5],
    })
}

/// A value that is not finite and > 0.
fn not_positive() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MIN),
        Just(-f64::MIN_POSITIVE),
        -1e6..-1e-6f64,
    ]
}

fn not_finite() -> impl Strategy<Value = f64> {
    prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]
}

/// Any finite value, from subnormals to f64::MAX, either sign.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e3..1e3f64,
        proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
    ]
}

/// A rate or momentum: any size whose velocities and kinetic energy stay
/// within f64 for parameters from 1e-6 to 1e6.
fn moderate() -> impl Strategy<Value = f64> {
    prop_oneof![-1e3..1e3f64, -1e100..1e100f64]
}

/// Positions may be any finite value; angles up to 1e300 (the model takes
/// cos 2φ, and 2φ must stay finite); the hinge rate and the momenta are
/// [`moderate`].
fn initial(alpha_zero: bool) -> impl Strategy<Value = Initial> {
    let angle = || prop_oneof![-1e3..1e3f64, -1e300..1e300f64];
    (
        [finite(), finite()],
        [angle(), angle()],
        [moderate(), moderate(), moderate()],
    )
        .prop_map(move |(q, angles, v)| Initial {
            x: q[0],
            y: q[1],
            theta: angles[0],
            phi: angles[1],
            j_lt: v[0],
            j_rw: v[1],
            alpha: if alpha_zero { 0.0 } else { v[2] },
        })
}

/// One to five stages whose `until`s increase from above 0, lie on the
/// step grid of [`base`]'s dt and end before its duration; the last has
/// none.
fn stages() -> impl Strategy<Value = Vec<Stage>> {
    stages_on(base().dt, base().steps())
}

/// Ordered stages whose switches lie on the grid of step `dt`, before step
/// `n` (the run's end).
fn stages_on(dt: f64, n: u64) -> impl Strategy<Value = Vec<Stage>> {
    prop::collection::vec((finite(), finite(), 1..n.max(2)), 1..6).prop_map(move |raw| {
        let mut cuts: Vec<u64> = raw.iter().map(|r| r.2).filter(|&c| c < n).collect();
        cuts.sort_unstable();
        cuts.dedup();
        cuts.truncate(raw.len() - 1);
        let count = cuts.len() + 1;
        raw.into_iter()
            .take(count)
            .enumerate()
            .map(|(i, (k, theta_d, _))| Stage {
                k,
                theta_d,
                until: cuts.get(i).map(|&c| Until::At(c as f64 * dt)),
                deadline: None,
            })
            .collect()
    })
}

fn control(dt: f64, n: u64) -> impl Strategy<Value = Control> {
    prop_oneof![
        Just(Control::Locked),
        (finite(), finite(), finite()).prop_map(|(amplitude, omega, phase)| Control::Sine {
            amplitude,
            omega,
            phase
        }),
        (finite(), finite()).prop_map(|(k, theta_d)| Control::Heading { k, theta_d }),
        stages_on(dt, n).prop_map(|stages| Control::TwoStep { stages }),
    ]
}

/// Steps the users write: decimal steps, and one that is not a decimal.
fn dt() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![
        1e-5,
        1e-4,
        2.5e-4,
        5e-4,
        1e-3,
        2e-3,
        0.01,
        0.1,
        1.0 / 3.0,
    ])
}

/// (dt, steps, steps per sample) of a valid run.
fn timing() -> impl Strategy<Value = (f64, u64, u64)> {
    (dt(), 1..100_000u64).prop_flat_map(|(dt, n)| (Just(dt), Just(n), 1..=n))
}

/// A scenario that validation must accept.
fn valid_scenario() -> impl Strategy<Value = Scenario> {
    (
        "[a-zA-Z0-9_ \"\\\\é-]{0,12}[a-z]",
        valid_params(),
        timing().prop_flat_map(|(dt, n, every)| (Just((dt, n, every)), control(dt, n))),
    )
        .prop_flat_map(|(name, params, ((dt, n, every), control))| {
            let locked = matches!(control, Control::Locked);
            initial(locked).prop_map(move |initial| Scenario {
                name: name.clone(),
                duration: n as f64 * dt,
                dt,
                sample: every as f64 * dt,
                params,
                initial,
                control: control.clone(),
            })
        })
}

fn base() -> Scenario {
    models::builtin("sine").unwrap()
}

/// The scenario as a user's file would give it: written out, read back.
fn through_toml(s: &Scenario) -> Result<Scenario, ModelError> {
    Scenario::from_toml(&s.to_toml(), "prop.toml")
}

/// The scenario must be rejected with one line that starts with `field: `.
fn assert_rejected(s: &Scenario, field: &str) -> Result<(), TestCaseError> {
    let e = through_toml(s).expect_err("must be rejected").to_string();
    prop_assert!(!e.contains('\n'), "not one line: {}", e);
    prop_assert!(
        e.starts_with(&format!("{field}: ")),
        "`{}` not named: {}",
        field,
        e
    );
    Ok(())
}

proptest! {
    #[test]
    fn a_bad_parameter_is_rejected_by_name(
        p in valid_params(), index in 0..6usize, bad in not_positive()
    ) {
        prop_assert!(p.validate().is_ok());
        let mut bad_params = p;
        set_param(&mut bad_params, index, bad);
        let field = format!("params.{}", PARAM_NAMES[index]);
        match bad_params.validate() {
            Err(ModelError::Invalid { field: f, .. }) => prop_assert_eq!(f, field.clone()),
            other => prop_assert!(false, "{} = {} gave {:?}", field, bad, other),
        }
        let mut s = base();
        s.params = bad_params;
        assert_rejected(&s, &field)?;
    }

    #[test]
    fn a_non_finite_initial_value_is_rejected_by_name(
        index in 0..7usize, bad in not_finite()
    ) {
        let mut s = base();
        let (field, slot) = match index {
            0 => ("x", &mut s.initial.x),
            1 => ("y", &mut s.initial.y),
            2 => ("theta", &mut s.initial.theta),
            3 => ("phi", &mut s.initial.phi),
            4 => ("alpha", &mut s.initial.alpha),
            5 => ("j_lt", &mut s.initial.j_lt),
            _ => ("j_rw", &mut s.initial.j_rw),
        };
        *slot = bad;
        assert_rejected(&s, &format!("initial.{field}"))?;
    }

    #[test]
    fn a_non_finite_control_value_is_rejected_by_name(
        index in 0..5usize, bad in not_finite()
    ) {
        let mut s = base();
        let (control, field) = match index {
            0 => (Control::Sine { amplitude: bad, omega: 1.0, phase: 0.0 }, "control.amplitude"),
            1 => (Control::Sine { amplitude: 1.0, omega: bad, phase: 0.0 }, "control.omega"),
            2 => (Control::Sine { amplitude: 1.0, omega: 1.0, phase: bad }, "control.phase"),
            3 => (Control::Heading { k: bad, theta_d: 0.0 }, "control.k"),
            _ => (Control::Heading { k: 1.0, theta_d: bad }, "control.theta_d"),
        };
        s.control = control;
        assert_rejected(&s, field)?;
    }

    #[test]
    fn a_valid_scenario_round_trips(s in valid_scenario()) {
        prop_assert!(s.validate().is_ok(), "{:?}", s.validate());
        let text = s.to_toml();
        let again = Scenario::from_toml(&text, "prop.toml");
        prop_assert!(again.is_ok(), "{:?}\n{}", again, text);
        let again = again.unwrap();
        prop_assert_eq!(&again, &s);
        // Bit for bit, signs of zero included: the text is a fixed point.
        prop_assert_eq!(again.to_toml(), text);
    }

    #[test]
    fn whole_step_timing_is_accepted_and_counted((dt, n, every) in timing()) {
        let mut s = base();
        s.dt = dt;
        s.duration = n as f64 * dt;
        s.sample = every as f64 * dt;
        let s = through_toml(&s);
        prop_assert!(s.is_ok(), "{:?}", s);
        let s = s.unwrap();
        prop_assert_eq!(s.steps(), n);
        prop_assert_eq!(s.steps_per_sample(), every);
        let at = s.sample_steps();
        prop_assert_eq!(at.len() as u64, n.div_ceil(every) + 1);
        prop_assert_eq!(at[0], 0);
        prop_assert_eq!(*at.last().unwrap(), n);
        prop_assert!(at.windows(2).all(|w| w[0] < w[1] && w[1] - w[0] <= every));
        // Every row but the last is a whole sample interval from the one before.
        prop_assert!(at[..at.len() - 1].iter().all(|k| k % every == 0));
    }

    /// The rule exactly: a duration within a relative 1e-9 of a whole
    /// number of steps is that many steps; twice that far off, it is refused.
    #[test]
    fn the_whole_step_slack_is_relative_1e_9(
        (dt, n, _) in timing(), within in -0.9e-9..0.9e-9f64, beyond in 2e-9..1e-6f64,
        sign in prop::sample::select(vec![-1.0, 1.0])
    ) {
        let mut s = base();
        s.dt = dt;
        s.sample = dt;
        // (One step a hair short of dt is refused as `dt` exceeding the
        // duration, before the slack applies.)
        let within = if n == 1 { within.abs() } else { within };
        s.duration = n as f64 * dt * (1.0 + within);
        let accepted = through_toml(&s);
        prop_assert!(accepted.is_ok(), "{:?}", accepted);
        prop_assert_eq!(accepted.unwrap().steps(), n);
        s.duration = n as f64 * dt * (1.0 + sign * beyond);
        // Only off the grid when the offset is less than half a step.
        if (n as f64 * beyond) < 0.5 && n > 1 {
            assert_rejected(&s, "duration")?;
        }
    }

    #[test]
    fn a_duration_between_steps_is_rejected(
        (dt, n, _) in timing(), fraction in 0.01..0.99f64
    ) {
        let mut s = base();
        s.dt = dt;
        s.sample = dt;
        s.duration = (n as f64 + fraction) * dt;
        assert_rejected(&s, "duration")?;
    }

    #[test]
    fn a_sample_between_steps_or_past_the_end_is_rejected(
        (dt, n, every) in timing(), fraction in 0.01..0.99f64, past in 1..1000u64
    ) {
        let mut s = base();
        s.dt = dt;
        s.duration = n as f64 * dt;
        s.sample = (every as f64 + fraction) * dt;
        assert_rejected(&s, "sample")?;
        s.sample = (n + past) as f64 * dt;
        assert_rejected(&s, "sample")?;
    }

    #[test]
    fn a_step_longer_than_the_run_is_rejected(
        duration in positive(), factor in 1.001..1e3f64
    ) {
        let mut s = base();
        s.duration = duration;
        s.dt = duration * factor;
        s.sample = s.dt;
        assert_rejected(&s, "dt")?;
    }

    #[test]
    fn bad_timing_values_are_rejected_by_name(index in 0..3usize, bad in not_positive()) {
        let mut s = base();
        let field = match index {
            0 => { s.duration = bad; "duration" }
            1 => { s.dt = bad; "dt" }
            _ => { s.sample = bad; "sample" }
        };
        assert_rejected(&s, field)?;
    }

    #[test]
    fn too_many_steps_or_rows_are_rejected(
        dt in dt(), extra in 1..1_000_000_000_000u64, rows in MAX_SAMPLES + 1..=MAX_STEPS
    ) {
        let mut s = base();
        s.dt = dt;
        s.sample = dt;
        s.duration = (MAX_STEPS + extra) as f64 * dt;
        assert_rejected(&s, "duration")?;
        // Within the step limit, one row per step is too many rows.
        s.duration = rows as f64 * dt;
        assert_rejected(&s, "sample")?;
        // The limits themselves are allowed.
        s.duration = MAX_STEPS as f64 * dt;
        s.sample = (MAX_STEPS / MAX_SAMPLES) as f64 * dt;
        prop_assert!(through_toml(&s).is_ok(), "{:?}", through_toml(&s));
    }

    #[test]
    fn ordered_stages_are_accepted_and_switch_at_until(stages in stages()) {
        let mut s = base();
        s.control = Control::TwoStep { stages: stages.clone() };
        let s = through_toml(&s);
        prop_assert!(s.is_ok(), "{:?}", s);
        let s = s.unwrap();
        let schedule = s.schedule();
        let untils: Vec<u64> = stages
            .iter()
            .filter_map(|st| st.until.and_then(Until::time))
            .map(|u| (u / s.dt).round() as u64)
            .collect();
        prop_assert_eq!(schedule.switch_steps().collect::<Vec<_>>(), untils.clone());
        prop_assert_eq!(schedule.stage_at(0), 0);
        for (i, &until) in untils.iter().enumerate() {
            prop_assert_eq!(schedule.stage_at(until), i + 1);
            prop_assert_eq!(schedule.stage_at(until - 1), i);
        }
    }

    #[test]
    fn a_switch_off_the_step_grid_is_rejected_by_name(
        stages in stages().prop_filter("two or more stages", |s| s.len() >= 2),
        fraction in 0.01..0.99f64,
    ) {
        let mut s = base();
        let mut stages = stages;
        let until = stages[0].until.and_then(Until::time).unwrap();
        // Inside the step before the switch: never within rounding of the grid.
        stages[0].until = Some(Until::At(until - fraction * s.dt));
        s.control = Control::TwoStep { stages };
        assert_rejected(&s, "control.stages[0].until")?;
    }

    #[test]
    fn misordered_or_incomplete_stages_are_rejected_by_name(
        stages in stages().prop_filter("two or more stages", |s| s.len() >= 2),
        pick in any::<prop::sample::Index>(),
        rule in 0..5usize,
    ) {
        let mut stages = stages;
        let n = stages.len();
        let i = pick.index(n - 1); // a stage that has `until`
        let field = match rule {
            // A stage but the last without `until`.
            0 => { stages[i].until = None; format!("control.stages[{i}].until") }
            // The last stage with one.
            1 => { stages[n - 1].until = Some(Until::At(1e9)); format!("control.stages[{}].until", n - 1) }
            // An `until` not after the previous one (or not after 0).
            2 => {
                let previous = if i == 0 { 0.0 } else { stages[i - 1].until.and_then(Until::time).unwrap() };
                stages[i].until = Some(Until::At(previous));
                format!("control.stages[{i}].until")
            }
            3 => { stages[i].until = Some(Until::At(f64::NAN)); format!("control.stages[{i}].until") }
            _ => { stages[i].k = f64::INFINITY; format!("control.stages[{i}].k") }
        };
        let mut s = base();
        s.control = Control::TwoStep { stages };
        assert_rejected(&s, &field)?;
    }
}

/// Each parameter anywhere in f64's normal range.
fn any_positive() -> impl Strategy<Value = f64> {
    (-307.0..308.0f64).prop_map(|e| 10f64.powf(e))
}

proptest! {
    /// Validation's promise to the engines: an accepted scenario's first
    /// output row (state, momenta, kinetic energy) is finite, however
    /// extreme its finite inputs.
    #[test]
    fn an_accepted_scenario_starts_finite(
        p in [any_positive(), any_positive(), any_positive(), any_positive(), any_positive(),
              any_positive()],
        v in [finite(), finite(), finite()],
    ) {
        let mut s = base();
        s.params = Params { m_t: p[0], m_h: p[1], i_t: p[2], i_h: p[3], a: p[4], b: p[5] };
        s.initial.j_lt = v[0];
        s.initial.j_rw = v[1];
        s.initial.alpha = v[2];
        match through_toml(&s) {
            Ok(s) => {
                let state = s.initial.state(&s.params);
                let j = s.params.momenta(&state);
                prop_assert!(state.first_non_finite().is_none(), "{:?}", state);
                prop_assert!(j.j_lt.is_finite() && j.j_rw.is_finite(), "{:?}", j);
                prop_assert!(state.kinetic_energy(&s.params).is_finite());
            }
            Err(e) => {
                let e = e.to_string();
                prop_assert!(e.starts_with("initial: "), "{}", e);
                prop_assert!(!e.contains('\n'));
            }
        }
    }
}

/// Regression: every parameter 1e300 or 1e-300 passed validation,
/// and every engine then stopped with `diverged at t = 0 s: x_dot = NaN`
/// (exit 1) instead of refusing the input.
#[test]
fn parameters_too_extreme_for_f64_are_bad_input() {
    for value in [1e300, 1e-300] {
        let mut s = base();
        s.params = Params {
            m_t: value,
            m_h: value,
            i_t: value,
            i_h: value,
            a: value,
            b: value,
        };
        let e = through_toml(&s).unwrap_err().to_string();
        assert!(e.starts_with("initial: the initial "), "{value}: {e}");
        assert!(e.contains("NaN"), "{value}: {e}");
    }
    // Finite parameters but a momentum whose kinetic energy overflows.
    let mut s = base();
    s.initial.j_lt = 1e200;
    let e = through_toml(&s).unwrap_err().to_string();
    assert!(e.starts_with("initial: "), "{e}");
    // Twelve decades either side of 1 stay fine.
    for value in [1e6, 1e-6] {
        let mut s = base();
        s.params = Params {
            m_t: value,
            m_h: value,
            i_t: value,
            i_h: value,
            a: value,
            b: value,
        };
        assert!(through_toml(&s).is_ok(), "{value}");
    }
}

#[test]
fn two_step_without_stages_is_rejected_by_name() {
    let mut s = base();
    s.control = Control::TwoStep { stages: vec![] };
    let e = through_toml(&s).unwrap_err().to_string();
    assert!(e.starts_with("control.stages: "), "{e}");
}

/// Regression, found by fuzzing: a key or value quoting a carriage return put a raw
/// CR in the one-line error, which on a terminal overwrote the start of the
/// line (`landfish: test.toml: line 2: unknown field ...`).
#[test]
fn errors_quoting_the_input_escape_control_characters() {
    let text = base().to_toml();
    for (bad, quoted) in [
        ("\"a\\rb\" = 1\n", "a\\rb"),
        ("\"a\\tb\\u001b[2J\" = 1\n", "a\\tb\\u{1b}[2J"),
    ] {
        let e = Scenario::from_toml(&format!("{bad}{text}"), "test.toml")
            .unwrap_err()
            .to_string();
        assert!(!e.chars().any(char::is_control), "{e:?}");
        assert!(e.starts_with("test.toml: line 1: "), "{e}");
        assert!(e.contains(quoted), "{e}");
    }
    let e = Scenario::from_toml(
        &text.replace("kind = \"sine\"", "kind = \"wig\\rgle\""),
        "test.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("wig\\rgle"), "{e:?}");
}
