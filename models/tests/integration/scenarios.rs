//! Scenario parsing and validation: the schema outside tools share, and one
//! clear error per kind of bad input.

use models::{Control, ModelError, Scenario};

fn locked_text() -> String {
    include_str!("../../scenarios/locked.toml").to_string()
}

fn parse(text: &str) -> Result<Scenario, ModelError> {
    Scenario::from_toml(text, "test.toml")
}

fn error_of(text: &str) -> String {
    let e = parse(text).expect_err("input must be rejected").to_string();
    assert!(!e.contains('\n'), "error is not one line: {e}");
    e
}

#[test]
fn every_builtin_parses_and_round_trips() {
    for name in models::builtin_names() {
        let s = models::builtin(name).unwrap();
        assert_eq!(s.name, name);
        let again = parse(&s.to_toml()).unwrap();
        assert_eq!(again, s, "{name} does not survive TOML round trip");
    }
}

#[test]
fn builtins_follow_the_paper() {
    let locked = models::builtin("locked").unwrap();
    assert_eq!(
        (locked.initial.theta, locked.initial.phi),
        (std::f64::consts::PI, 0.5)
    );
    assert_eq!(
        (locked.initial.j_lt, locked.initial.j_rw, locked.duration),
        (-1.0, 0.5, 20.0)
    );
    let sine = models::builtin("sine").unwrap();
    assert_eq!(
        sine.control,
        Control::Sine {
            amplitude: 1.0,
            omega: 1.0,
            phase: 0.0
        }
    );
    assert_eq!(sine.initial.alpha, 1.0);
    for (name, k) in [("heading-k5", 5.0), ("heading-k10", 10.0)] {
        let s = models::builtin(name).unwrap();
        assert_eq!(s.control, Control::Heading { k, theta_d: 0.0 });
        assert_eq!((s.initial.theta, s.duration), (0.5, 40.0));
    }
    let two = models::builtin("two-step-20s").unwrap();
    assert_eq!(
        two.schedule().switch_steps().collect::<Vec<_>>(),
        vec![20_000]
    );
    assert_eq!(two.duration, 60.0);
}

#[test]
fn unknown_key_is_named() {
    let e = error_of(&locked_text().replace("m_t = 1.0", "m_t = 1.0\nmass = 3.0"));
    assert!(e.contains("mass"), "{e}");
    assert!(e.starts_with("test.toml: line "), "{e}");
}

#[test]
fn missing_key_is_named() {
    let e = error_of(&locked_text().replace("j_rw = 0.5\n", ""));
    assert!(e.contains("j_rw"), "{e}");
}

#[test]
fn malformed_toml_is_reported_with_its_line() {
    let e = error_of("name = \"x\"\nduration = = 3\n");
    assert!(e.contains("line 2"), "{e}");
}

#[test]
fn bad_parameters_are_named() {
    for (field, bad) in [("m_t", "-1.0"), ("i_h", "0.0"), ("b", "nan"), ("a", "inf")] {
        let text = locked_text().replacen(
            &format!("\n{field} = 1.0"),
            &format!("\n{field} = {bad}"),
            1,
        );
        let e = error_of(&text);
        assert!(e.contains(&format!("params.{field}")), "{field}: {e}");
    }
}

#[test]
fn unknown_control_kind_is_named() {
    let e = error_of(&locked_text().replace("kind = \"locked\"", "kind = \"wiggle\""));
    assert!(e.contains("wiggle"), "{e}");
}

#[test]
fn locked_with_moving_hinge_is_rejected() {
    let e = error_of(&locked_text().replace("alpha = 0.0", "alpha = 0.3"));
    assert!(e.contains("initial.alpha"), "{e}");
}

