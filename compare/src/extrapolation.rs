//! Model error apart from step error: each engine's trajectory extrapolated
//! to dt → 0 from runs at three steps, dt among them (Richardson, with the
//! engine's stated order), compared with the reference.
//!
//! An engine's difference from the reference at a finite dt is its step
//! error plus its model error. The step error falls as dt^p; what remains
//! as dt → 0 is what the engine's model does differently from the paper's
//! reduced equations. With q(h) the engine's samples at step h and H > h,
//!
//! ```text
//! q*(h, H) = q(h) + (q(h) − q(H)) · h^p / (H^p − h^p)
//! ```
//!
//! removes the leading dt^p term (for H = 2h: (q(h) − q(2h)) / (2^p − 1)).
//! The three steps ([`Levels`]) are dt, dt/2 and dt/4 (the halving
//! refinement, six runs' cost on top of the run at dt), or dt and two
//! coarser multiples of it that divide the sample interval (the coarse
//! refinement, under one run's cost). The extrapolation is trusted only
//! where the engine is in its asymptotic range: the ratio of successive
//! differences max|q(h₁) − q(h₂)| / max|q(h₂) − q(h₃)| (coarse to fine)
//! must lie within [`STEADY_RATIO`] of its first-order value
//! (h₁^p − h₂^p) / (h₂^p − h₃^p) (2^p for halving). Then the model error is
//! max |q* − reference|, q* from dt and its neighbour, and its uncertainty
//! max |q* − q*'|, q*' the extrapolation from the other pair.

use models::{Recorded, Sample, Scenario};
use serde::Serialize;

use crate::difference::Differences;
use crate::error::CompareError;

/// How far (relative) the ratio of successive differences may stray from
/// its first-order value for the runs to count as asymptotic: 30 %.
pub const STEADY_RATIO: f64 = 0.3;

/// The three steps a refinement runs, coarse to fine, as multiples of the
/// scenario's dt, which is one of them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Levels {
    pub steps: [f64; 3],
}

impl Levels {
    /// dt, dt/2, dt/4.
    pub const HALVING: Levels = Levels {
        steps: [1.0, 0.5, 0.25],
    };

    /// dt and the two smallest multiples m > 1 of it that divide the
    /// scenario's sample interval (m·dt on its grid: 2·dt and 5·dt for
    /// the built-ins' 1 ms step and 10 ms samples), coarse to fine; `None`
    /// where the sample interval has fewer than two such multiples.
    pub fn coarse(scenario: &Scenario) -> Option<Levels> {
        let per_sample = scenario.steps_per_sample();
        let mut multiples = (2..=per_sample).filter(|m| per_sample.is_multiple_of(*m));
        let first = multiples.next()?;
        let second = multiples.next()?;
        Some(Levels {
            steps: [second as f64, first as f64, 1.0],
        })
    }

    /// Which of the three is dt.
    pub fn at_dt(&self) -> usize {
        if self.steps[0] == 1.0 {
            0
        } else {
            2
        }
    }

    /// The pair of levels the estimate is made from (dt and its
    /// neighbour), and the other pair, each as (coarse, fine) indices.
    fn pairs(&self) -> ((usize, usize), (usize, usize)) {
        if self.at_dt() == 0 {
            ((0, 1), (1, 2))
        } else {
            ((1, 2), (0, 1))
        }
    }

    /// The weight of q(h) − q(H) in q*(h, H) at order p.
    fn weight(&self, (coarse, fine): (usize, usize), order: u32) -> f64 {
        let (big, small) = (
            self.steps[coarse].powi(order as i32),
            self.steps[fine].powi(order as i32),
        );
        small / (big - small)
    }

