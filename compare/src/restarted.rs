//! Runs restarted at the reference's state every window: how a closed loop
//! is refined.
//!
//! A closed loop amplifies a change of its state thousands of times over a
//! run, so an engine's runs at dt, dt/2 and dt/4 part, and neither their
//! trajectories nor their shadow windows ([`crate::shadow`]) extrapolate
//! to dt → 0 where the loop is chaotic. Started at every window from the
//! same state, the reference's at that time, they cannot part: each window
//! is a short run from a known state, whose error is a smooth function of
//! the step (a model error plus a step error), however much the loop
//! amplifies over the whole run.
//!
//! [`Restarted`] is an engine: the wrapped engine, started afresh at each
//! window's start from the reference's state there (x, y, θ, φ, α, J_LT,
//! J_RW), the controller seen from that time on ([`models::Control::after`])
//! with the two-step switches where the reference took them, so that a run
//! of it is a run like any other (kept in memory or on disk, measured by the
//! same code). Its sample at a window's end is the wrapped engine's state
//! after the whole window, before the restart.
//!
//! What the restart drops: the engine's own lateral slip and whatever
//! internal state it keeps (MuJoCo's contact depth and servos start as at
//! any run's start), as the shadow windows' restart of the reference does.

use models::{Engine, EngineError, Params, Recorded, Sample, Scenario, Simulation, State, Switch};

use crate::error::CompareError;
use crate::shadow::{restart, samples_per_window};

/// An engine run over windows, each started at the reference's state.
pub struct Restarted<'a> {
    engine: &'a dyn Engine,
    /// The reference's sample at each window's start, in order; the first
    /// at t = 0.
    starts: Vec<Sample>,
    /// The reference's switches (the scenario replays them), in steps of
    /// `reference_dt`.
    switches: Vec<Switch>,
    /// The step (s) the reference's switches count in: the scenario's.
    reference_dt: f64,
    /// The window (s).
    window: f64,
}

impl<'a> Restarted<'a> {
    /// `engine` over windows of `window` seconds (a whole number of the
    /// scenario's samples) of `reference`, a run of `scenario`.
    pub fn new(
        engine: &'a dyn Engine,
        scenario: &Scenario,
        reference: &dyn Recorded,
        window: f64,
    ) -> Result<Restarted<'a>, CompareError> {
        let per_window = samples_per_window(scenario, window)?;
        let starts = reference
            .samples()
            .step_by(per_window)
            // A last sample shorter than the others still gets its window.
            .take_while(|s| s.state.t < scenario.duration - 0.5 * scenario.dt)
            .collect();
        Ok(Restarted {
            engine,
            starts,
            switches: reference.switches().to_vec(),
            reference_dt: scenario.dt,
            window,
        })
    }

    /// The scenario the runs are made of, at the reference's switches.
    pub fn replaying(&self, scenario: &Scenario) -> Scenario {
        scenario.replaying(&self.switches)
    }
}

impl Engine for Restarted<'_> {
    fn name(&self) -> &str {
        self.engine.name()
    }

    /// `scenario` must replay the reference's switches
    /// ([`Restarted::replaying`]), at any step.
    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError> {
        let mut sim = Windows {
            restarted: self,
            scenario: scenario.clone(),
            next: 0,
            t0: 0.0,
            steps_left: 0,
            inner: None,
        };
        sim.restart()?;
        Ok(Box::new(sim))
    }

    fn model_params(&self, scenario: &Scenario) -> Params {
        self.engine.model_params(scenario)
    }
}

/// A run of [`Restarted`] in progress.
struct Windows<'a> {
    restarted: &'a Restarted<'a>,
    scenario: Scenario,
    /// The next window to start.
    next: usize,
    /// The running window's start (s).
    t0: f64,
    /// Engine steps left in the running window.
    steps_left: u64,
    inner: Option<Box<dyn Simulation + 'a>>,
}

