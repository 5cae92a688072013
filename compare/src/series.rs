//! Small statistics over a trajectory's samples, used by the claims and the
//! metrics.

use models::{Recorded, Sample, Trajectory};

/// The samples with `from ≤ t ≤ to` (s).
pub fn window(trajectory: &dyn Recorded, from: f64, to: f64) -> impl Iterator<Item = Sample> + '_ {
    trajectory
        .samples()
        .filter(move |s| s.state.t >= from && s.state.t <= to)
}

/// Largest |f| over the samples with `from ≤ t ≤ to`.
pub fn max_abs_in(
    trajectory: &dyn Recorded,
    from: f64,
    to: f64,
    f: impl Fn(&Sample) -> f64,
) -> f64 {
    window(trajectory, from, to)
        .map(|s| f(&s).abs())
        .fold(0.0, f64::max)
}

/// Pearson correlation of two quantities over the whole run.
pub fn correlation(
    trajectory: &Trajectory,
    f: impl Fn(&Sample) -> f64,
    g: impl Fn(&Sample) -> f64,
) -> f64 {
    let n = trajectory.samples.len() as f64;
    let (xs, ys): (Vec<f64>, Vec<f64>) = trajectory.samples.iter().map(|s| (f(s), g(s))).unzip();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let cov: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let vx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let vy: f64 = ys.iter().map(|y| (y - my).powi(2)).sum();
    cov / (vx * vy).sqrt()
}
