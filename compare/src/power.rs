//! Detection power: the smallest relative error of each parameter that
//! makes some gate fail, per engine and scenario — how wrong a landfish has
//! to be before the comparison says so.
//!
//! The unmutated engine is judged first: where it does not agree with the
//! reference (it fails, or nothing that could fail was judged), no
//! threshold means anything, and the result says so
//! ([`Power::undefined`]).
//!
//! For each parameter and sign the engine's mutant ([`crate::mutant`]) is
//! judged first at the smallest error searched, [`SMALLEST`]: most
//! parameters of most scenarios fail there already, and one evaluation
//! settles them; a threshold at [`SMALLEST`] then says only that nothing
//! was seen to pass below it. Otherwise it is judged at a probe error of
//! [`PROBE`], and the statistics of the binding checks, smooth in the
//! factor, predict the threshold: with m(δ) the largest value/limit ratio
//! of the binding checks judged, its excess over m at [`SMALLEST`] (the
//! engine's own error plus the mutant's at the floor) is taken to grow as
//! (δ − [`SMALLEST`])^q, and the prediction is where m reaches 1: q through
//! the two errors that bracket the crossing once one has failed, through
//! the two largest passes before that (kept above 0.3), 1 where the points
//! for it are missing. It is tried 10 % towards the bracket's far side
//! (with no failure yet, at least 10 % above the last pass; where the
//! prediction falls outside the bracket, the bracket's geometric middle
//! is), and the search goes on until the bracket is within [`BRACKET`]
//! (at most [`ROUNDS`] evaluations after the probe), within [`SMALLEST`,
//! `LARGEST`]. A search that ends wider than that is one where the
//! prediction failed; each records whether it ended bracketed, and the
//! report counts them.
//! The threshold reported is the smallest relative error seen to fail (an
//! upper bound on the true threshold) beside the largest seen to pass below
//! it.
//!
//! Where a failure would end the search (at the floor, or within the
//! bracket of the last pass), the evaluation judges the mutant's run at dt
//! first: if a binding check fails there already (the final heading; the
//! accuracy checks where the engine is held to them), the mutant is
//! caught, and its runs at dt/2 and dt/4 — six times the cost of the first
//! — are not made. Every other evaluation judges all checks, since its
//! m(δ) predicts the next error to try: the search takes the same path as
//! with every check judged every time, and finds the same thresholds.
//!
//! A parameter the scenario has no sensitivity to (the reference does not
//! move when it is scaled by 1.5) is undetectable, and said so. With a
//! locked head I_t and I_h act only through I_t + I_h: each is detectable,
//! but the two are not separable, which is checked on the reference and
//! said too.

use models::{Accuracy, Engine, Scenario};
use rayon::prelude::*;
use serde::Serialize;

use crate::comparison::{Context, EngineOutcome, EngineUnderTest, Settings};
use crate::difference::max_momentum_heading_error;
use crate::error::CompareError;
use crate::gates::{GateResult, Quantity};
use crate::mutant::{Mutant, Param};
use crate::reference;
use crate::store::{self, Kept, Storage};
use crate::verdict::Verdict;

/// The relative error tried after [`SMALLEST`] passes.
pub const PROBE: f64 = 0.02;
/// The range searched.
pub const SMALLEST: f64 = 1e-4;
pub const LARGEST: f64 = 0.5;
/// Evaluations per parameter and sign after the probe.
pub const ROUNDS: usize = 4;
/// A search ends where its smallest failure is within this factor of a
/// pass below it.
pub const BRACKET: f64 = 1.25;
/// The reference moves by less than this (max |ΔJ|, |Δθ|) when a parameter
/// is scaled by 1.5: the scenario has no sensitivity to it. DOP853 runs at
/// 1e-12; this is ten times that.
const NO_SENSITIVITY: f64 = 1e-11;

