//! Shadow windows: what an engine does wrong over a short time, amplified
//! only over that time.
//!
//! The run is cut into windows of W seconds. At each window's start the
//! reference is restarted from the engine's own state there — (x, y, θ, φ,
//! α, J_LT, J_RW), the controller seen from that time on
//! ([`models::Control::after`]) — and integrated over the window; the
//! window's error is the largest difference between the engine and that
//! restarted reference inside it. In a closed loop the pointwise error
//! against one reference run grows with the feedback's amplification over
//! the whole run; a window's error grows only over W.
//!
//! What the restart drops: the reduced state has no room for a slip
//! velocity, so the restarted reference starts on the constraint surface
//! with the engine's momenta; the engine's lateral slip at each window start
//! is recorded ([`Shadow::dropped_slip`]).

use models::{Initial, Momenta, Recorded, Sample, Scenario, State};
use serde::Serialize;

use crate::difference::{PerQuantity, Summary};
use crate::error::CompareError;
use crate::reference;

/// The default window (s): long enough for many samples of every built-in,
/// short against the closed loops' settling times (24–35 s).
pub const DEFAULT_WINDOW: f64 = 1.0;

/// One window's error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Window {
    /// Start and end of the window (s).
    pub start: f64,
    pub end: f64,
    /// Largest |ΔJ_LT|, |ΔJ_RW|, |Δθ| inside the window.
    pub error: f64,
    /// Largest difference per quantity inside the window (φ, x, y apart).
    pub max: PerQuantity,
    /// Largest |Δα| (rad/s) inside the window.
    pub alpha: f64,
}

/// An engine's shadow windows over one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Shadow {
    /// The window length (s).
    pub window: f64,
    pub windows: Vec<Window>,
    /// The largest window error, its window's start (s) and the median.
    pub max: f64,
    pub t_max: f64,
    pub median: f64,
    /// The largest |lateral slip| (m/s) of the engine at a window start:
    /// what the restart onto the constraint surface drops.
    pub dropped_slip: f64,
}

/// The shadow windows of `run`, an engine's run of `scenario`, with windows
/// of `window` seconds: a whole number of the scenario's samples.
pub fn shadow(
    scenario: &Scenario,
    run: &dyn Recorded,
    window: f64,
) -> Result<Shadow, CompareError> {
    let per_window = samples_per_window(scenario, window)?;
    // Restarted references switch where the run switched: a stage that ends
    // when settled must not start its settling clock afresh in each window.
    let scenario = &scenario.replaying(run.switches());
    let mut samples = run.samples();
    let mut windows = Vec::new();
    let mut dropped_slip = 0.0f64;
    // One window's samples at a time, its first the last one's end.
    let mut inside: Vec<Sample> = Vec::with_capacity(per_window + 1);
    inside.extend(samples.next());
    loop {
        inside.extend(samples.by_ref().take(per_window + 1 - inside.len()));
        if inside.len() < 2 {
            break;
        }
        let s0 = &inside[0];
        let end = inside[inside.len() - 1];
        dropped_slip = dropped_slip.max(s0.lateral_slip.abs());
        let t0 = s0.state.t;
        let restarted = restart(scenario, &s0.state, s0.momenta, end.state.t);
        // Not validated: a locked head's α is zero only to the engine's
        // accuracy, and the reference integrates the locked law (α̇ = 0)
        // from any α.
        let shadow_run = reference::run(&restarted)?;
        let mut max = PerQuantity::default();
        let mut alpha = 0.0f64;
        for (a, b) in inside.iter().zip(&shadow_run.samples) {
            let d = PerQuantity::between(a, b);
            max = Summary::fold_max(max, d);
            alpha = alpha.max((a.state.alpha - b.state.alpha).abs());
        }
        windows.push(Window {
            start: t0,
            end: end.state.t,
            error: max.momentum_heading(),
            max,
            alpha,
        });
        inside.clear();
        inside.push(end);
    }
    let (t_max, max) = windows
        .iter()
        .map(|w| (w.start, w.error))
        .fold((0.0, 0.0), |best, w| if w.1 > best.1 { w } else { best });
    let mut errors: Vec<f64> = windows.iter().map(|w| w.error).collect();
    errors.sort_by(f64::total_cmp);
    let median = median(&errors);
    Ok(Shadow {
        window,
        windows,
        max,
        t_max,
        median,
        dropped_slip,
    })
}

/// `scenario` restarted at `start`'s time from its configuration and hinge
/// rate with momenta `momenta`, up to `end` (s), the controller seen from
/// that time on; the clock of the restarted scenario starts at 0.
/// `scenario` must already replay the run's switches
/// ([`Scenario::replaying`]).
pub(crate) fn restart(scenario: &Scenario, start: &State, momenta: Momenta, end: f64) -> Scenario {
    let t0 = start.t;
    Scenario {
        name: format!("{} from {t0} s", scenario.name),
        duration: end - t0,
        initial: Initial {
            x: start.x,
            y: start.y,
            theta: start.theta,
            phi: start.phi,
            alpha: start.alpha,
            j_lt: momenta.j_lt,
            j_rw: momenta.j_rw,
        },
        control: scenario.control.after(t0),
        ..scenario.clone()
    }
}

/// The median of sorted values (0 of none).
pub(crate) fn median(sorted: &[f64]) -> f64 {
    match sorted.len() {
        0 => 0.0,
        n if n % 2 == 1 => sorted[n / 2],
        n => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}

/// `window` as a whole number (≥ 1) of the scenario's samples.
pub(crate) fn samples_per_window(scenario: &Scenario, window: f64) -> Result<usize, CompareError> {
    let ratio = window / scenario.sample;
    let n = ratio.round();
    if !(window.is_finite() && window > 0.0) || n < 1.0 || (ratio - n).abs() > 1e-9 * ratio {
        return Err(CompareError::Window(format!(
            "{window} s must be a whole number of samples of {} s",
            scenario.sample
        )));
    }
    Ok(n as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_shadows_itself_to_its_tolerance() {
        let mut s = models::builtin("heading-k10").unwrap();
        s.duration = 5.0;
        let run = reference::run(&s).unwrap();
        let shadow = shadow(&s, &run, 1.0).unwrap();
        assert_eq!(shadow.windows.len(), 5);
        // DOP853 at rtol = atol = 1e-12 against itself restarted: measured
        // 7.6e-15; ten times the tolerance is rounding's room.
        assert!(shadow.max < 1e-11, "{shadow:?}");
        // The reduced model has no slip: only rounding of the velocity map.
        assert!(shadow.dropped_slip < 1e-12, "{}", shadow.dropped_slip);
    }

    #[test]
    fn a_window_must_be_whole_samples() {
        let s = models::builtin("sine").unwrap();
        let run = reference::run(&Scenario {
            duration: 0.1,
            ..s.clone()
        })
        .unwrap();
        assert!(shadow(&s, &run, 0.015).is_err());
        assert!(shadow(&s, &run, 0.0).is_err());
    }
}
