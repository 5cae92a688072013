//! An engine's fit extrapolated to dt → 0.
//!
//! A correct engine's residual is its step error, not noise, and its
//! estimates at dt carry that error as a bias falling as dt^p. The same fit
//! at the refinement's three steps ([`crate::extrapolation::Levels`]) is
//! extrapolated per estimate (log-factor) by the comparison's own Richardson
//! step, from the two finest steps; the 95 % interval is the finest fit's
//! covariance interval widened by the whole difference between that
//! extrapolation and the one from the two coarsest steps, so that the
//! spread of the extrapolation is part of it (three times the error the
//! next term of the step error leaves, at first order). Whether the three
//! moved as the engine's order says is the comparison's test ([`Scalar`]). Where an estimate does not move with
//! dt as the engine's order says (a step error at rounding level, or a
//! model error that does not fall), it is not extrapolated: the finest
//! fit's value stands, and the spread of the three values widens the
//! interval instead.

use serde::Serialize;

use super::Fit;
use crate::extrapolation::{Levels, Scalar};
use crate::mutant::Param;

/// One parameter's estimate at dt → 0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedEstimate {
    pub param: Param,
    /// The factor over the scenario's value at dt → 0, and its 95 %
    /// interval (`None` where the finest fit has none).
    pub factor: f64,
    pub interval: Option<[f64; 2]>,
    /// The factors at the three steps, coarse to fine.
    pub factors: [f64; 3],
    /// Whether the log-factors moved with dt as the engine's order says.
    pub extrapolated: bool,
}

/// One identified combination's factor at dt → 0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedCoefficient {
    pub name: &'static str,
    pub factor: f64,
    pub interval: Option<[f64; 2]>,
    pub factors: [f64; 3],
    pub extrapolated: bool,
}

/// A factor at the three steps extrapolated ([`extrapolate`]): at dt → 0,
/// its interval, the three factors and whether they moved as the order
/// says.
type AtZero = (f64, Option<[f64; 2]>, [f64; 3], bool);

/// Each factor `factors` lists of a fit (with its interval), extrapolated
/// over the three `fits`, in the finest fit's order; `None` where the
/// three do not list as many.
fn extrapolate_each(
    levels: Levels,
    order: u32,
    fits: &[Fit; 3],
    factors: impl Fn(&Fit) -> Vec<(f64, Option<[f64; 2]>)>,
) -> Option<Vec<AtZero>> {
    let each = [0, 1, 2].map(|l| factors(&fits[l]));
    if each.iter().any(|f| f.len() != each[2].len()) {
        return None;
    }
    Some(
        (0..each[2].len())
            .map(|i| extrapolate(levels, order, [0, 1, 2].map(|l| each[l][i])))
            .collect(),
    )
}

/// One factor at the three steps (with the finest one's interval)
/// extrapolated: the factor at dt → 0, its interval, the three factors and
/// whether they moved as the order says.
fn extrapolate(levels: Levels, order: u32, at: [(f64, Option<[f64; 2]>); 3]) -> AtZero {
    let logs = at.map(|(f, _)| f.ln());
    let scalar = Scalar::new(levels, logs, order);
    let half = at[2].1.map(|[lo, hi]| 0.5 * (hi.ln() - lo.ln()));
    let (centre, spread) = if scalar.asymptotic {
        // The finest pair's estimate, widened by its whole difference from
        // the coarsest pair's: three times what the next error term leaves
        // of it at first order.
        let (finest, coarsest) = levels.finest_and_coarsest(logs, order);
        (finest, (finest - coarsest).abs())
    } else {
        let finest = logs[2];
        (
            finest,
            logs.iter().map(|l| (l - finest).abs()).fold(0.0, f64::max),
        )
    };
    (
        centre.exp(),
        half.map(|h| [(centre - h - spread).exp(), (centre + h + spread).exp()]),
        logs.map(f64::exp),
        scalar.asymptotic,
    )
}

/// What the fitted parameters leave unexplained.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Remaining {
    /// The residual's root mean square at the three steps, coarse to fine.
    pub rms: [f64; 3],
    /// Whether it falls with dt as the engine's step error does: then the
    /// parameters explain the run down to its step error.
    pub falls_like_step_error: bool,
    /// The root mean square extrapolated to dt → 0 where it falls like the
    /// step error (what no step removes), else the finest one; and its
    /// uncertainty.
    pub at_zero_step: f64,
    pub uncertainty: f64,
}

/// Three fits of one engine at `levels`, extrapolated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Refined {
    pub steps: [f64; 3],
    pub order: u32,
    pub estimates: Vec<RefinedEstimate>,
    /// The identified combinations ([`super::CoefficientEstimate`]) at
    /// dt → 0, alike.
    pub coefficients: Vec<RefinedCoefficient>,
    /// Why no estimate was extrapolated, where the three fits disagree on
    /// what they identify.
    pub not_extrapolated: Option<String>,
    pub remaining: Remaining,
    pub fits: [Fit; 3],
}

/// Extrapolates `fits`, made at `levels` (coarse to fine) of an engine of
/// order `order`.
pub fn refine(levels: Levels, fits: [Fit; 3], order: u32) -> Refined {
    let finest = 2;
    let same_structure = fits.iter().all(|f| {
        f.identification.held == fits[finest].identification.held
            && f.identification.estimates.len() == fits[finest].identification.estimates.len()
    });
    let not_extrapolated = (!same_structure)
        .then(|| "the fits at the three steps do not see the same directions".to_string());
    let finest_fit = &fits[finest].identification;
    let mut estimates = Vec::new();
    let mut coefficients = Vec::new();
    if same_structure {
        let at_zero = extrapolate_each(levels, order, &fits, |f| {
            f.identification
                .estimates
                .iter()
                .map(|e| (e.factor, e.interval))
                .collect()
        });
        for (e, (factor, interval, factors, extrapolated)) in finest_fit
            .estimates
            .iter()
            .zip(at_zero.into_iter().flatten())
        {
            estimates.push(RefinedEstimate {
                param: e.param,
                factor,
                interval,
                factors,
                extrapolated,
            });
        }
        let at_zero = extrapolate_each(levels, order, &fits, |f| {
            f.identification
                .coefficients
                .iter()
                .map(|c| (c.factor, c.interval))
                .collect()
        });
        for (c, (factor, interval, factors, extrapolated)) in finest_fit
            .coefficients
            .iter()
            .zip(at_zero.into_iter().flatten())
        {
            coefficients.push(RefinedCoefficient {
                name: c.name,
                factor,
                interval,
                factors,
                extrapolated,
            });
        }
    }
    let rms = [0, 1, 2].map(|l| fits[l].residual.rms);
    let scalar = Scalar::new(levels, rms, order);
    let remaining = Remaining {
        rms,
        falls_like_step_error: scalar.asymptotic,
        at_zero_step: if scalar.asymptotic {
            scalar.extrapolated.max(0.0)
        } else {
            rms[finest]
        },
        uncertainty: if scalar.asymptotic {
            scalar.uncertainty
        } else {
            0.0
        },
    };
    Refined {
        steps: levels.steps,
        order,
        estimates,
        coefficients,
        not_extrapolated,
        remaining,
        fits,
    }
}
