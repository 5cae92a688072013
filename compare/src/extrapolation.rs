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

use models::{Engine, Sample, Scenario, Trajectory};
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

/// Largest |ΔJ_LT|, |ΔJ_RW|, |Δθ| between two sample sequences taken at the
/// same times.
fn distance(a: &[Sample], b: &[Sample]) -> f64 {
    let mut d = Differences::default();
    for (x, y) in a.iter().zip(b) {
        d.push(x, y);
    }
    d.momentum_heading()
}

/// Samples of `fine` extrapolated with `coarse` (step twice as long) at
/// order p: q* = q_f + (q_f − q_c)/(2^p − 1), for J_LT, J_RW and θ (the
/// other fields are `fine`'s).
fn extrapolate(coarse: &[Sample], fine: &[Sample], order: u32) -> Vec<Sample> {
    let k = 1.0 / (2f64.powi(order as i32) - 1.0);
    coarse
        .iter()
        .zip(fine)
        .map(|(c, f)| {
            let mut s = *f;
            s.momenta.j_lt += k * (f.momenta.j_lt - c.momenta.j_lt);
            s.momenta.j_rw += k * (f.momenta.j_rw - c.momenta.j_rw);
            s.state.theta += k * (f.state.theta - c.state.theta);
            s
        })
        .collect()
}

/// The scenario at step `dt`, sampled as before.
fn at(scenario: &Scenario, dt: f64) -> Result<Scenario, CompareError> {
    let s = Scenario {
        dt,
        ..scenario.clone()
    };
    s.validate()?;
    Ok(s)
}

/// Runs `engine` at dt/2 and dt/4 beside its run `base` at the scenario's
/// dt, and extrapolates at `order`. An engine run that fails is an error
/// of the engine, reported as such.
pub fn model_error(
    engine: &dyn Engine,
    scenario: &Scenario,
    base: &Trajectory,
    reference: &Trajectory,
    order: u32,
) -> Result<Result<ModelError, models::EngineError>, CompareError> {
    let half = at(scenario, scenario.dt / 2.0)?;
    let quarter = at(scenario, scenario.dt / 4.0)?;
    let (h, q) = match (models::run(engine, &half), models::run(engine, &quarter)) {
        (Ok(h), Ok(q)) => (h, q),
        (Err(e), _) | (_, Err(e)) => return Ok(Err(e)),
    };
    let (q1, q2, q4) = (&base.samples, &h.samples, &q.samples);
    let ratio = distance(q1, q2) / distance(q2, q4);
    let expected = 2f64.powi(order as i32);
    let asymptotic = ratio.is_finite() && (ratio / expected - 1.0).abs() <= STEADY_RATIO;
    let star = extrapolate(q1, q2, order);
    let star_fine = extrapolate(q2, q4, order);
    Ok(Ok(ModelError {
        order,
        ratio,
        asymptotic,
        step_error: distance(q1, &reference.samples),
        model_error: asymptotic.then(|| distance(&star, &reference.samples)),
        uncertainty: distance(&star, &star_fine),
    }))
}