#[test]
fn bad_timing_is_named() {
    for (from, to, field) in [
        ("dt = 0.001", "dt = 0.0", "dt"),
        ("dt = 0.001", "dt = -0.001", "dt"),
        ("dt = 0.001", "dt = 30.0", "dt"),
        ("duration = 20.0", "duration = 0.0", "duration"),
        ("sample = 0.01", "sample = 0.0105", "sample"),
        ("sample = 0.01", "sample = 25.0", "sample"),
        ("duration = 20.0", "duration = 20.0005", "duration"),
    ] {
        let e = error_of(&locked_text().replace(from, to));
        assert!(e.starts_with(&format!("{field}: ")), "{to}: {e}");
    }
}

#[test]
fn two_step_stages_are_checked() {
    let base = include_str!("../../scenarios/two-step-20s.toml");
    let e = error_of(&base.replace("until = 20.0\n", ""));
    assert!(e.contains("control.stages[0].until"), "{e}");
    let e = error_of(&base.replace("theta_d = 0.0\n", "theta_d = 0.0\nuntil = 50.0\n"));
    assert!(e.contains("control.stages[1].until"), "{e}");
    let e = error_of(&base.replace("until = 20.0", "until = -2.0"));
    assert!(e.contains("control.stages[0].until"), "{e}");
}

#[test]
fn sample_times_cover_zero_to_duration() {
    let mut s = models::builtin("locked").unwrap();
    s.duration = 0.035;
    s.sample = 0.01;
    assert_eq!(s.sample_steps(), vec![0, 10, 20, 30, 35]);
}

#[test]
fn two_step_switches_at_until() {
    let s = models::builtin("two-step-20s").unwrap();
    let schedule = s.schedule();
    // until = 20 s at dt = 1e-3: step 19 999 is the first stage's last.
    assert_eq!(schedule.stage_at(19_999), 0);
    assert_eq!(schedule.stage_at(20_000), 1);
    assert_eq!(schedule.law_at(0).alpha_dot(0.0, 0.5), 10.0 * (0.5 + 0.3));
    assert_eq!(schedule.law_at(30_000).alpha_dot(30.0, 0.5), 0.5);
}

#[test]
fn a_switch_between_steps_is_rejected() {
    let base = include_str!("../../scenarios/two-step-20s.toml");
    let e = error_of(&base.replace("until = 20.0", "until = 20.0005"));
    assert!(
        e.starts_with("control.stages[0].until: 20.0005 must be a whole number of steps"),
        "{e}"
    );
}

#[test]
fn a_switch_at_or_after_the_end_is_refused() {
    let base = include_str!("../../scenarios/two-step-20s.toml");
    for until in ["60.0", "75.0"] {
        let e = error_of(&base.replace("until = 20.0", &format!("until = {until}")));
        assert!(
            e.starts_with("control.stages[0].until: ") && e.contains("before the end of the run"),
            "{e}"
        );
    }
}

#[test]
fn too_many_stages_are_refused() {
    let mut text = include_str!("../../scenarios/two-step-20s.toml").to_string();
    let stages: String = (1..=1001)
        .map(|i| {
            format!(
                "\n[[control.stages]]\nk = 1.0\ntheta_d = 0.0\nuntil = {}.0\n",
                i
            )
        })
        .collect();
    text.push_str(&stages);
    let e = parse(&text).expect_err("refused").to_string();
    assert!(e.contains("stages") && !e.contains('\n'), "{e}");
}

#[test]
fn an_endless_file_is_refused_at_once() {
    let e = Scenario::from_file(std::path::Path::new("/dev/zero"))
        .expect_err("refused")
        .to_string();
    assert!(e.contains("more than 1048576 bytes"), "{e}");
}

#[test]
fn extreme_numbers_keep_messages_short() {
    let e = error_of(&locked_text().replace("dt = 0.001", "dt = 5e-324"));
    assert!(e.len() < 120, "{} characters: {e}", e.len());
    assert!(e.contains("5e-324"), "{e}");
}

#[test]
fn a_name_with_control_characters_is_refused() {
    let e = error_of(&locked_text().replace("name = \"locked\"", "name = \"a\\u001b[2Jb\""));
    assert!(e.starts_with("name: "), "{e}");
    assert!(!e.chars().any(char::is_control), "{e:?}");
}
