//! The figures one run of a sweep cell is summed up by, and each figure's
//! error against the reference's run of the same cell.

use models::{Control, Scenario, Settle, Trajectory};
use serde::{Deserialize, Serialize};

use crate::difference::max_momentum_heading_error;
use crate::gait::{per_cycle, GaitFigures};

/// What one run did. Lengths in m, angles in rad, times in s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunFigures {
    /// Simulated time the run reached (s): the scenario's duration unless
    /// it stopped early.
    pub duration: f64,
    /// |T(end) − T(0)| (m).
    pub displacement: f64,
    /// θ(end) − θ(0) (rad), instantaneous.
    pub heading_change: f64,
    /// Per-cycle figures where the control is periodic.
    pub gait: Option<GaitFigures>,
    /// Closed loop: whether [`Settle::DEFAULT`] holds over the run's last
    /// hold seconds, on the final θ_d.
    pub settled: Option<bool>,
    /// Closed loop: [`Settle::DEFAULT`]'s settling time on the final θ_d.
    pub settling_time: Option<f64>,
    pub final_theta: f64,
    /// φ̇ = α at the end (rad/s).
    pub final_phi_dot: f64,
    pub final_j_lt: f64,
    pub final_j_rw: f64,
}

impl RunFigures {
    /// The figures of `trajectory`, a run of `scenario`.
    pub fn of(trajectory: &Trajectory, scenario: &Scenario) -> RunFigures {
        let first = &trajectory.samples[0];
        let last = trajectory.last();
        let theta_d = scenario.control.final_theta_d();
        let (rule, samples) = (Settle::DEFAULT, &trajectory.samples);
        RunFigures {
            duration: last.state.t,
            displacement: (last.state.x - first.state.x).hypot(last.state.y - first.state.y),
            heading_change: last.state.theta - first.state.theta,
            gait: models::sweep::control_period(&scenario.control)
                .and_then(|period| per_cycle(trajectory, period)),
            settled: theta_d.map(|d| rule.settled_at_end(samples, d)),
            settling_time: theta_d.and_then(|d| rule.settling_time(samples, d)),
            final_theta: last.state.theta,
            final_phi_dot: last.state.alpha,
            final_j_lt: last.momenta.j_lt,
            final_j_rw: last.momenta.j_rw,
        }
    }

    /// The numeric figures by name, in column order (`None` where a figure
    /// does not apply to the run).
    pub fn numbers(&self) -> [(&'static str, Option<f64>); 10] {
        let gait = |f: fn(&GaitFigures) -> f64| self.gait.as_ref().map(f);
        [
            ("displacement", Some(self.displacement)),
            ("heading_change", Some(self.heading_change)),
            ("j_lt_gain_per_cycle", gait(|g| g.j_lt_gain_per_cycle)),
            ("turn_per_cycle", gait(|g| g.turn_per_cycle)),
            ("advance", gait(|g| g.advance)),
            ("settling_time", self.settling_time),
            ("final_theta", Some(self.final_theta)),
            ("final_phi_dot", Some(self.final_phi_dot)),
            ("final_j_lt", Some(self.final_j_lt)),
            ("final_j_rw", Some(self.final_j_rw)),
        ]
    }
}

/// Whether `control` is periodic, so that the per-cycle figures apply.
pub fn is_periodic(control: &Control) -> bool {
    models::sweep::control_period(control).is_some()
}

/// An engine's figures against the reference's on the same cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureErrors {
    /// engine − reference for each of [`RunFigures::numbers`], by name;
    /// `None` where either lacks the figure.
    pub errors: Vec<(String, Option<f64>)>,
    /// Largest |ΔJ_LT|, |ΔJ_RW|, |Δθ| over the samples.
    pub max_error: f64,
}

impl FigureErrors {
    /// Both runs must be whole runs of one scenario (the same sample times).
    pub fn between(
        run: (&RunFigures, &Trajectory),
        reference: (&RunFigures, &Trajectory),
    ) -> FigureErrors {
        let errors = run
            .0
            .numbers()
            .into_iter()
            .zip(reference.0.numbers())
            .map(|((name, a), (_, b))| (name.to_string(), a.zip(b).map(|(a, b)| a - b)))
            .collect();
        FigureErrors {
            errors,
            max_error: max_momentum_heading_error(run.1, reference.1),
        }
    }
}
