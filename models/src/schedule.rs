//! Which control law governs which engine step: the one definition of a
//! two-step switch on the step grid, used by every engine and by the
//! reference's segment boundaries.
//!
//! Step n runs from t_n = n·dt to t_{n+1}. A stage with `until` = u ends
//! at step round(u/dt): validation accepts only an `until` that is a whole
//! number of steps, so the switch falls on a step boundary and every engine
//! switches at the same instant, whatever its own integrator.
//!
//! A stage with `until = "settled"` ends where the engine's own heading has
//! settled on the stage's θ_d ([`Settle::DEFAULT`]), checked at every grid
//! time t_n on the state the engine reached there ([`Schedule::observe`]):
//! the first t_n at which the rule has held for its hold time is the
//! switch, and step n runs under the next stage. With a `deadline`, the
//! stage ends at the deadline's step if it has not settled by then. Each
//! engine switches on its own state, so the switch steps of a run are the
//! run's own ([`Schedule::switch_steps`]), recorded in its trajectory.

use crate::control::{Control, Law, Until};
use crate::settle::{Settle, SettleClock};

/// How a stage ends.
#[derive(Debug, Clone, Copy, PartialEq)]
enum End {
    /// The last stage: never.
    Never,
    /// At this step (exclusive), fixed in advance.
    Step(u64),
    /// Once settled on `theta_d`, or at step `deadline` at the latest.
    Settled { theta_d: f64, deadline: Option<u64> },
}

/// Why a stage ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SwitchCause {
    /// Its `until` time came.
    Time,
    /// The heading settled.
    Settled,
    /// The deadline came before the heading settled.
    Deadline,
}

impl SwitchCause {
    /// How messages name it.
    pub fn describe(self) -> &'static str {
        match self {
            SwitchCause::Time => "its until",
            SwitchCause::Settled => "settled",
            SwitchCause::Deadline => "its deadline, not settled",
        }
    }
}

/// One switch a run took: the step the next stage starts at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Switch {
    pub step: u64,
    pub cause: SwitchCause,
}

impl Switch {
    /// The switch's time (s) on a grid of step `dt` (s).
    pub fn time(&self, dt: f64) -> f64 {
        self.step as f64 * dt
    }
}

/// The laws of a run and the steps at which they switch, as far as the
/// run has got.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Each stage's law and how it ends.
    stages: Vec<(Law, End)>,
    /// The switches taken so far (fixed ones are known from the start).
    switches: Vec<Switch>,
    /// The settling clock of the stage in force, if it ends when settled.
    clock: Option<SettleClock>,
    dt: f64,
}

impl Schedule {
    /// The schedule of `control` on the grid of step `dt` (s).
    pub fn new(control: &Control, dt: f64) -> Schedule {
        let stages: Vec<(Law, End)> = match control {
            Control::TwoStep { stages } => stages
                .iter()
                .map(|s| {
                    let law = Law::Proportional {
                        k: s.k,
                        theta_d: s.theta_d,
                    };
                    let end = match s.until {
                        None => End::Never,
                        Some(Until::At(until)) => End::Step(steps_to(until, dt)),
                        Some(Until::Settled) => End::Settled {
                            theta_d: s.theta_d,
                            deadline: s.deadline.map(|d| steps_to(d, dt)),
                        },
                    };
                    (law, end)
                })
                .collect(),
            other => vec![(other.single_law(), End::Never)],
        };
        let mut schedule = Schedule {
            stages,
            switches: Vec::new(),
            clock: None,
            dt,
        };
        schedule.resolve_fixed();
        schedule
    }

    /// Records every switch fixed in advance from the stage in force on,
    /// up to the first stage that ends when settled, whose clock starts.
    fn resolve_fixed(&mut self) {
        loop {
            let current = self.switches.len();
            match self.stages[current].1 {
                End::Step(step) => self.switches.push(Switch {
                    step,
                    cause: SwitchCause::Time,
                }),
                End::Settled { theta_d, .. } => {
                    self.clock = Some(SettleClock::new(Settle::DEFAULT, theta_d));
                    return;
                }
                End::Never => {
                    self.clock = None;
                    return;
                }
            }
        }
    }

    /// Whether a stage that ends when settled is in force over step
    /// `step`: the engine must then [`Schedule::observe`] its state at
    /// grid time t_step.
    pub fn watching(&self, step: u64) -> bool {
        self.clock.is_some() && step >= self.switches.last().map_or(0, |s| s.step)
    }

