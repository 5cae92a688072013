//! Hinge controllers: each gives the hinge acceleration α̇ (rad/s²) from the
//! time and the engine's own current state, so that every engine closes the
//! loop on its own trajectory (paper, Sections 5–6).

use serde::{Deserialize, Serialize};

use crate::error::ModelError;

/// A controller as written in a scenario's `[control]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Control {
    /// The head stays at its initial angle: α̇ = 0 (Section 4).
    Locked,
    /// Open-loop gait α̇ = −amplitude·sin(omega·t + phase) (Section 5).
    Sine {
        /// rad/s².
        amplitude: f64,
        /// rad/s.
        omega: f64,
        /// rad.
        phase: f64,
    },
    /// Proportional heading control α̇ = k(θ − θ_d) (eq. 13).
    Heading {
        /// Gain k (1/s²).
        k: f64,
        /// Desired heading θ_d (rad).
        theta_d: f64,
    },
    /// Heading control whose gain and target change at given times
    /// (Section 6, Fig. 10).
    TwoStep { stages: Vec<Stage> },
}

/// The most stages a two-step controller may have: the paper's has two;
/// 100,000 took 11 s to validate.
pub const MAX_STAGES: usize = 1000;

/// One stage of a [`Control::TwoStep`] controller: active from the end of
/// the previous stage (or t = 0) to its own `until`; the last stage has
/// none.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stage {
    pub k: f64,
    pub theta_d: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until: Option<Until>,
    /// With `until = "settled"`: the time (s) at which the stage ends
    /// anyway if the heading has not settled by then.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deadline: Option<f64>,
}

/// When a stage ends: at a time (s), written as a number, or once the
/// heading has settled on the stage's θ_d ([`crate::Settle::DEFAULT`],
/// checked on the step grid), written `"settled"`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Until {
    At(f64),
    Settled,
}

impl Until {
    /// The fixed end time (s), if the stage has one.
    pub fn time(self) -> Option<f64> {
        match self {
            Until::At(t) => Some(t),
            Until::Settled => None,
        }
    }
}

impl Serialize for Until {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Until::At(t) => serializer.serialize_f64(*t),
            Until::Settled => serializer.serialize_str("settled"),
        }
    }
}

