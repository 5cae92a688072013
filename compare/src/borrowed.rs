//! A mutant's refinement borrowed from its unmutated engine: one run of the
//! mutant where a refinement of its own takes seven.
//!
//! A mutant (the engine with one parameter scaled by 1 ± δ) and the engine
//! itself step alike: their step errors differ to first order in the
//! mutant's effect on the motion. So the mutant's runs at the refinement's
//! other two steps are taken to be its run at dt shifted by what the
//! unmutated engine's runs moved there, q_M(h) ≈ q_M(dt) + q_U(h) − q_U(dt),
//! and extrapolated as any runs are ([`crate::extrapolation`]): the
//! mutant's extrapolated trajectory is its run at dt less the unmutated
//! engine's step correction c(t) = q_U(dt) − q_U*. What that leaves out, the
//! change of the step correction with the parameter, is bounded by
//! [`SPREAD`] × ρ × max |c|, ρ being the mutant's relative effect on the
//! motion (its largest change of J_LT, J_RW or θ at dt, over the range the
//! unmutated run sweeps of that quantity); the bound is added to the
//! extrapolation's uncertainty.
//!
//! Only a failure is taken from a borrowed refinement: a mutant that passes
//! is judged again on its own runs ([`crate::comparison::Context::judge_mutant`]),
//! so that no pass rests on borrowed runs. Its shadow windows and outcomes
//! are not judged on borrowed runs (they would need the mutant's own
//! windows); where only they would catch it, its own runs do.

use models::{Recorded, Sample, Switch};

use crate::extrapolation::{self, Levels, ModelError};
use crate::store::Kept;

/// The bound on how much a mutant's step correction differs from the
/// unmutated engine's, per unit of ρ × max |c| (module docs): twice the
/// largest value measured on the calibration set's seeds 0–29
/// (`cargo xtask measure borrowing`, docs/results.md § Borrowed
/// refinement), k = (|Δ model error| + 3 |Δ uncertainty|) / (3 ρ max|c|)
/// between a mutant's own refinement and the borrowed one, over every
/// engine that states an order and mutants of 0.01 %, 0.5 % and 2 %,
/// rounded up. With SPREAD ≥ k a failure on borrowed runs is one on the
/// mutant's own.
pub const SPREAD: f64 = 10.0;

/// An engine's runs at its refinement's three steps, in the levels' order
/// (coarse to fine), kept for a mutant of it to borrow.
#[derive(Debug, Clone)]
pub struct LevelRuns {
    pub levels: Levels,
    /// Whole runs, or runs over windows restarted at the reference's state
    /// where `restarted_windows` says so.
    pub runs: [Kept; 3],
    /// The window (s) the runs were restarted at the reference's state
    /// every, as the refinement's own; `None` where they are whole. A
    /// mutant's run at dt is made the same way.
    pub restarted_windows: Option<f64>,
}

/// How a borrowed refinement was made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Borrowed {
    /// ρ: the mutant's largest change of J_LT, J_RW or θ at dt, over the
    /// range of that quantity in the unmutated run.
    pub relative_effect: f64,
    /// max |q_U(dt) − q_U*| over J_LT, J_RW, θ: the unmutated engine's step
    /// correction.
    pub step_correction: f64,
    /// [`SPREAD`] × ρ × the step correction, added to the uncertainty.
    pub widening: f64,
}

/// A run at dt shifted by the difference of two others, sample by sample:
/// `base + to − from` on every field of the state and the momenta.
struct Shifted<'a> {
    base: &'a dyn Recorded,
    to: &'a dyn Recorded,
    from: &'a dyn Recorded,
}

fn shift(base: Sample, to: &Sample, from: &Sample) -> Sample {
    let mut s = base;
    s.state.x += to.state.x - from.state.x;
    s.state.y += to.state.y - from.state.y;
    s.state.theta += to.state.theta - from.state.theta;
    s.state.phi += to.state.phi - from.state.phi;
    s.state.alpha += to.state.alpha - from.state.alpha;
    s.state.x_dot += to.state.x_dot - from.state.x_dot;
    s.state.y_dot += to.state.y_dot - from.state.y_dot;
    s.state.theta_dot += to.state.theta_dot - from.state.theta_dot;
    s.momenta.j_lt += to.momenta.j_lt - from.momenta.j_lt;
    s.momenta.j_rw += to.momenta.j_rw - from.momenta.j_rw;
    s
}

impl Recorded for Shifted<'_> {
    fn samples(&self) -> Box<dyn Iterator<Item = Sample> + '_> {
        Box::new(
            self.base
                .samples()
                .zip(self.to.samples())
                .zip(self.from.samples())
                .map(|((b, t), f)| shift(b, &t, &f)),
        )
    }

    fn len(&self) -> usize {
        self.base.len()
    }

    fn first(&self) -> Sample {
        shift(self.base.first(), &self.to.first(), &self.from.first())
    }

    fn last(&self) -> Sample {
        shift(self.base.last(), &self.to.last(), &self.from.last())
    }

    fn switches(&self) -> &[Switch] {
        self.base.switches()
    }
}

