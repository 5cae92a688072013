//! Model error apart from step error: each engine's trajectory extrapolated
//! to dt → 0 from runs at dt, dt/2 and dt/4 (Richardson, with the engine's
//! stated order), compared with the reference.
//!
//! An engine's difference from the reference at a finite dt is its step
//! error plus its model error. The step error falls as dt^p; what remains
//! as dt → 0 is what the engine's model does differently from the paper's
//! reduced equations. With q(h) the engine's samples at step h,
//!
//! ```text
//! q*(h) = q(h/2) + (q(h/2) − q(h)) / (2^p − 1)
//! ```
//!
//! removes the leading dt^p term. The extrapolation is trusted only where
//! the engine is in its asymptotic range: the ratio of successive
//! differences max|q(dt) − q(dt/2)| / max|q(dt/2) − q(dt/4)| must lie within
//! [`STEADY_RATIO`] of 2^p. Then the model error is max |q*(dt) − reference|
//! and its uncertainty max |q*(dt) − q*(dt/2)|, the change of the
//! extrapolation itself when the steps are halved.

use models::{Recorded, Sample, Scenario};
use serde::Serialize;

use crate::difference::Differences;
use crate::error::CompareError;

/// How far (relative) the ratio of successive differences may stray from
/// 2^p for the runs to count as asymptotic: 30 %.
pub const STEADY_RATIO: f64 = 0.3;

/// What the extrapolation found for one engine on one scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModelError {
    /// The order p the extrapolation assumed (the engine's stated order).
    pub order: u32,
    /// max|q(dt) − q(dt/2)| / max|q(dt/2) − q(dt/4)| over J_LT, J_RW, θ.
    pub ratio: f64,
    /// The ratio lies within [`STEADY_RATIO`] of 2^p.
    pub asymptotic: bool,
    /// max |q(dt) − reference| over J_LT, J_RW, θ: the step error plus the
    /// model error.
    pub step_error: f64,
    /// max |q*(dt) − reference|; `None` outside the asymptotic range.
    pub model_error: Option<f64>,
    /// max |q*(dt) − q*(dt/2)|: how much the extrapolation moves when the
    /// steps are halved.
    pub uncertainty: f64,
}

/// A sample of `fine` extrapolated with `coarse` (step twice as long) at
/// order p: q* = q_f + (q_f − q_c)/(2^p − 1), for J_LT, J_RW and θ (the
/// other fields are `fine`'s).
fn extrapolate(coarse: &Sample, fine: &Sample, order: u32) -> Sample {
    let k = 1.0 / (2f64.powi(order as i32) - 1.0);
    let mut s = *fine;
    s.momenta.j_lt += k * (fine.momenta.j_lt - coarse.momenta.j_lt);
    s.momenta.j_rw += k * (fine.momenta.j_rw - coarse.momenta.j_rw);
    s.state.theta += k * (fine.state.theta - coarse.state.theta);
    s
}

/// A scalar measured at dt, dt/2 and dt/4, extrapolated to dt → 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scalar {
    /// The values at dt, dt/2, dt/4.
    pub values: [f64; 3],
    /// (v(dt) − v(dt/2)) / (v(dt/2) − v(dt/4)).
    pub ratio: f64,
    /// The ratio lies within [`STEADY_RATIO`] of 2^p.
    pub asymptotic: bool,
    /// v(dt/2) + (v(dt/2) − v(dt))/(2^p − 1).
    pub extrapolated: f64,
    /// |extrapolated − the same from dt/2 and dt/4|.
    pub uncertainty: f64,
}

impl Scalar {
    pub fn new(values: [f64; 3], order: u32) -> Scalar {
        let [v1, v2, v4] = values;
        let k = 1.0 / (2f64.powi(order as i32) - 1.0);
        let ratio = (v1 - v2) / (v2 - v4);
        let extrapolated = v2 + k * (v2 - v1);
        let finer = v4 + k * (v4 - v2);
        Scalar {
            values,
            ratio,
            asymptotic: steady(ratio, order),
            extrapolated,
            uncertainty: (extrapolated - finer).abs(),
        }
    }
}

fn steady(ratio: f64, order: u32) -> bool {
    ratio.is_finite() && (ratio / 2f64.powi(order as i32) - 1.0).abs() <= STEADY_RATIO
}

/// The trajectory extrapolation of runs at dt, dt/2 and dt/4 of one engine,
/// compared with the reference.
///
/// One pass over the four runs, sampled alike: each distance is the largest
/// |ΔJ_LT|, |ΔJ_RW|, |Δθ| between two of them (or their extrapolations) at
/// common sample times.
pub fn model_error(runs: [&dyn Recorded; 3], reference: &dyn Recorded, order: u32) -> ModelError {
    let [q1, q2, q4] = runs;
    let mut d12 = Differences::default();
    let mut d24 = Differences::default();
    let mut step = Differences::default();
    let mut model = Differences::default();
    let mut moved = Differences::default();
    let rows = q1
        .samples()
        .zip(q2.samples())
        .zip(q4.samples())
        .zip(reference.samples());
    for (((a, b), c), r) in rows {
        d12.push(&a, &b);
        d24.push(&b, &c);
        step.push(&a, &r);
        let star = extrapolate(&a, &b, order);
        model.push(&star, &r);
        moved.push(&star, &extrapolate(&b, &c, order));
    }
    let ratio = d12.momentum_heading() / d24.momentum_heading();
    let asymptotic = steady(ratio, order);
    ModelError {
        order,
        ratio,
        asymptotic,
        step_error: step.momentum_heading(),
        model_error: asymptotic.then(|| model.momentum_heading()),
        uncertainty: moved.momentum_heading(),
    }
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
        let s = Scalar::new([v(h), v(h / 2.0), v(h / 4.0)], 1);
        assert!(s.asymptotic, "{s:?}");
        assert!(
            (s.extrapolated - (3.0 - 2.5 * h * h)).abs() < 1e-12,
            "{s:?}"
        );
        // Model error over uncertainty: (1/2)/(3/8) = 4/3.
        let error = (s.extrapolated - 3.0).abs();
        assert!((error / s.uncertainty - 4.0 / 3.0).abs() < 1e-6, "{s:?}");
        // A value that does not move with h is not in a first-order range.
        assert!(!Scalar::new([1.0, 1.0, 1.0], 1).asymptotic);
    }
}