    /// What the estimate would move by if the steps were halved, per unit
    /// of its difference from the other pair's: 1 for [`Levels::HALVING`],
    /// whose other pair *is* the halved one. Elsewhere from the next term
    /// of the error, D·h^(p+1): the pair (h, H) leaves
    /// r(h, H) = h^(p+1) + (h^(p+1) − H^(p+1))·h^p/(H^p − h^p) of it, the
    /// pairs differ by D·|r_e − r_o|, and halving the estimate's pair moves
    /// it by D·|r_e|·(1 − 2^−(p+1)). (For 5·dt, 2·dt, dt at p = 1: 3/16.)
    fn uncertainty_factor(&self, order: u32) -> f64 {
        if *self == Levels::HALVING {
            return 1.0;
        }
        let p = order as i32;
        let r = |(coarse, fine): (usize, usize)| {
            let (big, small) = (self.steps[coarse], self.steps[fine]);
            small.powi(p + 1)
                + (small.powi(p + 1) - big.powi(p + 1)) * self.weight((coarse, fine), order)
        };
        let (estimate, other) = self.pairs();
        let (r_e, r_o) = (r(estimate), r(other));
        (1.0 - 0.5f64.powi(p + 1)) * r_e.abs() / (r_e - r_o).abs()
    }

    /// The extrapolations q*(h, H) at order p of `values` (coarse to fine)
    /// from the two finest levels and from the two coarsest: the estimate
    /// a fit of every level makes, and the one it is checked against. With
    /// a next error term D·h^(p+1) and halving, the finest pair's estimate
    /// is off by 1/(2^(p+1) − 1) of their difference (1/3 at p = 1).
    pub fn finest_and_coarsest(&self, values: [f64; 3], order: u32) -> (f64, f64) {
        let from = |(c, f): (usize, usize)| {
            values[f] + self.weight((c, f), order) * (values[f] - values[c])
        };
        (from((1, 2)), from((0, 1)))
    }

    /// The ratio of successive differences at order p (2^p for halving).
    pub fn expected_ratio(&self, order: u32) -> f64 {
        let [a, b, c] = self.steps.map(|h| h.powi(order as i32));
        (a - b) / (b - c)
    }