    /// The engine's heading θ (rad) and turning rate θ̇ (rad/s) at grid
    /// time t_step, before step `step` is taken. Ends a stage that has
    /// settled, or reached its deadline, at `step`. Steps must be observed
    /// in order; without a stage that ends when settled this does nothing.
    pub fn observe(&mut self, step: u64, theta: f64, theta_dot: f64) {
        if !self.watching(step) {
            return;
        }
        let Some(clock) = self.clock.as_mut() else {
            return;
        };
        let End::Settled { deadline, .. } = self.stages[self.switches.len()].1 else {
            return;
        };
        let settled = clock
            .observe_at(step as f64 * self.dt, theta, theta_dot)
            .is_some();
        let late = deadline.is_some_and(|d| step >= d);
        if settled || late {
            self.switches.push(Switch {
                step,
                cause: if settled {
                    SwitchCause::Settled
                } else {
                    SwitchCause::Deadline
                },
            });
            self.resolve_fixed();
        }
    }

    /// Index of the stage step `step` belongs to, as far as the switches
    /// are known: the first whose end lies after it, else the stage in
    /// force.
    pub fn stage_at(&self, step: u64) -> usize {
        self.switches
            .iter()
            .position(|s| step < s.step)
            .unwrap_or(self.switches.len())
    }

    /// The law in force over step `step`.
    pub fn law_at(&self, step: u64) -> Law {
        self.stages[self.stage_at(step)].0
    }

    /// The law of the step that ends at step boundary `step`: the one under
    /// which an engine reached its sample there (the first law at step 0).
    pub fn law_before(&self, step: u64) -> Law {
        self.law_at(step.saturating_sub(1))
    }

    /// The switches known so far, in order: integrators that span several
    /// steps restart there, since α̇ jumps. Fixed switches are known from
    /// the start; one at a settled end once it has been observed.
    pub fn switches(&self) -> &[Switch] {
        &self.switches
    }

    /// The steps of [`Schedule::switches`].
    pub fn switch_steps(&self) -> impl Iterator<Item = u64> + '_ {
        self.switches.iter().map(|s| s.step)
    }
}

/// `time / dt` rounded to a whole number of steps.
fn steps_to(time: f64, dt: f64) -> u64 {
    (time / dt).round() as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Stage;

    fn two(first: Stage) -> Control {
        Control::TwoStep {
            stages: vec![
                first,
                Stage {
                    k: 1.0,
                    theta_d: 0.0,
                    until: None,
                    deadline: None,
                },
            ],
        }
    }

    #[test]
    fn a_switch_belongs_to_the_step_that_starts_there() {
        let control = two(Stage {
            k: 10.0,
            theta_d: 0.2,
            until: Some(Until::At(0.3)),
            deadline: None,
        });
        // 0.3 / 0.1 is 2.9999999999999996 in f64: rounding puts it on step 3.
        let s = Schedule::new(&control, 0.1);
        assert_eq!(s.switch_steps().collect::<Vec<_>>(), vec![3]);
        assert!(!s.watching(0));
        assert_eq!(s.stage_at(2), 0);
        assert_eq!(s.stage_at(3), 1);
        assert_eq!(s.stage_at(u64::MAX), 1);
        assert_eq!(
            s.law_at(0),
            Law::Proportional {
                k: 10.0,
                theta_d: 0.2
            }
        );
    }

    #[test]
    fn a_settled_stage_ends_at_the_first_grid_time_it_has_held_for_the_hold() {
        let control = two(Stage {
            k: 10.0,
            theta_d: 0.2,
            until: Some(Until::Settled),
            deadline: None,
        });
        let dt = 0.01;
        let mut s = Schedule::new(&control, dt);
        assert!(s.watching(0));
        // Out of the band until step 100 (t = 1 s), then at rest: the hold
        // of 2 s is complete at step 300.
        for step in 0..1000 {
            if s.watching(step) {
                let theta = if step < 100 { 0.5 } else { 0.2 + 0.001 };
                s.observe(step, theta, 0.0);
            }
            let expected = usize::from(step >= 300);
            assert_eq!(s.stage_at(step), expected, "step {step}");
        }
        assert_eq!(
            s.switches(),
            [Switch {
                step: 300,
                cause: SwitchCause::Settled
            }]
        );
    }

    #[test]
    fn a_deadline_ends_a_stage_that_does_not_settle() {
        let control = two(Stage {
            k: 10.0,
            theta_d: 0.2,
            until: Some(Until::Settled),
            deadline: Some(1.5),
        });
        let mut s = Schedule::new(&control, 0.01);
        for step in 0..200 {
            s.observe(step, 1.0, 0.0);
        }
        assert_eq!(
            s.switches(),
            [Switch {
                step: 150,
                cause: SwitchCause::Deadline
            }]
        );
        assert!(!s.watching(200));
    }

    #[test]
    fn single_law_controllers_never_switch() {
        let s = Schedule::new(&Control::Locked, 1e-3);
        assert_eq!(s.switch_steps().count(), 0);
        assert_eq!(s.law_at(12345), Law::Zero);
    }
}
