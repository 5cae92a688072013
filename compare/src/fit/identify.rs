//! What the data identify at the solution: the directions the scaled
//! Jacobian sees, their estimates and intervals, and the directions it
//! cannot see, held at the scenario's values so that every other parameter
//! has an estimate.
//!
//! Intervals: the Gauss–Newton covariance in the seen directions with the
//! residual's own spread, windows as independent units (a cluster
//! sandwich: (JᵀJ)⁺ Σ_w J_wᵀ r_w r_wᵀ J_w (JᵀJ)⁺ · G/(G − 1) over G windows),
//! and Student's t with G − 1 degrees of freedom at 95 %. Samples inside
//! a window are not independent (a step error is smooth in time), windows
//! nearly are once each restarts from the run's own state.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, StudentsT};

use models::Params;

use super::solve::{sorted_desc, Solution};
use super::symmetry::{self, Symmetry};
use crate::mutant::Param;

/// How the 95 % intervals were made, stated in the output.
pub const INTERVAL_BASIS: &str = "Gauss-Newton covariance with the residual's spread, windows as independent units (cluster sandwich, Student's t with windows - 1 degrees of freedom)";

/// A parameter's estimate, with the parameters the unseen directions are
/// fixed by held at the scenario's values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    pub param: Param,
    /// The estimate in the parameter's units.
    pub value: f64,
    /// The estimate over the scenario's value.
    pub factor: f64,
    /// The 95 % interval of the factor; `None` with a single window.
    pub interval: Option<[f64; 2]>,
}

/// One direction the data see: a product of powers of the free parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Combination {
    /// `m_h^0.707·m_t^-0.707`: the product whose factor is estimated.
    pub name: String,
    pub weights: Vec<(Param, f64)>,
    pub factor: f64,
    pub interval: Option<[f64; 2]>,
    /// The singular value of the scaled Jacobian behind it.
    pub singular_value: f64,
}

/// One direction the data cannot see.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unseen {
    pub name: String,
    pub weights: Vec<(Param, f64)>,
    /// Whether the direction is one the equations say no run sees
    /// ([`crate::fit::symmetry::symmetries`]); one that is not is a finding
    /// of this run.
    pub derived: bool,
}

/// The 95 % covariance of the log-factors over the seen directions of
/// `solution`, and the t quantile; `None` with fewer than two windows.
pub(crate) fn covariance(solution: &Solution) -> Option<(DMatrix<f64>, f64)> {
    let j = &solution.jacobian;
    let n = j.ncols();
    let (sigma, directions) = singular(j);
    let mut pinv = DMatrix::zeros(n, n);
    for k in 0..solution.seen {
        pinv += &directions[k] * directions[k].transpose() / sigma[k].powi(2);
    }
    let windows = &solution.residual.windows;
    let g = windows.len();
    if g < 2 {
        return None;
    }
    let mut meat = DMatrix::zeros(n, n);
    let mut row = 0;
    for r in windows {
        let block = j.rows(row, r.len());
        let grad = block.transpose() * DVector::from_column_slice(r);
        meat += &grad * grad.transpose();
        row += r.len();
    }
    let t = StudentsT::new(0.0, 1.0, (g - 1) as f64)
        .expect("degrees of freedom ≥ 1")
        .inverse_cdf(0.975);
    Some((&pinv * meat * &pinv * (g as f64 / (g as f64 - 1.0)), t))
}

/// The singular values of `j`, largest first, and their right singular
/// vectors.
fn singular(j: &DMatrix<f64>) -> (Vec<f64>, Vec<DVector<f64>>) {
    let n = j.ncols();
    let svd = j.clone().svd(false, true);
    let v_t = svd.v_t.as_ref().expect("asked for V");
    let order = sorted_desc(&svd.singular_values);
    (
        order.iter().map(|&k| svd.singular_values[k]).collect(),
        order
            .iter()
            .map(|&k| DVector::from_iterator(n, v_t.row(k).iter().copied()))
            .collect(),
    )
}

/// The 95 % interval of e^(w·q) centred on e^centre.
pub(crate) fn interval(
    covariance: &Option<(DMatrix<f64>, f64)>,
    w: &DVector<f64>,
    centre: f64,
) -> Option<[f64; 2]> {
    let (c, t) = covariance.as_ref()?;
    let half = t * (w.transpose() * c * w)[(0, 0)].max(0.0).sqrt();
    Some([(centre - half).exp(), (centre + half).exp()])
}

/// What the data see and cannot see at `solution`, for the parameters
/// `free` at the fitted values `at`.
pub(crate) struct Directions {
    pub combinations: Vec<Combination>,
    pub unseen: Vec<Unseen>,
    pub unseen_singular_values: Vec<f64>,
    /// Indices into `free` of the parameters to hold, one per unseen
    /// direction.
    pub held: Vec<usize>,
    /// q moved along the unseen directions until the held parameters are at
    /// the scenario's values (to first order): where a fit with them held
    /// starts.
    pub gauged: Vec<f64>,
}

