//! What a periodic gait does, measured per cycle.
//!
//! The landfish has no dissipation, so a gait from rest keeps gaining
//! momentum: a speed over a fixed duration is a snapshot, and θ at the end
//! is dominated by where in its cycle the run stops. These figures use
//! cycle averages instead:
//!
//! - `j_lt_gain_per_cycle` (kg·m/s per cycle): the least-squares slope of
//!   the cycle-averaged J_LT against the cycle number: how much forward
//!   momentum each beat adds;
//! - `turn_per_cycle` (rad per cycle): the least-squares slope of the
//!   cycle-averaged heading θ against the cycle number: how far the gait
//!   turns the landfish each beat, apart from the in-cycle swing;
//! - `advance` (m): ∫ (ẋ cos θ + ẏ sin θ) dt over the run, the distance the
//!   tail travelled along its own axis, which the no-slip wheel makes the
//!   distance the wheel rolled (signed: backwards is negative).

use models::{Sample, Trajectory};
use serde::{Deserialize, Serialize};

/// A gait's per-cycle figures over one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GaitFigures {
    /// Whole cycles the run covers.
    pub cycles: usize,
    pub j_lt_gain_per_cycle: f64,
    pub turn_per_cycle: f64,
    pub advance: f64,
}

/// The figures of `trajectory` for a gait of period `period` (s) that
/// starts at t = 0; `None` with fewer than two whole cycles, which have no
/// slope.
pub fn per_cycle(trajectory: &Trajectory, period: f64) -> Option<GaitFigures> {
    let samples = &trajectory.samples;
    let end = trajectory.last().state.t;
    // A run of n periods ends on the step nearest n·period: allow for it.
    let cycles = ((end / period) + 1e-6).floor() as usize;
    if cycles < 2 {
        return None;
    }
    let average = |f: fn(&Sample) -> f64| -> Vec<f64> {
        (0..cycles)
            .map(|k| {
                let (from, to) = (k as f64 * period, ((k + 1) as f64 * period).min(end));
                integral(samples, from, to, f) / (to - from)
            })
            .collect()
    };
    Some(GaitFigures {
        cycles,
        j_lt_gain_per_cycle: slope(&average(|s| s.momenta.j_lt)),
        turn_per_cycle: slope(&average(|s| s.state.theta)),
        advance: integral(samples, 0.0, end, |s| s.state.forward_speed()),
    })
}

/// ∫ f dt over [from, to] by the trapezoid rule on the samples, the ends
/// interpolated linearly between the samples around them.
fn integral(samples: &[Sample], from: f64, to: f64, f: fn(&Sample) -> f64) -> f64 {
    let at = |t: f64| -> f64 {
        let i = samples.partition_point(|s| s.state.t < t);
        if i == 0 {
            return f(&samples[0]);
        }
        if i == samples.len() {
            return f(&samples[i - 1]);
        }
        let (a, b) = (&samples[i - 1], &samples[i]);
        let w = (t - a.state.t) / (b.state.t - a.state.t);
        f(a) + w * (f(b) - f(a))
    };
    let inside = samples
        .iter()
        .filter(|s| s.state.t > from && s.state.t < to)
        .map(|s| (s.state.t, f(s)));
    let points = std::iter::once((from, at(from)))
        .chain(inside)
        .chain(std::iter::once((to, at(to))));
    let mut total = 0.0;
    let mut previous: Option<(f64, f64)> = None;
    for (t, v) in points {
        if let Some((t0, v0)) = previous {
            total += 0.5 * (t - t0) * (v + v0);
        }
        previous = Some((t, v));
    }
    total
}

/// Least-squares slope of `y` against its index.
fn slope(y: &[f64]) -> f64 {
    let n = y.len() as f64;
    let mean_x = (n - 1.0) / 2.0;
    let mean_y = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, v) in y.iter().enumerate() {
        let dx = i as f64 - mean_x;
        sxy += dx * (v - mean_y);
        sxx += dx * dx;
    }
    sxy / sxx
}

#[cfg(test)]
mod tests {
    use super::*;
    use models::{Momenta, State};

    /// θ = c·t + A·sin(2πt/T) and J_LT = g·t/T + B·cos(2πt/T), moving
    /// forward at 0.5 m/s along the heading: the figures are c·T, g and
    /// 0.5·duration whatever the swing.
    #[test]
    fn cycle_averages_remove_the_swing() {
        let (period, c, g) = (2.0, 0.03, 0.7);
        let samples: Vec<Sample> = (0..=800)
            .map(|i| {
                let t = f64::from(i) * 0.01;
                let w = std::f64::consts::TAU * t / period;
                let theta = c * t + 0.4 * w.sin();
                Sample {
                    state: State {
                        t,
                        theta,
                        x_dot: 0.5 * theta.cos(),
                        y_dot: 0.5 * theta.sin(),
                        ..State::default()
                    },
                    momenta: Momenta {
                        j_lt: g * t / period + 1.5 * w.cos(),
                        j_rw: 0.0,
                    },
                    lateral_slip: 0.0,
                    kinetic_energy: 0.0,
                    tau: None,
                    hinge_error: 0.0,
                }
            })
            .collect();
        let run = Trajectory {
            engine: "e".into(),
            scenario: "s".into(),
            samples,
            switches: Vec::new(),
        };
        let f = per_cycle(&run, period).unwrap();
        assert_eq!(f.cycles, 4);
        // The trapezoid rule's error on a 200-sample cycle: ~(2π/200)²/12
        // of the swing.
        assert!((f.turn_per_cycle - c * period).abs() < 1e-4, "{f:?}");
        assert!((f.j_lt_gain_per_cycle - g).abs() < 1e-4, "{f:?}");
        assert!((f.advance - 4.0).abs() < 1e-9, "{f:?}");
        assert_eq!(per_cycle(&run, 5.0), None);
    }
}