/// What one sign's search found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Search {
    /// The smallest relative error seen to fail a gate.
    pub fails_at: Option<f64>,
    /// The largest relative error below it seen to pass every gate.
    pub passes_at: Option<f64>,
    /// The gate that failed at `fails_at` with the largest value/limit: of
    /// the gates judged at dt alone where one of them failed, else of all.
    pub gate: Option<Quantity>,
    /// Mutant evaluations made.
    pub evaluations: usize,
    /// Of them, the failures caught on the unmutated engine's refinement
    /// ([`crate::borrowed`]), at one run of the mutant.
    pub borrowed: usize,
    /// The search ended with `fails_at` within [`BRACKET`] of `passes_at`:
    /// false where it ended at the floor, found no failure, or used every
    /// evaluation with a wider bracket (the threshold's prediction failed).
    pub bracketed: bool,
}

/// One parameter's detection power on one engine and scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamPower {
    pub param: &'static str,
    /// The worse of the two signs' `fails_at`; `None` where undetectable or
    /// where no error up to [`LARGEST`] failed.
    pub threshold: Option<f64>,
    /// The scenario has no sensitivity to the parameter.
    pub undetectable: bool,
    /// Scaled up (1 + δ) and down (1 − δ).
    pub up: Option<Search>,
    pub down: Option<Search>,
    /// A parameter whose effect on this scenario cannot be told from this
    /// one's (i_t and i_h with a locked head).
    pub not_separable_from: Option<&'static str>,
}

/// One engine's detection power on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Power {
    pub scenario: String,
    pub engine: String,
    /// Why no threshold means anything here, where none does: the engine
    /// fails (or cannot be judged) unmutated, so a mutant failing says
    /// nothing of its parameter. `params` is then empty.
    pub undefined: Option<String>,
    pub params: Vec<ParamPower>,
}

/// The engine built by `build`, judged with `accuracy`, against `context`;
/// `done` is called as each parameter's search ends (for progress).
pub fn power(
    context: &Context,
    build: &(dyn Fn() -> Box<dyn Engine> + Sync),
    accuracy: &Accuracy,
    settings: &Settings,
    done: &(dyn Fn() + Sync),
) -> Result<Power, CompareError> {
    let scenario = &context.scenario;
    let engine = build().name().to_string();
    // The unmutated engine first: a threshold is the smallest error that
    // turns its verdict, which means nothing where it does not agree.
    let unmutated = context.judge(
        &EngineUnderTest {
            engine: build(),
            accuracy: *accuracy,
        },
        settings,
    )?;
    let undefined = match unmutated.verdict() {
        Verdict::Agrees => None,
        Verdict::Disagrees => Some(format!("{engine} fails unmutated on {}", scenario.name)),
        Verdict::Inconclusive => Some(format!(
            "{engine} cannot be judged unmutated on {}: no check that could fail was made",
            scenario.name
        )),
        Verdict::RunFailed => Some(format!(
            "{engine}'s unmutated run of {} failed: {}",
            scenario.name,
            unmutated.failure.as_deref().unwrap_or("")
        )),
    };
    if undefined.is_some() {
        for _ in Param::ALL {
            done();
        }
        return Ok(Power {
            scenario: scenario.name.clone(),
            engine,
            undefined,
            params: Vec::new(),
        });
    }
    let params = Param::ALL
        .par_iter()
        .map(|&param| {
            if !sensitive(scenario, &context.reference, param)? {
                done();
                return Ok(ParamPower {
                    param: param.name(),
                    threshold: None,
                    undetectable: true,
                    up: None,
                    down: None,
                    not_separable_from: None,
                });
            }
            let (up, down) = rayon::join(
                || search(context, &unmutated, build, accuracy, settings, param, 1.0),
                || search(context, &unmutated, build, accuracy, settings, param, -1.0),
            );
            let (up, down) = (up?, down?);
            done();
            let threshold = match (up.fails_at, down.fails_at) {
                (Some(a), Some(b)) => Some(a.max(b)),
                _ => None,
            };
            Ok(ParamPower {
                param: param.name(),
                threshold,
                undetectable: false,
                up: Some(up),
                down: Some(down),
                not_separable_from: not_separable(scenario, &context.reference, param)?,
            })
        })
        .collect::<Result<Vec<_>, CompareError>>()?;
    Ok(Power {
        scenario: scenario.name.clone(),
        engine,
        undefined: None,
        params,
    })
}