impl<'de> Deserialize<'de> for Until {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Until, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Until;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a time in s or \"settled\"")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Until, E> {
                Ok(Until::At(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Until, E> {
                Ok(Until::At(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Until, E> {
                Ok(Until::At(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Until, E> {
                match v {
                    "settled" => Ok(Until::Settled),
                    other => Err(E::custom(format!(
                        "until = {other:?}: expected a time in s or \"settled\""
                    ))),
                }
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

/// The control law in force between two switch times: what an integrator
/// evaluates on one segment. A two-step controller is a different law on
/// each stage; holding the law fixed over a segment keeps an integrator's
/// evaluations at the segment's end on the stage that segment belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// α̇ = 0.
    Zero,
    /// α̇ = −amplitude·sin(omega·t + phase).
    Sine {
        amplitude: f64,
        omega: f64,
        phase: f64,
    },
    /// α̇ = k(θ − θ_d).
    Proportional { k: f64, theta_d: f64 },
}

impl Law {
    /// The hinge acceleration α̇ (rad/s²) at time `t` (s) and heading θ (rad).
    pub fn alpha_dot(&self, t: f64, theta: f64) -> f64 {
        match *self {
            Law::Zero => 0.0,
            Law::Sine {
                amplitude,
                omega,
                phase,
            } => -amplitude * (omega * t + phase).sin(),
            Law::Proportional { k, theta_d } => k * (theta - theta_d),
        }
    }
}

impl Control {
    /// The scenario file's name for this kind.
    pub fn kind(&self) -> &'static str {
        match self {
            Control::Locked => "locked",
            Control::Sine { .. } => "sine",
            Control::Heading { .. } => "heading",
            Control::TwoStep { .. } => "two_step",
        }
    }

    /// Whether a stage ends when the heading has settled, so that where it
    /// switches depends on the run.
    pub fn ends_when_settled(&self) -> bool {
        matches!(self, Control::TwoStep { stages } if stages.iter().any(|s| s.until == Some(Until::Settled)))
    }

    /// Closed-loop controllers feed back the engine's own heading.
    pub fn is_closed_loop(&self) -> bool {
        matches!(self, Control::Heading { .. } | Control::TwoStep { .. })
    }

    /// The law of a controller that never switches; a two-step
    /// controller's first stage. Which stage governs which step is
    /// [`crate::Schedule`]'s to say.
    pub(crate) fn single_law(&self) -> Law {
        match self {
            Control::Locked => Law::Zero,
            Control::Sine {
                amplitude,
                omega,
                phase,
            } => Law::Sine {
                amplitude: *amplitude,
                omega: *omega,
                phase: *phase,
            },
            Control::Heading { k, theta_d } => Law::Proportional {
                k: *k,
                theta_d: *theta_d,
            },
            Control::TwoStep { stages } => Law::Proportional {
                k: stages[0].k,
                theta_d: stages[0].theta_d,
            },
        }
    }

    /// The same controller as seen by a run that starts at time `t0` (s) of
    /// this one: the sine gait's phase advanced by ω·t0, two-step stages
    /// that ended by `t0` dropped and the rest's `until` (and `deadline`)
    /// moved back by `t0`. What a reference restarted mid-run integrates;
    /// a stage that ends when settled is best first fixed at the switch the
    /// run took ([`Control::with_switch_times`]), since a restarted run
    /// would start its settling clock afresh.
    pub fn after(&self, t0: f64) -> Control {
        match self {
            Control::Sine {
                amplitude,
                omega,
                phase,
            } => Control::Sine {
                amplitude: *amplitude,
                omega: *omega,
                phase: phase + omega * t0,
            },
            Control::TwoStep { stages } => Control::TwoStep {
                stages: stages
                    .iter()
                    .filter(|s| s.until.and_then(Until::time).is_none_or(|until| until > t0))
                    .map(|s| Stage {
                        until: s.until.map(|until| match until {
                            Until::At(t) => Until::At(t - t0),
                            Until::Settled => Until::Settled,
                        }),
                        deadline: s.deadline.map(|d| d - t0),
                        ..*s
                    })
                    .collect(),
            },
            other => other.clone(),
        }
    }

    /// This controller over a run of `duration` s: a two-step stage that
    /// ends at a fixed time at or after the run's end (within half a step
    /// `dt`) becomes the last, so that a window cut out of a longer run
    /// whose switches are fixed ([`Control::with_switch_times`]) is a valid
    /// scenario of its own, whose stages all run. A stage that ends when
    /// settled is left as it is.
    pub fn within(&self, duration: f64, dt: f64) -> Control {
        match self {
            Control::TwoStep { stages } => {
                let mut stages = stages.clone();
                let ends_after = |s: &Stage| {
                    s.until
                        .and_then(Until::time)
                        .is_some_and(|t| t >= duration - 0.5 * dt)
                };
                if let Some(last) = stages.iter().position(ends_after) {
                    stages.truncate(last + 1);
                    stages[last].until = None;
                    stages[last].deadline = None;
                }
                Control::TwoStep { stages }
            }
            other => other.clone(),
        }
    }

    /// This controller as a whole run of it went: each stage that ended
    /// when settled ends instead at the time (s) of `times` in its place
    /// (the switches the run took, in stage order), and the stage in force
    /// at the run's end is the last, so that a run that replays it (a
    /// reference restarted mid-run) switches where this one did and nowhere
    /// else.
    pub fn with_switch_times(&self, times: &[f64]) -> Control {
        match self {
            Control::TwoStep { stages } => Control::TwoStep {
                stages: stages
                    .iter()
                    .take(times.len() + 1)
                    .enumerate()
                    .map(|(i, s)| match (s.until, times.get(i)) {
                        (Some(Until::Settled), Some(&t)) => Stage {
                            until: Some(Until::At(t)),
                            deadline: None,
                            ..*s
                        },
                        (_, None) => Stage {
                            until: None,
                            deadline: None,
                            ..*s
                        },
                        _ => *s,
                    })
                    .collect(),
            },
            other => other.clone(),
        }
    }

    /// The heading (rad) a closed-loop controller finally aims for: its
    /// θ_d, or the last stage's; `None` in open loop.
    pub fn final_theta_d(&self) -> Option<f64> {
        match self {
            Control::Heading { theta_d, .. } => Some(*theta_d),
            Control::TwoStep { stages } => stages.last().map(|s| s.theta_d),
            _ => None,
        }
    }

    /// Every number finite; two-step stages ordered, each but the last with
    /// an `until` after the one before, the last without.
    pub fn validate(&self) -> Result<(), ModelError> {
        match self {
            Control::Locked => Ok(()),
            Control::Sine {
                amplitude,
                omega,
                phase,
            } => {
                finite("control.amplitude", *amplitude)?;
                finite("control.omega", *omega)?;
                finite("control.phase", *phase)
            }
            Control::Heading { k, theta_d } => {
                finite("control.k", *k)?;
                finite("control.theta_d", *theta_d)
            }
            Control::TwoStep { stages } => validate_stages(stages),
        }
    }
}

fn validate_stages(stages: &[Stage]) -> Result<(), ModelError> {
    if stages.is_empty() {
        return Err(ModelError::invalid(
            "control.stages",
            "two_step needs at least one [[control.stages]] table",
        ));
    }
    if stages.len() > MAX_STAGES {
        return Err(ModelError::invalid(
            "control.stages",
            format!(
                "{} stages, more than the limit of {}",
                stages.len(),
                MAX_STAGES
            ),
        ));
    }
    let mut previous_until = 0.0;
    let mut after_settled = false;
    // A stage that ends when settled and has no deadline came before.
    let mut open_ended = false;
    for (i, stage) in stages.iter().enumerate() {
        let field = |name: &str| format!("control.stages[{i}].{name}");
        finite(&field("k"), stage.k)?;
        finite(&field("theta_d"), stage.theta_d)?;
        let is_last = i + 1 == stages.len();
        match (stage.until, is_last) {
            (Some(_), true) => {
                return Err(ModelError::invalid(
                    field("until"),
                    "the last stage must not have `until`: it runs to the end",
                ))
            }
            (None, false) => {
                return Err(ModelError::invalid(
                    field("until"),
                    "missing: every stage but the last needs `until`",
                ))
            }
            (Some(Until::At(until)), false) => {
                finite(&field("until"), until)?;
                if after_settled {
                    return Err(ModelError::invalid(
                        field("until"),
                        "a fixed time after a stage that ends when settled: that stage's end is not known \
                         in advance, so the stages after it end when settled too (or are the last)",
                    ));
                }
                if until <= previous_until {
                    return Err(ModelError::invalid(
                        field("until"),
                        format!("{until} must be after {previous_until}"),
                    ));
                }
                previous_until = until;
            }
            (Some(Until::Settled), false) => {
                if open_ended && stage.deadline.is_some() {
                    return Err(ModelError::invalid(
                        field("deadline"),
                        "a deadline after a stage that ends when settled with none: when this stage \
                         starts is not known in advance, so its deadline could come before it",
                    ));
                }
                after_settled = true;
                open_ended |= stage.deadline.is_none();
                if let Some(deadline) = stage.deadline {
                    finite(&field("deadline"), deadline)?;
                    if deadline <= previous_until {
                        return Err(ModelError::invalid(
                            field("deadline"),
                            format!("{deadline} must be after {previous_until}"),
                        ));
                    }
                    previous_until = deadline;
                }
            }
            (None, true) => {}
        }
        if stage.deadline.is_some() && stage.until != Some(Until::Settled) {
            return Err(ModelError::invalid(
                field("deadline"),
                "applies only to a stage with until = \"settled\"",
            ));
        }
    }
    Ok(())
}

fn finite(field: &str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::invalid(
            field,
            format!("{value} must be finite"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_controller_seen_from_later_applies_the_same_law() {
        let sine = Control::Sine {
            amplitude: 1.5,
            omega: 2.0,
            phase: 0.3,
        };
        let later = sine.after(3.0);
        let law = |c: &Control| c.single_law();
        let (t, theta) = (0.25, 0.4);
        assert!(
            (law(&later).alpha_dot(t, theta) - law(&sine).alpha_dot(t + 3.0, theta)).abs() < 1e-14
        );
        let two = Control::TwoStep {
            stages: vec![
                Stage {
                    k: 10.0,
                    theta_d: 0.2,
                    until: Some(Until::At(20.0)),
                    deadline: None,
                },
                Stage {
                    k: 1.0,
                    theta_d: 0.0,
                    until: None,
                    deadline: None,
                },
            ],
        };
        let Control::TwoStep { stages } = two.after(5.0) else {
            panic!("stays two-step")
        };
        assert_eq!(stages[0].until, Some(Until::At(15.0)));
        let Control::TwoStep { stages } = two.after(20.0) else {
            panic!("stays two-step")
        };
        assert_eq!(stages.len(), 1);
        assert_eq!(stages[0].k, 1.0);
    }

    #[test]
    fn a_window_before_the_switch_keeps_only_the_stage_it_runs() {
        let run = crate::builtin("two-step-20s").expect("a built-in");
        let Control::TwoStep { stages } = &run.control else {
            panic!("two-step is two-step")
        };
        let switch = stages[0]
            .until
            .and_then(Until::time)
            .expect("a fixed switch");
        let window = |t0: f64| crate::Scenario {
            duration: 1.0,
            control: run.control.after(t0),
            ..run.clone()
        };
        // A 1 s window from 5 s before the switch: the scenario of the
        // window is invalid with a second stage that never runs.
        let before = window(switch - 5.0);
        assert!(before.validate().is_err());
        let clipped = before.control.within(1.0, run.dt);
        let Control::TwoStep { stages: kept } = &clipped else {
            panic!("stays two-step")
        };
        assert_eq!(kept.len(), 1);
        assert_eq!((kept[0].k, kept[0].until), (stages[0].k, None));
        let clipped = crate::Scenario {
            control: clipped,
            ..before
        };
        assert!(clipped.validate().is_ok());
        // A window the switch falls inside keeps both stages as they were.
        let across = window(switch - 0.5);
        assert_eq!(across.control.within(1.0, run.dt), across.control);
        assert!(across.validate().is_ok());
    }

    fn stage(until: Option<Until>, deadline: Option<f64>) -> Stage {
        Stage {
            k: 1.0,
            theta_d: 0.0,
            until,
            deadline,
        }
    }

    #[test]
    fn a_deadline_needs_a_known_start() {
        let two = |first: Stage, second: Stage| Control::TwoStep {
            stages: vec![first, second, stage(None, None)],
        };
        let open = stage(Some(Until::Settled), None);
        let bounded = stage(Some(Until::Settled), Some(5.0));
        let e = two(open, bounded).validate().unwrap_err().to_string();
        assert!(
            e.starts_with("control.stages[1].deadline: a deadline after"),
            "{e}"
        );
        assert!(two(stage(Some(Until::Settled), Some(3.0)), bounded)
            .validate()
            .is_ok());
        let e = two(open, stage(Some(Until::At(9.0)), None))
            .validate()
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("control.stages[1].until: a fixed time after"),
            "{e}"
        );
    }

    #[test]
    fn a_replayed_run_switches_where_it_did_and_nowhere_else() {
        let control = Control::TwoStep {
            stages: vec![
                stage(Some(Until::Settled), Some(30.0)),
                stage(Some(Until::Settled), None),
                stage(None, None),
            ],
        };
        // The run switched once, at 23.5 s, and the second stage never
        // settled: replayed, the first ends at 23.5 s and the second runs on.
        let Control::TwoStep { stages } = control.with_switch_times(&[23.5]) else {
            panic!("two-step")
        };
        assert_eq!(stages.len(), 2);
        assert_eq!(
            (stages[0].until, stages[0].deadline),
            (Some(Until::At(23.5)), None)
        );
        assert_eq!((stages[1].until, stages[1].deadline), (None, None));
    }
}
