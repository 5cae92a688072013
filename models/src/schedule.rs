//! Which control law governs which engine step: the one definition of a
//! two-step switch on the step grid, used by every engine and by the
//! reference's segment boundaries.
//!
//! Step n runs from t_n = n·dt to t_{n+1}. A stage with `until` = u ends
//! at step round(u/dt): validation accepts only an `until` that is a whole
//! number of steps, so the switch falls on a step boundary and every engine
//! switches at the same instant, whatever its own integrator.

use crate::control::{Control, Law};

/// The laws of a run and the steps at which they switch.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Each stage's law and the step at which it ends (exclusive); the
    /// last stage has none.
    stages: Vec<(Law, Option<u64>)>,
}

impl Schedule {
    /// The schedule of `control` on the grid of step `dt` (s).
    pub fn new(control: &Control, dt: f64) -> Schedule {
        let stages = match control {
            Control::TwoStep { stages } => stages
                .iter()
                .map(|s| {
                    let law = Law::Proportional {
                        k: s.k,
                        theta_d: s.theta_d,
                    };
                    (law, s.until.map(|until| steps_to(until, dt)))
                })
                .collect(),
            other => vec![(other.single_law(), None)],
        };
        Schedule { stages }
    }

    /// Index of the stage step `step` belongs to: the first whose end lies
    /// after it, else the last.
    pub fn stage_at(&self, step: u64) -> usize {
        self.stages
            .iter()
            .position(|(_, end)| end.is_some_and(|end| step < end))
            .unwrap_or(self.stages.len() - 1)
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

    /// The steps at which the law switches, in order: integrators that
    /// span several steps restart there, since α̇ jumps.
    pub fn switch_steps(&self) -> impl Iterator<Item = u64> + '_ {
        self.stages.iter().filter_map(|(_, end)| *end)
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

    #[test]
    fn a_switch_belongs_to_the_step_that_starts_there() {
        let control = Control::TwoStep {
            stages: vec![
                Stage {
                    k: 10.0,
                    theta_d: 0.2,
                    until: Some(0.3),
                },
                Stage {
                    k: 1.0,
                    theta_d: 0.0,
                    until: None,
                },
            ],
        };
        // 0.3 / 0.1 is 2.9999999999999996 in f64: rounding puts it on step 3.
        let s = Schedule::new(&control, 0.1);
        assert_eq!(s.switch_steps().collect::<Vec<_>>(), vec![3]);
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
    fn single_law_controllers_never_switch() {
        let s = Schedule::new(&Control::Locked, 1e-3);
        assert_eq!(s.switch_steps().count(), 0);
        assert_eq!(s.law_at(12345), Law::Zero);
    }
}
