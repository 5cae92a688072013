//! The fit's residual: the run against the paper's reduced model with
//! trial parameters, restarted from the run's own state in each window.
//!
//! Each window starts from the run's sample at its start: its positions
//! and velocities (x, y, θ, φ, ẋ, ẏ, θ̇, α) as they are, its momenta
//! recomputed through the trial parameters p (eq. 5). The shadow windows'
//! restart ([`crate::shadow`]) maps momenta through the scenario's
//! parameters instead; here that would tie the model to the scenario's
//! parameters and fake identifiability. The model with p is integrated
//! over the window by RK4 at the scenario's step under the same control
//! (the run's switches replayed), and compared sample by sample.
//!
//! The J_LT and J_RW columns of both sides are their momenta through the
//! scenario's parameters: a fixed linear map of the velocities, so that a
//! column's size does not move with p (momenta through p would shrink with
//! the masses and pull a fit towards small masses). Each column is divided
//! by its range over the run, so that metres, radians and newton-metres
//! weigh alike.

use models::{Params, Recorded, Sample, Scenario};
use rayon::prelude::*;
use serde::Serialize;

use crate::error::CompareError;
use crate::mutant::Param;
use crate::shadow;

use super::symmetry;

/// One quantity the residual compares, sample by sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Column {
    JLt,
    JRw,
    Theta,
    X,
    Y,
    Phi,
    Alpha,
    Tau,
}

impl Column {
    /// The column's name, as in a run's CSV.
    pub fn name(self) -> &'static str {
        match self {
            Column::JLt => "j_lt",
            Column::JRw => "j_rw",
            Column::Theta => "theta",
            Column::X => "x",
            Column::Y => "y",
            Column::Phi => "phi",
            Column::Alpha => "alpha",
            Column::Tau => "tau",
        }
    }

    /// The column's value at `s`, momenta through `params` (the
    /// scenario's); `None` for a τ the sample does not have.
    fn value(self, s: &Sample, params: &Params) -> Option<f64> {
        let st = &s.state;
        Some(match self {
            Column::JLt => params.momenta(st).j_lt,
            Column::JRw => params.momenta(st).j_rw,
            Column::Theta => st.theta,
            Column::X => st.x,
            Column::Y => st.y,
            Column::Phi => st.phi,
            Column::Alpha => st.alpha,
            Column::Tau => s.tau?,
        })
    }
}

/// A column left out of the residual, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeftOut {
    pub column: Column,
    pub why: &'static str,
}

/// What the fit minimises: the run cut into windows, the columns and their
/// scales, and the parameters being fitted.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    /// The scenario, replaying the run's switches.
    scenario: Scenario,
    /// The parameters being fitted, in [`Param::ALL`] order.
    pub free: Vec<Param>,
    pub columns: Vec<Column>,
    /// Each column's range over the run, in the column's units.
    pub scales: Vec<f64>,
    /// The run's samples of each window, its start sample first.
    windows: Vec<Vec<Sample>>,
    /// The control keeps the head locked ([`symmetry::head_locked`]).
    head_locked: bool,
}

/// The residual of one evaluation, window by window: for each window its
/// samples' scaled differences, sample-major, column-minor.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Residual {
    pub windows: Vec<Vec<f64>>,
}

impl Residual {
    /// Every window's entries in one vector.
    pub fn flat(&self) -> Vec<f64> {
        self.windows.iter().flatten().copied().collect()
    }

    /// The sum of squares.
    pub fn cost(&self) -> f64 {
        self.windows.iter().flatten().map(|r| r * r).sum()
    }
}