impl Windows<'_> {
    /// Starts the next window from the reference's state.
    fn restart(&mut self) -> Result<(), EngineError> {
        let start = self.restarted.starts[self.next];
        let s = &self.scenario;
        let end = (start.state.t + self.restarted.window).min(s.duration);
        let mut window = restart(s, &start.state, start.momenta, end);
        window.control = window.control.within(window.duration, s.dt);
        // Drop the previous window's simulation before starting the next
        // (MuJoCo holds its model and data).
        self.inner = None;
        self.inner = Some(self.restarted.engine.start(&window)?);
        self.t0 = start.state.t;
        self.steps_left = window.steps();
        self.next += 1;
        Ok(())
    }

    fn inner(&self) -> &dyn Simulation {
        self.inner.as_deref().expect("a window is running")
    }
}

impl Simulation for Windows<'_> {
    fn advance(&mut self, mut steps: u64) -> Result<(), EngineError> {
        while steps > 0 {
            if self.steps_left == 0 {
                self.restart()?;
            }
            let n = steps.min(self.steps_left);
            let t0 = self.t0;
            self.inner
                .as_mut()
                .expect("a window is running")
                .advance(n)
                .map_err(|e| match e {
                    EngineError::Diverged {
                        engine,
                        t,
                        quantity,
                        value,
                    } => EngineError::Diverged {
                        engine,
                        t: t + t0,
                        quantity,
                        value,
                    },
                    other => other,
                })?;
            self.steps_left -= n;
            steps -= n;
        }
        Ok(())
    }

    fn state(&self) -> State {
        State {
            t: self.inner().state().t + self.t0,
            ..self.inner().state()
        }
    }

    fn hinge_torque(&self) -> Option<f64> {
        self.inner().hinge_torque()
    }

    /// The reference's switches, which every window replays, in steps of
    /// this run's dt.
    fn switches(&self) -> Vec<Switch> {
        let per_step = self.restarted.reference_dt / self.scenario.dt;
        self.restarted
            .switches
            .iter()
            .map(|s| Switch {
                step: (s.step as f64 * per_step).round() as u64,
                ..*s
            })
            .collect()
    }

    fn hinge_error(&self) -> f64 {
        self.inner().hinge_error()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_restarted_on_itself_is_itself() {
        // RK4 at rounding level, restarted every 0.7 s on the reference's
        // state, at dt and dt/2: every sample is the reference's to the two
        // integrators' difference, the windows' ends land on the sample
        // grid, the switch at 20 s falls inside a window (19.6–20.3 s), and
        // a last sample shorter than the others gets its window.
        let mut s = models::builtin("two-step-20s").expect("a built-in");
        s.duration = 22.505;
        let reference = crate::reference::run(&s).expect("the reference runs");
        let engine = analytic::Rk4Engine;
        let restarted = Restarted::new(&engine, &s, &reference, 0.7).expect("whole samples");
        let whole = models::run(&engine, &s).expect("it runs");
        let worst = |r: &models::Trajectory| {
            r.samples
                .iter()
                .zip(&reference.samples)
                .map(|(a, b)| {
                    assert!((a.state.t - b.state.t).abs() < 1e-9);
                    (a.momenta.j_lt - b.momenta.j_lt)
                        .abs()
                        .max((a.state.theta - b.state.theta).abs())
                })
                .fold(0.0, f64::max)
        };
        let whole = worst(&whole);
        for divisor in [1.0, 2.0] {
            let at =
                crate::extrapolation::at(&restarted.replaying(&s), s.dt / divisor).expect("valid");
            let run = models::run(&restarted, &at).expect("it runs");
            assert_eq!(run.samples.len(), reference.samples.len());
            // Restarted, RK4's error grows over one window only; over the
            // whole run (across the switch, A ≈ 3.5e4) over all 22.5 s.
            let restarted = worst(&run);
            assert!(restarted < 1e-9, "{restarted:e}");
            assert!(restarted < whole, "{restarted:e} against {whole:e}");
            // The switch where the reference took it, counted in this run's
            // steps.
            let times = |r: &models::Trajectory, dt: f64| -> Vec<f64> {
                r.switches.iter().map(|w| w.time(dt)).collect()
            };
            assert_eq!(times(&run, at.dt), times(&reference, s.dt));
            assert_eq!(run.switches.len(), 1);
        }
    }
}
