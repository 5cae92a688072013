//! Which landfish a run is: the parameters of the paper's reduced model
//! that best explain it, by multiple shooting over windows
//! (`residual.rs`), Levenberg–Marquardt in the log-factors (`solve.rs`), and
//! what the data can and cannot identify (`identify.rs`, with the derived
//! unseen directions in [`symmetry`]); for an engine, the same fit at the
//! refinement's three steps extrapolated to dt → 0 ([`refine()`]).
//!
//! Identifiability is a property of the equations (docs/fit.md derives it
//! per control kind, with and without τ); the fit confirms it with the
//! singular values of the scaled Jacobian, and never moves along a
//! direction it cannot see.

mod identify;
mod refine;
mod residual;
mod solve;
pub mod symmetry;

use std::time::Instant;

use models::{Recorded, Scenario};
use serde::Serialize;

pub use identify::{Combination, Estimate, Unseen, INTERVAL_BASIS};
pub use refine::{refine, Refined, RefinedCoefficient, RefinedEstimate, Remaining};
pub use residual::{Column, LeftOut};

use crate::error::CompareError;
use crate::mutant::Param;
use residual::Problem;

/// What to fit, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The parameters to fit; the others stay at the scenario's values.
    pub params: Vec<Param>,
    /// Window length (s): a whole number of the scenario's samples.
    pub window: f64,
    /// Whether τ is a column, where the run has it.
    pub torque: bool,
    /// The most Levenberg–Marquardt iterations of each solve before the fit
    /// is declared not converged ([`DEFAULT_MAX_ITERATIONS`] unless the user
    /// asks for more).
    pub max_iterations: usize,
}

/// The iterations a fit is allowed by default: the stored fits of the
/// open-loop built-ins (`cargo xtask fit`) took 9 to 21 for both solves
/// together.
pub const DEFAULT_MAX_ITERATIONS: usize = 50;

/// The residual after the fit, scaled as the fit saw it (each column over
/// its range over the run: dimensionless).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResidualSummary {
    /// Root mean square at the scenario's parameters and at the fit's.
    pub initial_rms: f64,
    pub rms: f64,
    /// The largest |entry|, its time (s) and its column.
    pub max: f64,
    pub t_max: f64,
    pub column_max: Option<Column>,
    /// Root mean square per column, in the fit's column order.
    pub per_column: Vec<(Column, f64)>,
    pub windows: Vec<WindowResidual>,
}

/// One window's residual after the fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WindowResidual {
    pub start: f64,
    pub end: f64,
    pub rms: f64,
    pub max: f64,
}

/// What a fit identifies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Identification {
    /// Every free parameter's estimate but the held ones', fitted with the
    /// held ones at the scenario's values.
    pub estimates: Vec<Estimate>,
    /// The combinations the run identifies whatever is held
    /// ([`symmetry::coefficients`]), those that move with a fitted
    /// parameter.
    pub coefficients: Vec<CoefficientEstimate>,
    /// The parameters held at the scenario's values, one per unseen
    /// direction: every estimate is relative to them.
    pub held: Vec<Param>,
    pub combinations: Vec<Combination>,
    pub unseen: Vec<Unseen>,
    /// The singular values of the unseen directions, largest first.
    pub unseen_singular_values: Vec<f64>,
    /// ‖J(h) − J(2h)‖_F: singular values at or below it are unseen.
    pub singular_value_bound: f64,
    pub interval_basis: &'static str,
    /// Degrees of freedom of the t quantile (windows − 1).
    pub degrees_of_freedom: usize,
}

/// A fit of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    pub scenario: String,
    /// The parameters asked for, in [`Param::ALL`] order.
    pub params: Vec<Param>,
    pub window: f64,
    pub windows: usize,
    pub columns: Vec<Column>,
    /// Each column's range over the run (its units), the residual's scale.
    pub scales: Vec<f64>,
    pub left_out: Vec<LeftOut>,
    pub identification: Identification,
    pub residual: ResidualSummary,
    pub iterations: usize,
    /// Model integrations over the whole run (one per residual evaluation).
    pub evaluations: usize,
    /// Wall time of the fit (s) and per window.
    pub seconds: f64,
    pub seconds_per_window: f64,
}