impl Problem {
    /// The residual of `run`, a run of `scenario`, in windows of
    /// `per_window` samples, for the parameters `free`; τ is a column
    /// where `torque` is asked and the run has τ at every sample.
    pub fn new(
        scenario: &Scenario,
        run: &dyn Recorded,
        per_window: usize,
        free: Vec<Param>,
        torque: bool,
    ) -> Result<(Problem, Vec<LeftOut>), CompareError> {
        let samples: Vec<Sample> = run.samples().collect();
        let mut candidates = vec![
            Column::JLt,
            Column::JRw,
            Column::Theta,
            Column::X,
            Column::Y,
        ];
        let mut left_out = Vec::new();
        if scenario.control.is_closed_loop() {
            candidates.extend([Column::Phi, Column::Alpha]);
        } else {
            for column in [Column::Phi, Column::Alpha] {
                left_out.push(LeftOut {
                    column,
                    why: "the control prescribes it in time: no parameter moves it",
                });
            }
        }
        if !torque {
            left_out.push(LeftOut {
                column: Column::Tau,
                why: "left out as asked",
            });
        } else if samples.iter().skip(1).all(|s| s.tau.is_some()) {
            // A step-wise engine has applied no torque yet at t = 0; a
            // window's first τ is left out of the residual anyway.
            candidates.push(Column::Tau);
        } else {
            left_out.push(LeftOut {
                column: Column::Tau,
                why: "the run has no torque at every sample after t = 0",
            });
        }
        let mut columns = Vec::new();
        let mut scales = Vec::new();
        for column in candidates {
            let (lo, hi) = samples
                .iter()
                .filter_map(|s| column.value(s, &scenario.params))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            let range = hi - lo;
            // A column that does not move over the run has no scale to
            // weigh it by; its model moves no more than the data does.
            if range.is_finite() && range > f64::EPSILON * hi.abs().max(lo.abs()) {
                columns.push(column);
                scales.push(range);
            } else {
                left_out.push(LeftOut {
                    column,
                    why: "constant over the run",
                });
            }
        }
        let mut windows = Vec::new();
        let mut start = 0;
        while start + 1 < samples.len() {
            let end = (start + per_window).min(samples.len() - 1);
            windows.push(samples[start..=end].to_vec());
            start = end;
        }
        if windows.is_empty() {
            return Err(CompareError::Fit(
                "the run has a single sample: nothing to fit".to_string(),
            ));
        }
        Ok((
            Problem {
                scenario: scenario.replaying(run.switches()),
                head_locked: symmetry::head_locked(scenario),
                free,
                columns,
                scales,
                windows,
            },
            left_out,
        ))
    }

    /// The same problem fitting only `free`, the others at the scenario's
    /// values.
    pub fn with_free(&self, free: Vec<Param>) -> Problem {
        Problem {
            free,
            ..self.clone()
        }
    }

    /// The number of windows.
    pub fn window_count(&self) -> usize {
        self.windows.len()
    }

    /// Each window's start and end (s).
    pub fn window_times(&self) -> Vec<(f64, f64)> {
        self.windows
            .iter()
            .map(|w| (w[0].state.t, w[w.len() - 1].state.t))
            .collect()
    }

    /// The scenario's parameters with each free one scaled by e^q.
    pub fn params(&self, q: &[f64]) -> Params {
        let mut p = self.scenario.params;
        for (param, q) in self.free.iter().zip(q) {
            param.scale(&mut p, q.exp());
        }
        p
    }

    /// The residual at log-factors `q` (one per free parameter).
    pub fn residual(&self, q: &[f64]) -> Result<Residual, CompareError> {
        let params = self.params(q);
        let windows = self
            .windows
            .par_iter()
            .map(|window| self.window(&params, window))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Residual { windows })
    }

    fn window(&self, params: &Params, window: &[Sample]) -> Result<Vec<f64>, CompareError> {
        let start = &window[0];
        let end = window[window.len() - 1].state.t;
        let mut state = start.state;
        // A locked head's α is zero but for the engine's hinge error; the
        // model restarted with that α would turn its head at a constant
        // rate and no longer be the locked landfish the run is.
        if self.head_locked {
            state.alpha = 0.0;
        }
        let mut restarted = shadow::restart(&self.scenario, &state, params.momenta(&state), end);
        restarted.params = *params;
        let model = models::run(&analytic::Rk4Engine, &restarted).map_err(|e| {
            CompareError::Fit(format!(
                "the model with {} failed in the window from {} s: {e}",
                describe(params),
                start.state.t
            ))
        })?;
        let mut r = Vec::with_capacity(window.len() * self.columns.len());
        for (k, (data, model)) in window.iter().zip(&model.samples).enumerate() {
            for (column, scale) in self.columns.iter().zip(&self.scales) {
                // The τ at a sample is what the last step applied: at a
                // window's start that step belongs to the window before
                // (which has the sample as its end), and under a switch
                // there it is the previous stage's.
                if k == 0 && *column == Column::Tau {
                    r.push(0.0);
                    continue;
                }
                let at = |s: &Sample| column.value(s, &self.scenario.params).unwrap_or(f64::NAN);
                let d = (at(model) - at(data)) / scale;
                // Only a τ the run does not have is missing.
                r.push(if d.is_nan() { 0.0 } else { d });
            }
        }
        Ok(r)
    }
}

fn describe(p: &Params) -> String {
    Param::ALL
        .iter()
        .map(|q| format!("{} = {}", q.name(), q.value(p)))
        .collect::<Vec<_>>()
        .join(", ")
}