/// The mutant's model error from its run at dt (`mutant_at_dt`, made like
/// the unmutated run at dt: whole, or over the same restarted windows) and
/// the unmutated engine's runs, *not* widened, with what the widening is
/// made of.
pub fn model_error(
    unmutated: &LevelRuns,
    mutant_at_dt: &dyn Recorded,
    reference: &dyn Recorded,
    order: u32,
) -> (ModelError, Borrowed) {
    let levels = unmutated.levels;
    let u_dt: &dyn Recorded = &unmutated.runs[levels.at_dt()];
    let shifted = unmutated.runs.each_ref().map(|u| Shifted {
        base: mutant_at_dt,
        to: u,
        from: u_dt,
    });
    let runs = shifted.each_ref().map(|s| s as &dyn Recorded);
    let error = extrapolation::model_error(levels, runs, reference, order);
    let step_correction = extrapolation::step_correction(
        levels,
        unmutated.runs.each_ref().map(|u| u as &dyn Recorded),
        order,
    );
    let relative_effect = relative_effect(mutant_at_dt, u_dt);
    (
        error,
        Borrowed {
            relative_effect,
            step_correction,
            widening: SPREAD * relative_effect * step_correction,
        },
    )
}

/// [`model_error`], its uncertainty widened by the bound on what borrowing
/// leaves out.
pub fn widened(
    unmutated: &LevelRuns,
    mutant_at_dt: &dyn Recorded,
    reference: &dyn Recorded,
    order: u32,
) -> (ModelError, Borrowed) {
    let (mut error, borrowed) = model_error(unmutated, mutant_at_dt, reference, order);
    error.uncertainty += borrowed.widening;
    (error, borrowed)
}

/// ρ: max over J_LT, J_RW, θ of max_t |Δq| / (the range of q in `base`).
fn relative_effect(run: &dyn Recorded, base: &dyn Recorded) -> f64 {
    let mut largest = [0.0f64; 3];
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    let of = |s: &Sample| [s.momenta.j_lt, s.momenta.j_rw, s.state.theta];
    for (a, b) in run.samples().zip(base.samples()) {
        let (a, b) = (of(&a), of(&b));
        for q in 0..3 {
            largest[q] = largest[q].max((a[q] - b[q]).abs());
            lo[q] = lo[q].min(b[q]);
            hi[q] = hi[q].max(b[q]);
        }
    }
    (0..3)
        .map(|q| {
            let range = hi[q] - lo[q];
            if range > 0.0 {
                largest[q] / range
            } else if largest[q] > 0.0 {
                // A quantity the unmutated run holds still, that the mutant
                // moves: no relative scale, so nothing is borrowed safely.
                f64::INFINITY
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use models::{Momenta, State, Trajectory};

    fn run(f: impl Fn(f64) -> f64) -> Kept {
        let samples = (0..=100)
            .map(|i| {
                let t = i as f64 * 0.01;
                Sample {
                    state: State {
                        t,
                        theta: f(t),
                        ..State::default()
                    },
                    momenta: Momenta {
                        j_lt: f(t),
                        j_rw: 0.0,
                    },
                    lateral_slip: 0.0,
                    kinetic_energy: 0.0,
                    tau: None,
                    hinge_error: 0.0,
                }
            })
            .collect();
        Kept::Memory(Trajectory {
            engine: "test".to_string(),
            scenario: "test".to_string(),
            samples,
            switches: Vec::new(),
        })
    }

    #[test]
    fn a_mutant_that_steps_like_its_engine_gets_its_own_extrapolation() {
        // q(h) = model + step·h: the unmutated engine's model is sin t, the
        // mutant's 1.01 sin t, and both have the same step error 0.3·t·h.
        // Borrowing then extrapolates the mutant exactly.
        let h = 1e-3;
        let u = |k: f64| run(move |t| t.sin() + 0.3 * t * h * k);
        let unmutated = LevelRuns {
            levels: Levels::HALVING,
            runs: [u(1.0), u(0.5), u(0.25)],
            restarted_windows: None,
        };
        let mutant = run(|t| 1.01 * t.sin() + 0.3 * t * h);
        let reference = run(f64::sin);
        let (e, b) = model_error(&unmutated, &mutant, &reference, 1);
        let own = 0.01 * 1f64.sin();
        assert!((e.model_error.unwrap() - own).abs() < 1e-12, "{e:?}");
        // ρ: 0.01·sin 1 over the range sin 1 + 0.3·h; c: 0.3·h at t = 1.
        assert!((b.relative_effect - own / (1f64.sin() + 0.3 * h)).abs() < 1e-9);
        assert!((b.step_correction - 0.3 * h).abs() < 1e-12, "{b:?}");
        assert_eq!(b.widening, SPREAD * b.relative_effect * b.step_correction);
        let (w, _) = widened(&unmutated, &mutant, &reference, 1);
        assert_eq!(w.uncertainty, e.uncertainty + b.widening);
    }

    #[test]
    fn a_mutant_that_moves_what_its_engine_holds_still_borrows_nothing_safely() {
        let still = run(|_| 0.0);
        let moved = run(|t| 1e-6 * t);
        assert_eq!(relative_effect(&moved, &still), f64::INFINITY);
        assert_eq!(relative_effect(&still, &still), 0.0);
    }
}