/// Fits the parameters `options.params` to `run`, a run of `scenario`.
///
/// A fit that does not converge is an error naming its last step and
/// residual; a fit whose data see none of the parameters is not: its
/// [`Identification`] has no estimates and names the unseen directions.
pub fn fit(
    scenario: &Scenario,
    run: &dyn Recorded,
    options: &Options,
) -> Result<Fit, CompareError> {
    let started = Instant::now();
    let mut free = options.params.clone();
    free.sort_unstable();
    free.dedup();
    if free.is_empty() {
        return Err(CompareError::Fit("no parameter to fit".to_string()));
    }
    let per_window = crate::shadow::samples_per_window(scenario, options.window)?;
    let (problem, left_out) =
        Problem::new(scenario, run, per_window, free.clone(), options.torque)?;
    if problem.columns.is_empty() {
        return Ok(still(scenario, options, free, &problem, left_out, started));
    }
    let solution = solve::solve(&problem, vec![0.0; free.len()], options.max_iterations)?;
    let entries: usize = solution.residual.windows.iter().map(Vec::len).sum();
    converged(&solution, entries)?;
    let torque = problem.columns.contains(&Column::Tau);
    let at = problem.params(&solution.q);
    let symmetries = symmetry::symmetries(scenario, &at, torque);
    let directions = identify::directions(&free, &symmetries, &solution);
    let held: Vec<Param> = directions.held.iter().map(|&i| free[i]).collect();
    let (mut iterations, mut evaluations) = (solution.iterations, solution.evaluations);
    // With the unseen directions pinned by holding one parameter each,
    // every other parameter is seen: fitted again from where the first
    // fit's minimum meets the held values.
    let kept: Vec<usize> = (0..free.len())
        .filter(|i| !directions.held.contains(i))
        .collect();
    let (estimates, coefficients) = if kept.is_empty() {
        (Vec::new(), Vec::new())
    } else if held.is_empty() {
        (
            identify::estimates(&free, &scenario.params, &solution),
            coefficients(scenario, &problem, &solution, torque),
        )
    } else {
        let kept_params: Vec<Param> = kept.iter().map(|&i| free[i]).collect();
        let pinned = problem.with_free(kept_params.clone());
        let start = kept.iter().map(|&i| directions.gauged[i]).collect();
        let second = solve::solve(&pinned, start, options.max_iterations)?;
        converged(&second, entries)?;
        iterations += second.iterations;
        evaluations += second.evaluations;
        (
            identify::estimates(&kept_params, &scenario.params, &second),
            coefficients(scenario, &pinned, &second, torque),
        )
    };
    let identification = Identification {
        estimates,
        coefficients,
        held,
        combinations: directions.combinations,
        unseen: directions.unseen,
        unseen_singular_values: directions.unseen_singular_values,
        singular_value_bound: solution.jacobian_error,
        interval_basis: INTERVAL_BASIS,
        degrees_of_freedom: problem.window_count().saturating_sub(1),
    };
    let residual = summary(&problem, &solution, scenario.sample);
    let seconds = started.elapsed().as_secs_f64();
    Ok(Fit {
        scenario: scenario.name.clone(),
        params: free,
        window: options.window,
        windows: problem.window_count(),
        columns: problem.columns.clone(),
        scales: problem.scales.clone(),
        left_out,
        identification,
        residual: ResidualSummary {
            initial_rms: rms(solution.initial_cost, entries),
            ..residual
        },
        iterations,
        evaluations,
        seconds,
        seconds_per_window: seconds / problem.window_count() as f64,
    })
}

/// The fit of a run in which nothing moves: no column to fit, every
/// direction unseen.
fn still(
    scenario: &Scenario,
    options: &Options,
    free: Vec<Param>,
    problem: &Problem,
    left_out: Vec<LeftOut>,
    started: Instant,
) -> Fit {
    let seconds = started.elapsed().as_secs_f64();
    Fit {
        scenario: scenario.name.clone(),
        window: options.window,
        windows: problem.window_count(),
        columns: Vec::new(),
        scales: Vec::new(),
        left_out,
        identification: Identification {
            estimates: Vec::new(),
            coefficients: Vec::new(),
            held: free.clone(),
            combinations: Vec::new(),
            unseen: free
                .iter()
                .map(|p| Unseen {
                    name: format!("{}: every column of the run is constant, so no parameter changes what it shows", p.name()),
                    weights: vec![(*p, 1.0)],
                    derived: true,
                })
                .collect(),
            unseen_singular_values: vec![0.0; free.len()],
            singular_value_bound: 0.0,
            interval_basis: INTERVAL_BASIS,
            degrees_of_freedom: problem.window_count().saturating_sub(1),
        },
        residual: ResidualSummary {
            initial_rms: 0.0,
            rms: 0.0,
            max: 0.0,
            t_max: 0.0,
            column_max: None,
            per_column: Vec::new(),
            windows: Vec::new(),
        },
        params: free,
        iterations: 0,
        evaluations: 0,
        seconds,
        seconds_per_window: seconds / problem.window_count() as f64,
    }
}