/// `symmetries` are the run's derived unseen directions at `at`.
pub(crate) fn directions(
    free: &[Param],
    symmetries: &[Symmetry],
    solution: &Solution,
) -> Directions {
    let (sigma, vectors) = singular(&solution.jacobian);
    let seen = solution.seen;
    let q = DVector::from_vec(solution.q.clone());
    let covariance = covariance(solution);
    let combinations = (0..seen)
        .map(|k| {
            let v = signed(vectors[k].clone());
            let centre = v.dot(&q);
            Combination {
                name: product(free, &v),
                weights: weights(free, &v),
                factor: centre.exp(),
                interval: interval(&covariance, &v, centre),
                singular_value: sigma[k],
            }
        })
        .collect();
    let null: Vec<DVector<f64>> = vectors[seen..].to_vec();
    let held = pick_held(&null);
    // q̃ = T·q with T = I − V0 (V0[H,:])⁻¹ S_H.
    let mut gauged = q.clone();
    if !held.is_empty() {
        let v0 = DMatrix::from_columns(&null);
        let v0_held = DMatrix::from_fn(held.len(), null.len(), |r, c| v0[(held[r], c)]);
        if let Some(inverse) = v0_held.try_inverse() {
            let q_held = DVector::from_iterator(held.len(), held.iter().map(|&h| q[h]));
            gauged -= v0 * (inverse * q_held);
        }
    }
    Directions {
        combinations,
        unseen: name_unseen(free, symmetries, &null),
        unseen_singular_values: sigma[seen..].to_vec(),
        held,
        gauged: gauged.iter().copied().collect(),
    }
}

/// Each parameter's estimate from a fit that sees all of them.
pub(crate) fn estimates(free: &[Param], base: &Params, solution: &Solution) -> Vec<Estimate> {
    let n = free.len();
    let covariance = covariance(solution);
    (0..n)
        .map(|i| {
            let centre = solution.q[i];
            let mut w = DVector::zeros(n);
            w[i] = 1.0;
            Estimate {
                param: free[i],
                value: free[i].value(base) * centre.exp(),
                factor: centre.exp(),
                interval: interval(&covariance, &w, centre),
            }
        })
        .collect()
}

/// One parameter per unseen direction to hold, greedily the one the
/// remaining directions move most: the held block of V0 is then as well
/// conditioned as a greedy choice makes it. Ties go to the first in
/// [`Param::ALL`] order (m_t for the common mass scale).
fn pick_held(null: &[DVector<f64>]) -> Vec<usize> {
    let Some(first) = null.first() else {
        return Vec::new();
    };
    let n = first.len();
    let mut rows: Vec<DVector<f64>> = (0..n)
        .map(|i| DVector::from_iterator(null.len(), null.iter().map(|v| v[i])))
        .collect();
    let mut held = Vec::new();
    for _ in 0..null.len() {
        let best = (0..n)
            .filter(|i| !held.contains(i))
            .fold(None::<usize>, |best, i| match best {
                Some(b) if rows[b].norm() >= rows[i].norm() - 1e-12 => Some(b),
                _ => Some(i),
            })
            .expect("fewer unseen directions than parameters");
        let pivot = rows[best].normalize();
        for row in rows.iter_mut() {
            let along = row.dot(&pivot);
            *row -= &pivot * along;
        }
        held.push(best);
    }
    held.sort_unstable();
    held
}

/// Names the unseen directions: each derived symmetry of the run
/// ([`symmetry::symmetries`]) that lies in their span by its name, the rest of the
/// span by its weights, marked as not derived.
fn name_unseen(free: &[Param], symmetries: &[Symmetry], null: &[DVector<f64>]) -> Vec<Unseen> {
    let mut named = Vec::new();
    // An orthonormal basis of the named directions so far.
    let mut kept: Vec<DVector<f64>> = Vec::new();
    let in_span = |v: &DVector<f64>| {
        let projection: DVector<f64> = null.iter().map(|n| n * n.dot(v)).sum();
        // A symmetry is exact, so it lies in the span up to the Jacobian's
        // own error; a direction a hundredth off is another one.
        (v - projection).norm() < 1e-2
    };
    for symmetry in symmetries {
        let Some(v) = symmetry::restricted(symmetry, free) else {
            continue;
        };
        if named.len() < null.len() && in_span(&v) {
            if let Some(w) = orthogonal(&v, &kept) {
                kept.push(w);
                named.push(Unseen {
                    name: symmetry.name.to_string(),
                    weights: weights(free, &signed(v)),
                    derived: true,
                });
            }
        }
    }
    for v in null {
        if kept.len() == null.len() {
            break;
        }
        if let Some(w) = orthogonal(v, &kept) {
            kept.push(w.clone());
            let w = signed(w);
            named.push(Unseen {
                name: product(free, &w),
                weights: weights(free, &w),
                derived: false,
            });
        }
    }
    named
}

/// The unit part of `v` orthogonal to the orthonormal `kept`, if any is
/// left.
fn orthogonal(v: &DVector<f64>, kept: &[DVector<f64>]) -> Option<DVector<f64>> {
    let mut w = v.clone();
    for k in kept {
        w -= k * w.dot(k);
    }
    (w.norm() > 1e-6).then(|| w.normalize())
}

/// `v` with its largest entry positive.
fn signed(v: DVector<f64>) -> DVector<f64> {
    let largest = v
        .iter()
        .fold(0.0f64, |m, x| if x.abs() > m.abs() { *x } else { m });
    if largest < 0.0 {
        -v
    } else {
        v
    }
}

/// The weights, those below a thousandth of the largest dropped.
fn weights(free: &[Param], v: &DVector<f64>) -> Vec<(Param, f64)> {
    let largest = v.amax();
    free.iter()
        .zip(v.iter())
        .filter(|(_, w)| w.abs() > 1e-3 * largest)
        .map(|(p, w)| (*p, (w * 1e3).round() / 1e3))
        .collect()
}

/// `m_h^0.707·m_t^-0.707`.
fn product(free: &[Param], v: &DVector<f64>) -> String {
    weights(free, v)
        .iter()
        .map(|(p, w)| format!("{}^{w}", p.name()))
        .collect::<Vec<_>>()
        .join("·")
}