/// The largest value/limit of the gates that can fail, and the gate.
fn margin(outcome: &EngineOutcome) -> (f64, Option<Quantity>) {
    if outcome.failure.is_some() {
        // A mutant whose run diverges at dt and at a quarter of it (the
        // comparison judges it at dt/4 where it runs there) is caught.
        return (f64::INFINITY, None);
    }
    gate_margin(&outcome.gates)
}

/// The largest value/limit of the binding checks judged, and the check:
/// above 1 where one of them fails.
fn gate_margin(gates: &[GateResult]) -> (f64, Option<Quantity>) {
    gates
        .iter()
        .filter(|g| g.binding() && g.judged())
        .map(|g| {
            let m = if g.exceeded() {
                g.ratio().max(1.0 + f64::EPSILON)
            } else {
                g.ratio().min(1.0)
            };
            (
                if m.is_nan() { f64::INFINITY } else { m },
                Some(g.quantity()),
            )
        })
        .fold((0.0, None), |best, m| if m.0 > best.0 { m } else { best })
}

fn search(
    context: &Context,
    unmutated: &EngineOutcome,
    build: &(dyn Fn() -> Box<dyn Engine> + Sync),
    accuracy: &Accuracy,
    settings: &Settings,
    param: Param,
    sign: f64,
) -> Result<Search, CompareError> {
    let borrowed = std::sync::atomic::AtomicUsize::new(0);
    let judge =
        |delta: f64, ends_if_fails: bool| -> Result<(f64, Option<Quantity>), CompareError> {
            let mutant = EngineUnderTest {
                engine: Box::new(Mutant::new(
                    build(),
                    vec![(param, 1.0 + sign * delta)],
                    None,
                )),
                accuracy: *accuracy,
            };
            // Where a failure ends the search, a gate failing at dt alone
            // settles it, and the refinement runs are made only where every
            // such gate passes. Elsewhere the full m(δ) is needed: it predicts
            // the next error to try.
            let settled = |gates: &[GateResult]| ends_if_fails && gate_margin(gates).0 > 1.0;
            // Where only whether it fails matters, the mutant is judged on
            // the unmutated engine's refinement first: a failure there is
            // caught at one run, a pass is judged again on its own runs.
            let outcome = if ends_if_fails {
                context.judge_mutant(&mutant, unmutated, settings, &settled)?
            } else {
                context.judge_unless(&mutant, settings, &settled)?
            };
            if outcome
                .refinement
                .as_ref()
                .is_some_and(|r| r.borrowed.is_some())
            {
                borrowed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(margin(&outcome))
        };
    let mut found = bisect(judge)?;
    found.borrowed = borrowed.into_inner();
    Ok(found)
}

/// The search of one parameter and sign, `judge(δ, ends_if_fails)` giving
/// m(δ) and the gate; `ends_if_fails` says that a failure at δ ends the
/// search, so that only whether δ fails matters there, not m.
fn bisect(
    mut judge: impl FnMut(f64, bool) -> Result<(f64, Option<Quantity>), CompareError>,
) -> Result<Search, CompareError> {
    let mut found = Search {
        fails_at: None,
        passes_at: None,
        gate: None,
        evaluations: 0,
        borrowed: 0,
        bracketed: false,
    };
    let mut seen = Seen::default();
    let mut delta = SMALLEST;
    for _ in 0..=ROUNDS + 1 {
        let ends_if_fails = found.evaluations == ROUNDS + 1
            || found
                .passes_at
                .map_or(delta <= SMALLEST, |p| delta <= BRACKET * p);
        let (m, gate) = judge(delta, ends_if_fails)?;
        found.evaluations += 1;
        if seen.add(delta, m) {
            found.gate = gate;
        }
        found.passes_at = seen.pass.map(|(p, _)| p);
        found.fails_at = seen.fail.map(|(f, _)| f);
        found.bracketed = matches!(
            (found.passes_at, found.fails_at),
            (Some(p), Some(f)) if f <= BRACKET * p
        );
        let ended = match (found.passes_at, found.fails_at) {
            (Some(_), Some(_)) => found.bracketed,
            (None, Some(f)) => f <= SMALLEST,
            (_, None) => delta >= LARGEST,
        };
        if ended {
            break;
        }
        delta = if found.evaluations == 1 {
            PROBE
        } else {
            seen.next_delta()
        };
    }
    Ok(found)
}

/// The statistic m at the floor, at the largest error seen to pass and at
/// the smallest seen to fail: the search's bracket, and what the next
/// error is predicted from.
#[derive(Debug, Default)]
struct Seen {
    /// m at [`SMALLEST`]: the engine's own error plus the mutant's at the
    /// floor. The search goes on only where it passes there.
    floor: Option<f64>,
    /// (δ, m) of the largest pass, and of the pass before it.
    pass: Option<(f64, f64)>,
    previous_pass: Option<(f64, f64)>,
    /// (δ, m) of the smallest failure.
    fail: Option<(f64, f64)>,
}

impl Seen {
    /// Records m(δ), failing above 1; true where δ is the smallest failure
    /// so far, whose gate the search reports.
    fn add(&mut self, delta: f64, m: f64) -> bool {
        if self.floor.is_none() {
            self.floor = Some(m);
        }
        if m > 1.0 {
            let smallest = self.fail.is_none_or(|(f, _)| delta < f);
            if smallest {
                self.fail = Some((delta, m));
            }
            smallest
        } else {
            if self.pass.is_none_or(|(p, _)| delta > p) {
                self.previous_pass = self.pass;
                self.pass = Some((delta, m));
            }
            false
        }
    }

    /// The mutant's share of m at (δ, m) beyond the floor's: (δ − SMALLEST,
    /// m − m(SMALLEST)), both measured from the floor.
    fn excess(&self, (delta, m): (f64, f64)) -> Option<(f64, f64)> {
        let g = m - self.floor?;
        (g > 0.0 && g.is_finite() && delta > SMALLEST).then_some((delta - SMALLEST, g))
    }

    /// The power q of g ∝ (δ − SMALLEST)^q through two points of the
    /// excess, where both have one.
    fn power_through(&self, a: (f64, f64), b: (f64, f64)) -> Option<f64> {
        let ((da, ga), (db, gb)) = (self.excess(a)?, self.excess(b)?);
        let q = (gb / ga).ln() / (db / da).ln();
        (q.is_finite() && q > 0.0).then_some(q)
    }

    /// The next error to judge: where the excess over the floor, g(δ) =
    /// m(δ) − m(SMALLEST) ∝ (δ − SMALLEST)^q, reaches 1 − m(SMALLEST) (a
    /// secant through the floor where q = 1).
    ///
    /// Once a failure is seen, q is taken through the bracket's two ends
    /// (1 where its lower end is the floor or either end has no finite
    /// excess), and the prediction, or the bracket's geometric middle
    /// where it falls outside the bracket, is tried 10 % towards the end
    /// farther from it on a log scale: where the prediction is right and
    /// lies within 1.25 / 1.1 of the near end, that closes the bracket.
    /// Before a failure, q is taken through the two largest passes (kept
    /// above 0.3, else 1), and the error tried is 10 % above the
    /// prediction, at least 10 % above the last pass (four times it where
    /// the pass has no excess) and at most [`LARGEST`].
    ///
    /// The excess, not m itself: the engine's own error at δ = 0 (MuJoCo's
    /// soft wheel, a step error) is an offset that a statistic ∝ δ misses,
    /// and the search then crept down from above to its end with the
    /// floor's pass as its only one below. Measured from the floor, not
    /// from δ = 0: near the floor m(SMALLEST) holds much of the mutant's
    /// own effect, and from δ = 0 the prediction fell below the floor.
    /// Through two points, not proportionally: rapier's heading-k10
    /// statistic grows far faster than δ, and the exponent follows it.
    fn next_delta(&self) -> f64 {
        let floor = self.floor.unwrap_or(0.0);
        let needed = 1.0 - floor;
        let reach = |(x, g): (f64, f64), q: f64| SMALLEST + x * (needed / g).powf(1.0 / q);
        match (self.pass, self.fail) {
            (Some((p, _)), Some(fail)) => {
                let (f, _) = fail;
                let q = self
                    .pass
                    .and_then(|pass| self.power_through(pass, fail))
                    .unwrap_or(1.0);
                let predicted = self
                    .excess(fail)
                    .map(|g| reach(g, q))
                    .filter(|&d| d > p && d < f)
                    .unwrap_or_else(|| (p * f).sqrt());
                // Towards the side whose end is farther on a log scale.
                let nudged = if f / predicted < predicted / p {
                    predicted / 1.1
                } else {
                    predicted * 1.1
                };
                if nudged > p && nudged < f {
                    nudged
                } else {
                    predicted
                }
            }
            (Some(pass), None) => {
                let (p, _) = pass;
                // An exponent below 0.3 from two passes is noise, and its
                // extrapolation would jump to the largest error at once.
                let q = self
                    .previous_pass
                    .and_then(|before| self.power_through(before, pass))
                    .filter(|&q| q > 0.3)
                    .unwrap_or(1.0);
                let predicted = self.excess(pass).map_or(4.0 * p, |g| reach(g, q));
                (predicted * 1.1).max(1.1 * p).min(LARGEST)
            }
            // The floor failed: the search has ended.
            (None, Some((f, _))) => (f / 2.0).max(SMALLEST),
            (None, None) => SMALLEST,
        }
    }
}

/// How far the reference with `changes` made moves from `base`, the
/// reference itself (max |ΔJ|, |Δθ|).
fn moved_by(
    scenario: &Scenario,
    base: &Kept,
    changes: &[(Param, f64)],
) -> Result<f64, CompareError> {
    let mutant = Mutant::new(Box::new(reference::engine()), changes.to_vec(), None);
    let moved = store::record(&mutant, scenario, Storage::Auto)?.map_err(|source| {
        CompareError::Reference {
            scenario: scenario.name.clone(),
            source,
        }
    })?;
    let distance = max_momentum_heading_error(&moved, base);
    moved.check()?;
    base.check()?;
    Ok(distance)
}

/// Whether the reference moves when `param` is scaled by 1.5.
/// Whether the reference moves when `param` is scaled by 1.5: the scenario
/// depends on it.
pub(crate) fn sensitive(
    scenario: &Scenario,
    base: &Kept,
    param: Param,
) -> Result<bool, CompareError> {
    Ok(moved_by(scenario, base, &[(param, 1.5)])? > NO_SENSITIVITY)
}

/// For i_t and i_h: whether raising this one and lowering the other by the
/// same inertia leaves the reference where it is (their sum is all that
/// acts), naming the other.
fn not_separable(
    scenario: &Scenario,
    base: &Kept,
    param: Param,
) -> Result<Option<&'static str>, CompareError> {
    let (other, p) = match param {
        Param::IT => (Param::IH, &scenario.params),
        Param::IH => (Param::IT, &scenario.params),
        _ => return Ok(None),
    };
    let (this_value, other_value) = match param {
        Param::IT => (p.i_t, p.i_h),
        _ => (p.i_h, p.i_t),
    };
    let shift = 0.1 * this_value.min(other_value);
    let traded = moved_by(
        scenario,
        base,
        &[
            (param, 1.0 + shift / this_value),
            (other, 1.0 - shift / other_value),
        ],
    )?;
    Ok((traded <= NO_SENSITIVITY).then(|| other.name()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search on a gate statistic m(δ) = offset + slope·δ, whose
    /// threshold is known exactly.
    fn on_line(offset: f64, slope: f64) -> (Search, f64) {
        let threshold = (1.0 - offset) / slope;
        let found = bisect(|d, _| Ok((offset + slope * d, None))).unwrap();
        (found, threshold)
    }

    #[test]
    fn a_proportional_statistic_is_bracketed_within_a_quarter() {
        for threshold in [3e-4, 2e-3, 1.4e-2, 0.07, 0.3] {
            let (found, exact) = on_line(0.0, 1.0 / threshold);
            let (p, f) = (found.passes_at.unwrap(), found.fails_at.unwrap());
            assert!(p < exact && exact < f, "{threshold}: {found:?}");
            assert!(found.bracketed, "{threshold}: {found:?}");
            assert!(found.evaluations <= ROUNDS + 2, "{found:?}");
        }
    }

    #[test]
    fn an_offset_statistic_is_bracketed_on_the_right_side() {
        // The engine's own error at δ = 0 up to 90 % of a limit: whatever
        // the bracket's width, the failure is above the threshold and the
        // pass below it, so the reported threshold is an upper bound.
        for offset in [0.3, 0.9] {
            for threshold in [3e-4, 2e-3, 1.4e-2, 0.07, 0.3] {
                let (found, exact) = on_line(offset, (1.0 - offset) / threshold);
                assert!(
                    found.passes_at.unwrap() < exact,
                    "{offset} {threshold}: {found:?}"
                );
                assert!(found.fails_at.is_none_or(|f| f > exact), "{found:?}");
            }
        }
    }

    /// m(δ) = offset + (1 − offset)·(δ/threshold)^q.
    fn on_power_law(offset: f64, q: f64, threshold: f64) -> Search {
        bisect(|d, _| Ok((offset + (1.0 - offset) * (d / threshold).powf(q), None))).unwrap()
    }

    #[test]
    fn an_offset_or_curved_statistic_is_bracketed_within_a_quarter() {
        // The engine's own error at δ = 0 (offset) and statistics growing
        // slower or faster than δ: the excess over the floor's value
        // predicts the threshold within the six evaluations, from just
        // above the floor to just below the largest error.
        let mut wide = Vec::new();
        for offset in [0.0, 0.3, 0.6, 0.9] {
            for q in [0.5, 1.0, 2.0, 3.0] {
                for threshold in [
                    1.2e-4, 2e-4, 3e-4, 1e-3, 2e-3, 5e-3, 1.4e-2, 0.03, 0.07, 0.15, 0.3,
                ] {
                    let found = on_power_law(offset, q, threshold);
                    let (p, f) = (found.passes_at.unwrap(), found.fails_at.unwrap());
                    assert!(p < threshold && threshold <= f, "{found:?}");
                    if !found.bracketed {
                        wide.push((offset, q, threshold, found));
                    }
                }
            }
        }
        assert!(wide.is_empty(), "{wide:#?}");
    }

    #[test]
    fn an_evaluation_is_told_a_failure_ends_the_search_exactly_where_it_would() {
        let statistics = [3e-4, 2e-3, 1.4e-2, 0.07, 0.3]
            .into_iter()
            .flat_map(|threshold| {
                [(0.0, 1.0), (0.6, 1.0), (0.3, 2.0), (0.9, 0.5)]
                    .map(|(offset, q)| (offset, q, threshold))
            });
        for (offset, q, threshold) in statistics {
            let line = |d: f64| offset + (1.0 - offset) * (d / threshold).powf(q);
            let mut told = Vec::new();
            bisect(|d, ends| {
                told.push(ends);
                Ok((line(d), None))
            })
            .unwrap();
            // The same search, failing at evaluation k instead: it ends
            // there exactly where evaluation k was told it would.
            for (k, &ends) in told.iter().enumerate() {
                let mut calls = 0;
                bisect(|d, _| {
                    calls += 1;
                    Ok((if calls == k + 1 { 2.0 } else { line(d) }, None))
                })
                .unwrap();
                assert_eq!(
                    calls == k + 1,
                    ends,
                    "{threshold}: evaluation {k} of {told:?}"
                );
            }
        }
    }

    #[test]
    fn a_failure_at_the_floor_takes_one_evaluation() {
        let (found, _) = on_line(0.5, 1e5);
        assert_eq!(found.fails_at, Some(SMALLEST));
        assert_eq!(found.passes_at, None);
        assert_eq!(found.evaluations, 1);
    }

    #[test]
    fn no_failure_up_to_the_largest_error_is_reported_as_none() {
        let (found, _) = on_line(0.1, 0.5);
        assert_eq!(found.fails_at, None);
        assert_eq!(found.passes_at, Some(LARGEST));
    }
}