    /// How the levels are named in messages: "dt, dt/2, dt/4" or
    /// "5·dt, 2·dt, dt".
    pub fn names(&self) -> String {
        self.steps
            .iter()
            .map(|&m| {
                if m == 1.0 {
                    "dt".to_string()
                } else if m < 1.0 {
                    format!("dt/{}", (1.0 / m).round())
                } else {
                    format!("{m}·dt")
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The scenario at each level, coarse to fine.
    pub fn scenarios(&self, scenario: &Scenario) -> Result<[Scenario; 3], CompareError> {
        let [a, b, c] = self.steps;
        Ok([
            at(scenario, scenario.dt * a)?,
            at(scenario, scenario.dt * b)?,
            at(scenario, scenario.dt * c)?,
        ])
    }
}

/// What the extrapolation found for one engine on one scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModelError {
    /// The order p the extrapolation assumed (the engine's stated order).
    pub order: u32,
    /// The steps of the three runs, coarse to fine, in units of dt.
    pub steps: [f64; 3],
    /// max|q(h₁) − q(h₂)| / max|q(h₂) − q(h₃)| over J_LT, J_RW, θ, the
    /// steps coarse to fine.
    pub ratio: f64,
    /// The ratio lies within [`STEADY_RATIO`] of its first-order value.
    pub asymptotic: bool,
    /// max |q(dt) − reference| over J_LT, J_RW, θ: the step error plus the
    /// model error.
    pub step_error: f64,
    /// max |q* − reference|, q* from dt and its neighbour; `None` outside
    /// the asymptotic range.
    pub model_error: Option<f64>,
    /// How much the extrapolation moves when the steps are halved: max
    /// |q* − q*'|, q*' from the other pair (for the halving levels, the
    /// halved pair itself; otherwise scaled to a halving by the next term
    /// of the error, `Levels::uncertainty_factor`).
    pub uncertainty: f64,
}

/// A sample of `fine` extrapolated with `coarse`, q* = q_f + w·(q_f − q_c),
/// for J_LT, J_RW and θ (the other fields are `fine`'s).
fn extrapolate(coarse: &Sample, fine: &Sample, weight: f64) -> Sample {
    let mut s = *fine;
    s.momenta.j_lt += weight * (fine.momenta.j_lt - coarse.momenta.j_lt);
    s.momenta.j_rw += weight * (fine.momenta.j_rw - coarse.momenta.j_rw);
    s.state.theta += weight * (fine.state.theta - coarse.state.theta);
    s
}

/// A scalar measured at three steps, extrapolated to dt → 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scalar {
    /// The steps, coarse to fine, in units of dt.
    pub steps: [f64; 3],
    /// The values at those steps.
    pub values: [f64; 3],
    /// (v(h₁) − v(h₂)) / (v(h₂) − v(h₃)).
    pub ratio: f64,
    /// The ratio lies within [`STEADY_RATIO`] of its first-order value.
    pub asymptotic: bool,
    /// The extrapolation from dt and its neighbour.
    pub extrapolated: f64,
    /// |extrapolated − the same from the other pair|, scaled to a halving
    /// of the steps as [`ModelError::uncertainty`] is.
    pub uncertainty: f64,
}

impl Scalar {
    pub fn new(levels: Levels, values: [f64; 3], order: u32) -> Scalar {
        let [v1, v2, v3] = values;
        let ratio = (v1 - v2) / (v2 - v3);
        let (estimate, other) = levels.pairs();
        let from = |(c, f): (usize, usize)| {
            values[f] + levels.weight((c, f), order) * (values[f] - values[c])
        };
        let extrapolated = from(estimate);
        Scalar {
            steps: levels.steps,
            values,
            ratio,
            asymptotic: steady(ratio, levels, order),
            extrapolated,
            uncertainty: (extrapolated - from(other)).abs() * levels.uncertainty_factor(order),
        }
    }

    /// The value at dt.
    pub fn at_dt(&self) -> f64 {
        self.values[Levels { steps: self.steps }.at_dt()]
    }
}

fn steady(ratio: f64, levels: Levels, order: u32) -> bool {
    ratio.is_finite() && (ratio / levels.expected_ratio(order) - 1.0).abs() <= STEADY_RATIO
}

/// The trajectory extrapolation of one engine's runs at the three `levels`
/// (coarse to fine), compared with the reference.
///
/// One pass over the four runs, sampled alike: each distance is the largest
/// |ΔJ_LT|, |ΔJ_RW|, |Δθ| between two of them (or their extrapolations) at
/// common sample times.
pub fn model_error(
    levels: Levels,
    runs: [&dyn Recorded; 3],
    reference: &dyn Recorded,
    order: u32,
) -> ModelError {
    let (estimate, other) = levels.pairs();
    let (w_estimate, w_other) = (levels.weight(estimate, order), levels.weight(other, order));
    let at_dt = levels.at_dt();
    let mut d12 = Differences::default();
    let mut d23 = Differences::default();
    let mut step = Differences::default();
    let mut model = Differences::default();
    let mut moved = Differences::default();
    let rows = runs[0]
        .samples()
        .zip(runs[1].samples())
        .zip(runs[2].samples())
        .zip(reference.samples());
    for (((a, b), c), r) in rows {
        let q = [a, b, c];
        d12.push(&a, &b);
        d23.push(&b, &c);
        step.push(&q[at_dt], &r);
        let star = extrapolate(&q[estimate.0], &q[estimate.1], w_estimate);
        model.push(&star, &r);
        moved.push(&star, &extrapolate(&q[other.0], &q[other.1], w_other));
    }
    let ratio = d12.momentum_heading() / d23.momentum_heading();
    let asymptotic = steady(ratio, levels, order);
    ModelError {
        order,
        steps: levels.steps,
        ratio,
        asymptotic,
        step_error: step.momentum_heading(),
        model_error: asymptotic.then(|| model.momentum_heading()),
        uncertainty: moved.momentum_heading() * levels.uncertainty_factor(order),
    }
}

/// max |q(dt) − q*| over J_LT, J_RW, θ: how far the extrapolation moves
/// the run at dt (its step error, as far as the levels can tell).
pub fn step_correction(levels: Levels, runs: [&dyn Recorded; 3], order: u32) -> f64 {
    let (estimate, _) = levels.pairs();
    let weight = levels.weight(estimate, order);
    let at_dt = levels.at_dt();
    let mut correction = Differences::default();
    let rows = runs[0]
        .samples()
        .zip(runs[1].samples())
        .zip(runs[2].samples());
    for ((a, b), c) in rows {
        let q = [a, b, c];
        let star = extrapolate(&q[estimate.0], &q[estimate.1], weight);
        correction.push(&q[at_dt], &star);
    }
    correction.momentum_heading()
}

/// The scenario at step `dt`, sampled as before.
pub fn at(scenario: &Scenario, dt: f64) -> Result<Scenario, CompareError> {
    let s = Scenario {
        dt,
        ..scenario.clone()
    };
    s.validate()?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_order_scalar_extrapolates_to_its_limit() {
        // v = 3 + 2h + 5h²: the extrapolation keeps −5h²/2.
        let v = |h: f64| 3.0 + 2.0 * h + 5.0 * h * h;
        let h = 1e-2;
        let s = Scalar::new(Levels::HALVING, [v(h), v(h / 2.0), v(h / 4.0)], 1);
        assert!(s.asymptotic, "{s:?}");
        assert!(
            (s.extrapolated - (3.0 - 2.5 * h * h)).abs() < 1e-12,
            "{s:?}"
        );
        // Model error over uncertainty: (1/2)/(3/8) = 4/3.
        let error = (s.extrapolated - 3.0).abs();
        assert!((error / s.uncertainty - 4.0 / 3.0).abs() < 1e-6, "{s:?}");
        // A value that does not move with h is not in a first-order range.
        assert!(!Scalar::new(Levels::HALVING, [1.0, 1.0, 1.0], 1).asymptotic);
    }

    #[test]
    fn coarse_levels_extrapolate_from_dt_and_scale_the_uncertainty_to_a_halving() {
        // v = 3 + 2h + 5h² at 5h, 2h, h: q*(h, 2h) = 2v(h) − v(2h) keeps
        // −10h²; the other pair, q*(2h, 5h), keeps −50h²; halving the
        // estimate's pair would move it by 10h²·3/4.
        let v = |h: f64| 3.0 + 2.0 * h + 5.0 * h * h;
        let h = 1e-3;
        let levels = Levels {
            steps: [5.0, 2.0, 1.0],
        };
        let s = Scalar::new(levels, [v(5.0 * h), v(2.0 * h), v(h)], 1);
        assert!(s.asymptotic, "{s:?}");
        assert_eq!(s.at_dt(), v(h));
        assert!(
            (s.extrapolated - (3.0 - 10.0 * h * h)).abs() < 1e-12,
            "{s:?}"
        );
        assert!((s.uncertainty - 7.5 * h * h).abs() < 1e-12, "{s:?}");
        // The built-ins' grid: 10 steps a sample gives 5·dt, 2·dt, dt.
        let sine = models::builtin("sine").unwrap();
        assert_eq!(Levels::coarse(&sine), Some(levels));
        assert_eq!(levels.names(), "5·dt, 2·dt, dt");
        assert_eq!(Levels::HALVING.names(), "dt, dt/2, dt/4");
        // One step a sample has no coarser step on its grid.
        let every_step = Scenario {
            sample: sine.dt,
            ..sine
        };
        assert_eq!(Levels::coarse(&every_step), None);
    }
}
