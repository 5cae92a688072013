//! When a closed loop has "settled": one definition for the sweeps' figures
//! and anything else that asks whether the heading has come to rest.
//!
//! The heading has settled on θ_d while |θ − θ_d| < `band` and
//! |θ̇| < `rate` hold continuously for `hold` seconds. Both conditions are
//! needed: the heading crosses θ_d fast (|θ̇| up to 1 rad/s on the heading
//! built-ins) and turns back slowly far from it, and neither alone is rest.

use std::borrow::Borrow;

use crate::sample::Sample;
use crate::state::State;

/// The rule: |θ − θ_d| < `band` (rad) and |θ̇| < `rate` (rad/s), for `hold`
/// seconds without a break.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settle {
    pub band: f64,
    pub rate: f64,
    pub hold: f64,
}

impl Settle {
    /// Chosen from the reference's behaviour on the closed-loop built-ins
    /// (`landfish run --engine analytic-adaptive`, 1 ms steps):
    /// - band 0.02 rad (1.1°): about 1 % of the 0.5–0.8 rad the paper's
    ///   closed loops start away from their target, two orders above the
    ///   engines' final heading differences (≤ 8.6e-3 rad);
    /// - rate 0.05 rad/s: the heading built-ins' late |θ̇| is ≤ 0.009 rad/s
    ///   (a rate of 0.01 would flip between engines), while their transients
    ///   swing at 0.1–1 rad/s;
    /// - hold 2 s: longer than the gaps between the heading's slow turning
    ///   points inside the band (about 1 s on heading-k5 near 30 s), short
    ///   against the 20–40 s the loops take.
    pub const DEFAULT: Settle = Settle {
        band: 0.02,
        rate: 0.05,
        hold: 2.0,
    };

    /// Whether `state` is at rest on `theta_d` at its instant.
    pub fn holds(&self, state: &State, theta_d: f64) -> bool {
        self.holds_at(state.theta, state.theta_dot, theta_d)
    }

    /// Whether a heading θ (rad) turning at θ̇ (rad/s) is at rest on
    /// `theta_d`.
    pub fn holds_at(&self, theta: f64, theta_dot: f64, theta_d: f64) -> bool {
        (theta - theta_d).abs() < self.band && theta_dot.abs() < self.rate
    }

    /// The settling time (s) of a run's samples (in time order): the first
    /// instant at which the rule has held for `hold` seconds at every
    /// sample since it began to hold, or `None` if it never does.
    pub fn settling_time<S: Borrow<Sample>>(
        &self,
        samples: impl IntoIterator<Item = S>,
        theta_d: f64,
    ) -> Option<f64> {
        let mut clock = SettleClock::new(*self, theta_d);
        samples
            .into_iter()
            .find_map(|s| clock.observe(&s.borrow().state))
    }

    /// Whether the rule holds at every sample of the last `hold` seconds of
    /// a run (samples in time order, the last the end), read in one pass.
    pub fn settled_at_end<S: Borrow<Sample>>(
        &self,
        samples: impl IntoIterator<Item = S>,
        theta_d: f64,
    ) -> bool {
        let mut span: Option<(f64, f64)> = None;
        // The time of the last sample at which the rule did not hold.
        let mut last_miss: Option<f64> = None;
        for s in samples {
            let s = s.borrow();
            let first = span.map_or(s.state.t, |(first, _)| first);
            span = Some((first, s.state.t));
            if !self.holds(&s.state, theta_d) {
                last_miss = Some(s.state.t);
            }
        }
        let Some((first, end)) = span else {
            return false;
        };
        end - first >= self.hold && last_miss.is_none_or(|t| t < end - self.hold)
    }
}

/// [`Settle`] fed one state at a time, as a run produces them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettleClock {
    rule: Settle,
    theta_d: f64,
    since: Option<f64>,
}

impl SettleClock {
    pub fn new(rule: Settle, theta_d: f64) -> SettleClock {
        SettleClock {
            rule,
            theta_d,
            since: None,
        }
    }

    /// The settling time once the rule has held for `hold` seconds up to
    /// this state; `None` before.
    pub fn observe(&mut self, state: &State) -> Option<f64> {
        self.observe_at(state.t, state.theta, state.theta_dot)
    }

    /// [`SettleClock::observe`] from the time t (s), heading θ (rad) and
    /// turning rate θ̇ (rad/s) alone: what an engine that drives a hinge
    /// command knows at a step's start.
    pub fn observe_at(&mut self, t: f64, theta: f64, theta_dot: f64) -> Option<f64> {
        if !self.rule.holds_at(theta, theta_dot, self.theta_d) {
            self.since = None;
            return None;
        }
        let since = *self.since.get_or_insert(t);
        // The hold is counted on the step grid: allow for the rounding of
        // n·dt, so that 2 s of 1 ms steps is 2 s.
        (t - since >= self.rule.hold - 1e-9).then_some(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(t: f64, theta: f64, theta_dot: f64) -> Sample {
        Sample {
            state: State {
                t,
                theta,
                theta_dot,
                ..State::default()
            },
            momenta: crate::Momenta::default(),
            lateral_slip: 0.0,
            kinetic_energy: 0.0,
            tau: None,
            hinge_error: 0.0,
        }
    }

    #[test]
    fn settling_needs_band_and_rate_for_the_whole_hold() {
        let rule = Settle {
            band: 0.1,
            rate: 0.1,
            hold: 1.0,
        };
        // In the band but fast at 0.5 s (a crossing), then at rest from 1 s.
        let states: Vec<Sample> = (0..=40)
            .map(|i| {
                let t = f64::from(i) * 0.1;
                match i {
                    0..=4 => at(t, 0.5, 0.0),
                    5 => at(t, 0.0, 1.0),
                    6..=9 => at(t, 0.3, 0.0),
                    _ => at(t, 0.01, 0.01),
                }
            })
            .collect();
        let t = rule.settling_time(&states, 0.0).unwrap();
        assert!((t - 2.0).abs() < 1e-12, "{t}");
        assert!(rule.settled_at_end(&states, 0.0));
        assert!(!rule.settled_at_end(&states, 0.2));
        assert_eq!(rule.settling_time(&states, 0.2), None);
        // Leaving the band in the last second undoes "settled at the end",
        // not the settling time already reached.
        let mut late = states.clone();
        late[38].state.theta = 0.5;
        assert!(!rule.settled_at_end(&late, 0.0));
        assert!(rule.settling_time(&late, 0.0).is_some());
    }
}
