//! When a closed loop has "settled": one definition for the sweeps' figures
//! and anything else that asks whether the heading has come to rest.
//!
//! The heading has settled on θ_d while |θ − θ_d| < `band` and
//! |θ̇| < `rate` hold continuously for `hold` seconds. Both conditions are
//! needed: the heading crosses θ_d fast (|θ̇| up to 1 rad/s on the heading
//! built-ins) and turns back slowly far from it, and neither alone is rest.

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
        (state.theta - theta_d).abs() < self.band && state.theta_dot.abs() < self.rate
    }

    /// The settling time (s): the first instant at which the rule has held
    /// for `hold` seconds at every state seen since it began to hold, or
    /// `None` if it never does. States come in time order.
    pub fn settling_time<'a>(
        &self,
        states: impl IntoIterator<Item = &'a State>,
        theta_d: f64,
    ) -> Option<f64> {
        let mut clock = SettleClock::new(*self, theta_d);
        states.into_iter().find_map(|s| clock.observe(s))
    }

    /// Whether the rule holds at every state of the last `hold` seconds of
    /// a run whose states are `states` (in time order, the last the end).
    pub fn settled_at_end(&self, states: &[State], theta_d: f64) -> bool {
        let Some(end) = states.last() else {
            return false;
        };
        if end.t - states[0].t < self.hold {
            return false;
        }
        states
            .iter()
            .rev()
            .take_while(|s| s.t >= end.t - self.hold)
            .all(|s| self.holds(s, theta_d))
    }
}

/// [`Settle`] fed one state at a time, as a run produces them.
#[derive(Debug, Clone, Copy)]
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
        if !self.rule.holds(state, self.theta_d) {
            self.since = None;
            return None;
        }
        let since = *self.since.get_or_insert(state.t);
        (state.t - since >= self.rule.hold).then_some(state.t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(t: f64, theta: f64, theta_dot: f64) -> State {
        State {
            t,
            theta,
            theta_dot,
            ..State::default()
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
        let states: Vec<State> = (0..=40)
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
        late[38].theta = 0.5;
        assert!(!rule.settled_at_end(&late, 0.0));
        assert!(rule.settling_time(&late, 0.0).is_some());
    }
}
