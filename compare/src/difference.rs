//! Differences between two runs sampled at the same times: the one
//! definition of how far an engine is from the reference.
//!
//! Absolute differences: J_LT in kg·m/s, J_RW in kg·m²/s, θ and φ in rad,
//! x and y in m. Runs can be compared as whole trajectories or sample by
//! sample as they stream in ([`Differences`]), so that a comparison need
//! not hold both runs.

use models::{Recorded, Sample};
use serde::Serialize;

/// One value per compared quantity.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PerQuantity {
    pub j_lt: f64,
    pub j_rw: f64,
    pub theta: f64,
    pub x: f64,
    pub y: f64,
    pub phi: f64,
}

impl PerQuantity {
    /// |a − b| per quantity.
    pub fn between(a: &Sample, b: &Sample) -> PerQuantity {
        PerQuantity {
            j_lt: (a.momenta.j_lt - b.momenta.j_lt).abs(),
            j_rw: (a.momenta.j_rw - b.momenta.j_rw).abs(),
            theta: (a.state.theta - b.state.theta).abs(),
            x: (a.state.x - b.state.x).abs(),
            y: (a.state.y - b.state.y).abs(),
            phi: (a.state.phi - b.state.phi).abs(),
        }
    }

    fn as_array(&self) -> [f64; 6] {
        [self.j_lt, self.j_rw, self.theta, self.x, self.y, self.phi]
    }

    fn zip(self, other: PerQuantity, f: impl Fn(f64, f64) -> f64) -> PerQuantity {
        let (a, b) = (self.as_array(), other.as_array());
        PerQuantity {
            j_lt: f(a[0], b[0]),
            j_rw: f(a[1], b[1]),
            theta: f(a[2], b[2]),
            x: f(a[3], b[3]),
            y: f(a[4], b[4]),
            phi: f(a[5], b[5]),
        }
    }

    /// The largest of |ΔJ_LT|, |ΔJ_RW| and |Δθ|, the quantities gates and
    /// convergence studies are judged on.
    pub fn momentum_heading(&self) -> f64 {
        self.j_lt.max(self.j_rw).max(self.theta)
    }
}

/// Max, RMS and final difference of two runs, accumulated sample by sample.
#[derive(Debug, Clone, Default)]
pub struct Differences {
    max: PerQuantity,
    sum_sq: PerQuantity,
    last: PerQuantity,
    count: usize,
}

/// What [`Differences`] found over a whole run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub max: PerQuantity,
    pub rms: PerQuantity,
    pub last: PerQuantity,
}

impl Summary {
    /// The larger of `a` and `b`, quantity by quantity.
    pub fn fold_max(a: PerQuantity, b: PerQuantity) -> PerQuantity {
        a.zip(b, f64::max)
    }
}

impl Differences {
    /// Adds one pair of samples taken at the same time.
    ///
    /// # Panics
    /// If the two samples are not at the same time (to 1e-9 s): runs of one
    /// scenario share sample times, and anything else is a caller's bug.
    pub fn push(&mut self, run: &Sample, reference: &Sample) {
        assert!(
            (run.state.t - reference.state.t).abs() <= 1e-9,
            "compared samples must be at the same time: {} s and {} s",
            run.state.t,
            reference.state.t
        );
        let d = PerQuantity::between(run, reference);
        self.max = self.max.zip(d, f64::max);
        self.sum_sq = self.sum_sq.zip(d, |a, b| a + b * b);
        self.last = d;
        self.count += 1;
    }

    /// The largest |ΔJ_LT|, |ΔJ_RW|, |Δθ| so far.
    pub fn momentum_heading(&self) -> f64 {
        self.max.momentum_heading()
    }

    pub fn summary(&self) -> Summary {
        let n = self.count.max(1) as f64;
        Summary {
            max: self.max,
            rms: self.sum_sq.zip(self.sum_sq, |a, _| (a / n).sqrt()),
            last: self.last,
        }
    }

    /// Two whole runs sampled alike.
    ///
    /// # Panics
    /// If they do not have the same sample times.
    pub fn of(run: &dyn Recorded, reference: &dyn Recorded) -> Differences {
        assert_eq!(
            run.len(),
            reference.len(),
            "runs of one scenario share sample times"
        );
        let mut d = Differences::default();
        for (a, b) in run.samples().zip(reference.samples()) {
            d.push(&a, &b);
        }
        d
    }
}

/// Largest |ΔJ_LT|, |ΔJ_RW|, |Δθ| between two runs sampled alike.
pub fn max_momentum_heading_error(run: &dyn Recorded, reference: &dyn Recorded) -> f64 {
    Differences::of(run, reference).momentum_heading()
}

#[cfg(test)]
mod tests {
    use super::*;
    use models::{Momenta, State};

    fn sample(t: f64, j_lt: f64, theta: f64) -> Sample {
        Sample {
            state: State {
                t,
                theta,
                ..State::default()
            },
            momenta: Momenta { j_lt, j_rw: 0.0 },
            lateral_slip: 0.0,
            kinetic_energy: 0.0,
            tau: None,
            hinge_error: 0.0,
        }
    }

    #[test]
    fn max_rms_and_last_are_per_quantity() {
        let mut d = Differences::default();
        d.push(&sample(0.0, 1.0, 0.0), &sample(0.0, 0.0, 0.0));
        d.push(&sample(0.1, -1.0, 0.5), &sample(0.1, 2.0, 0.0));
        let s = d.summary();
        assert_eq!(s.max.j_lt, 3.0);
        assert_eq!(s.max.theta, 0.5);
        assert_eq!(s.last.j_lt, 3.0);
        assert!((s.rms.j_lt - 5.0f64.sqrt()).abs() < 1e-15);
        assert_eq!(d.momentum_heading(), 3.0);
    }

    #[test]
    #[should_panic(expected = "same time")]
    fn samples_at_different_times_are_a_bug() {
        Differences::default().push(&sample(0.0, 0.0, 0.0), &sample(0.01, 0.0, 0.0));
    }
}