/// An identified combination's estimate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoefficientEstimate {
    pub name: &'static str,
    /// Its value at the fit's parameters and at the scenario's (its units).
    pub value: f64,
    pub scenario_value: f64,
    /// value over scenario_value, and its 95 % interval.
    pub factor: f64,
    pub interval: Option<[f64; 2]>,
}

/// The run's identified combinations at `solution` of `problem`, their
/// intervals by the delta method through the fit's covariance.
fn coefficients(
    scenario: &Scenario,
    problem: &Problem,
    solution: &solve::Solution,
    torque: bool,
) -> Vec<CoefficientEstimate> {
    let covariance = identify::covariance(solution);
    let phi0 = scenario.initial.phi;
    let fitted = problem.params(&solution.q);
    symmetry::coefficients(scenario, torque)
        .into_iter()
        .filter_map(|c| {
            let log = |q: &[f64]| (c.value)(&problem.params(q), phi0).ln();
            // d ln c / d q by central differences: c is a rational
            // function of e^q, smooth at any positive parameters.
            let h = 1e-6;
            let gradient = nalgebra::DVector::from_iterator(
                solution.q.len(),
                (0..solution.q.len()).map(|i| {
                    let mut plus = solution.q.clone();
                    let mut minus = solution.q.clone();
                    plus[i] += h;
                    minus[i] -= h;
                    (log(&plus) - log(&minus)) / (2.0 * h)
                }),
            );
            // A combination no fitted parameter moves is not estimated.
            if gradient.amax() < 1e-9 {
                return None;
            }
            let value = (c.value)(&fitted, phi0);
            let scenario_value = (c.value)(&scenario.params, phi0);
            let centre = (value / scenario_value).ln();
            Some(CoefficientEstimate {
                name: c.name,
                value,
                scenario_value,
                factor: centre.exp(),
                interval: identify::interval(&covariance, &gradient, centre),
            })
        })
        .collect()
}

fn rms(cost: f64, count: usize) -> f64 {
    (cost / count.max(1) as f64).sqrt()
}

/// An error naming the last step and the residual where `solution` did not
/// converge.
fn converged(solution: &solve::Solution, entries: usize) -> Result<(), CompareError> {
    if solution.converged {
        return Ok(());
    }
    Err(CompareError::Fit(format!(
        "the fit did not converge in {} iterations: its last step changed a log-factor by {:.3e}, the residual's root mean square is {:.3e} (from {:.3e})",
        solution.iterations,
        solution.last_step,
        rms(solution.residual.cost(), entries),
        rms(solution.initial_cost, entries),
    )))
}

fn summary(problem: &Problem, solution: &solve::Solution, sample: f64) -> ResidualSummary {
    let width = problem.columns.len();
    let mut per_column = vec![0.0; width];
    let mut count = 0usize;
    let mut max = (0.0f64, 0.0f64, problem.columns[0]);
    let mut windows = Vec::new();
    let mut total = 0.0;
    for (r, (start, end)) in solution.residual.windows.iter().zip(problem.window_times()) {
        let mut sum = 0.0;
        let mut window_max = 0.0f64;
        for (k, value) in r.iter().enumerate() {
            per_column[k % width] += value * value;
            sum += value * value;
            window_max = window_max.max(value.abs());
            if value.abs() > max.0 {
                max = (
                    value.abs(),
                    start + (k / width) as f64 * sample,
                    problem.columns[k % width],
                );
            }
        }
        count += r.len() / width;
        total += sum;
        windows.push(WindowResidual {
            start,
            end,
            rms: (sum / r.len().max(1) as f64).sqrt(),
            max: window_max,
        });
    }
    ResidualSummary {
        initial_rms: 0.0,
        rms: (total / (count * width).max(1) as f64).sqrt(),
        max: max.0,
        t_max: max.1,
        column_max: Some(max.2),
        per_column: problem
            .columns
            .iter()
            .zip(per_column)
            .map(|(c, s)| (*c, (s / count.max(1) as f64).sqrt()))
            .collect(),
        windows,
    }
}
