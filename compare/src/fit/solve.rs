//! Levenberg–Marquardt over the log-factors q (p = p_scenario·e^q, so every
//! parameter stays positive), with a Jacobian by central differences.
//!
//! The model is integrated by fixed-step RK4 on the same grid whatever p
//! is, so the residual is a smooth function of q and central differences
//! are accurate to O(h²) plus rounding. The Jacobian is taken at h and at
//! 2h: their difference is three times the O(h²) error of the one at h
//! (plus both roundings), and it bounds how far any singular value of the
//! Jacobian at h can be from the exact one (Weyl's inequality). A singular
//! value at or below that bound cannot be told from zero: its direction is
//! one the data cannot see, and the steps never move along it.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use super::residual::{Problem, Residual};
use crate::error::CompareError;

/// Central-difference step in q: 1e-4, where the O(h²) truncation (about
/// 1e-9 of the residual's curvature) and rounding (1e-16/h of the
/// residual's size, 1e-12) are both far below any step error an engine
/// has.
pub(crate) const DIFFERENCE_STEP: f64 = 1e-4;
/// The largest change of any log-factor in one step: a factor e^0.5, so
/// that a step far outside the linear range is cut rather than taken.
const MAX_STEP: f64 = 0.5;
/// Converged when a step changes no log-factor by more than this, or the
/// sum of squares by less than this fraction of itself: both at the level
/// of the residual's rounding.
const STEP_TOLERANCE: f64 = 1e-10;
const COST_TOLERANCE: f64 = 1e-12;

/// The residual's Jacobian in q, one column per free parameter: entries
/// flattened as [`Residual::flat`].
pub(crate) fn jacobian(
    problem: &Problem,
    q: &[f64],
    h: f64,
) -> Result<(DMatrix<f64>, usize), CompareError> {
    let columns = (0..q.len())
        .into_par_iter()
        .map(|i| {
            let at = |dq: f64| {
                let mut q = q.to_vec();
                q[i] += dq;
                problem.residual(&q).map(|r| r.flat())
            };
            let (plus, minus) = (at(h)?, at(-h)?);
            Ok(plus
                .iter()
                .zip(&minus)
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect::<Vec<f64>>())
        })
        .collect::<Result<Vec<_>, CompareError>>()?;
    let rows = columns.first().map_or(0, Vec::len);
    let matrix = DMatrix::from_fn(rows, q.len(), |r, c| columns[c][r]);
    Ok((matrix, 2 * q.len()))
}

/// The Jacobian at the solution and what bounds its error.
#[derive(Debug, Clone)]
pub(crate) struct Solution {
    pub q: Vec<f64>,
    pub residual: Residual,
    /// The starting residual's sum of squares.
    pub initial_cost: f64,
    pub jacobian: DMatrix<f64>,
    /// ‖J(h) − J(2h)‖_F at the solution.
    pub jacobian_error: f64,
    /// How many directions the data see (singular values above the bound).
    pub seen: usize,
    pub iterations: usize,
    pub evaluations: usize,
    pub converged: bool,
    /// The last step's largest log-factor change.
    pub last_step: f64,
}

/// The number of singular values of `j` above `bound`.
pub(crate) fn seen(j: &DMatrix<f64>, bound: f64) -> usize {
    j.singular_values().iter().filter(|s| **s > bound).count()
}

/// The Jacobian at `q` and its error bound.
fn jacobian_with_bound(
    problem: &Problem,
    q: &[f64],
) -> Result<(DMatrix<f64>, f64, usize), CompareError> {
    let (j, n1) = jacobian(problem, q, DIFFERENCE_STEP)?;
    let (j2, n2) = jacobian(problem, q, 2.0 * DIFFERENCE_STEP)?;
    Ok((j.clone(), (j - j2).norm(), n1 + n2))
}

/// Minimises the residual's sum of squares from `q` (0: the scenario's
/// parameters), stepping only in the directions the data see.
pub(crate) fn solve(
    problem: &Problem,
    mut q: Vec<f64>,
    max_iterations: usize,
) -> Result<Solution, CompareError> {
    let n = problem.free.len();
    let mut residual = problem.residual(&q)?;
    let initial_cost = residual.cost();
    let mut cost = initial_cost;
    let mut evaluations = 1;
    let (mut j, bound, used) = jacobian_with_bound(problem, &q)?;
    evaluations += used;
    let seen_count = seen(&j, bound);
    let mut lambda: Option<f64> = None;
    let mut converged = false;
    let mut iterations = 0;
    let mut last_step = f64::INFINITY;
    while iterations < max_iterations && seen_count > 0 {
        iterations += 1;
        let svd = j.clone().svd(true, true);
        let (u, v_t) = (svd.u.as_ref().unwrap(), svd.v_t.as_ref().unwrap());
        let sigma = &svd.singular_values;
        let order = sorted_desc(sigma);
        let r = DVector::from_vec(residual.flat());
        // What a full Gauss–Newton step would gain, ‖U_sᵀr‖²: once it is
        // at the sum of squares' rounding level the minimum is reached, even
        // where a weakly seen direction would still let steps wander.
        let gain: f64 = order
            .iter()
            .take(seen_count)
            .map(|&k| u.column(k).dot(&r).powi(2))
            .sum();
        if gain <= COST_TOLERANCE * cost {
            converged = true;
            last_step = 0.0;
            break;
        }
        let lambda_now = *lambda.get_or_insert(1e-3 * sigma[order[0]].powi(2));
        let mut step = DVector::zeros(n);
        for &k in order.iter().take(seen_count) {
            let s = sigma[k];
            let coefficient = -s / (s * s + lambda_now) * u.column(k).dot(&r);
            step += v_t.row(k).transpose() * coefficient;
        }
        let largest = step.amax();
        if largest > MAX_STEP {
            step *= MAX_STEP / largest;
        }
        last_step = step.amax();
        let trial: Vec<f64> = q.iter().zip(step.iter()).map(|(q, d)| q + d).collect();
        let trial_residual = problem.residual(&trial);
        evaluations += 1;
        match trial_residual {
            Ok(tr) if tr.cost() < cost => {
                let reduction = (cost - tr.cost()) / cost;
                q = trial;
                cost = tr.cost();
                residual = tr;
                lambda = Some(lambda_now / 3.0);
                if last_step < STEP_TOLERANCE || reduction < COST_TOLERANCE {
                    converged = true;
                    break;
                }
                let (next, used) = jacobian(problem, &q, DIFFERENCE_STEP)?;
                j = next;
                evaluations += used;
            }
            // A step that does not lower the sum of squares (or leaves the
            // model's valid range) is retried shorter, until it is below
            // what rounding moves.
            _ => {
                if last_step < STEP_TOLERANCE {
                    converged = true;
                    break;
                }
                lambda = Some(lambda_now * 4.0);
            }
        }
    }
    if seen_count == 0 {
        converged = true;
        last_step = 0.0;
    }
    let (jacobian, jacobian_error, used) = jacobian_with_bound(problem, &q)?;
    evaluations += used;
    Ok(Solution {
        seen: seen(&jacobian, jacobian_error),
        q,
        residual,
        initial_cost,
        jacobian,
        jacobian_error,
        iterations,
        evaluations,
        converged,
        last_step,
    })
}

/// Indices of `values`, largest first.
pub(crate) fn sorted_desc(values: &DVector<f64>) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|a, b| values[*b].total_cmp(&values[*a]));
    order
}
