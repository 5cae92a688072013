//! The paper's family of scenarios, drawn at random: what the calibration
//! study (`landfish calibrate`) judges the engines on, so that a verdict is
//! tested on scenarios nobody tuned it on.
//!
//! The distribution, one scenario per seed (ChaCha8 seeded with the seed,
//! so a seed names the same scenario on every machine):
//! - every parameter is the paper's (m_t = 1, m_h = 2, I_t = I_h = 1,
//!   a = b = 1) times a factor log-uniform in [[`PARAM_LOW`],
//!   [`PARAM_HIGH`]] = [0.4, 2.5];
//! - duration uniform in [10, 60] s, on the sample grid; dt = 1e-3 s,
//!   sample 0.01 s;
//! - x0, y0 uniform in [−1, 1] m, θ0 in [−π, π], J_LT(0) in [−0.5, 1]
//!   kg·m/s, J_RW(0) in [−0.5, 0.5] kg·m²/s, φ0 in [−1, 1] rad, α0 in
//!   [−1, 1] rad/s (0 with the head locked);
//! - the control kind ([`Family`]) is the seed's: `seed % 6` in the order
//!   of [`Family::ALL`];
//!   - locked with c1 = aM + b·m_h·cos φ0 > 0 (φ0 as above, redrawn until
//!     c1 > 0), or with c1 < 0 (parameters redrawn until b·m_h > aM, φ0
//!     drawn where cos φ0 < −aM/(b·m_h), either sign);
//!   - sine: amplitude in [0.2, 1.5] rad, ω in [0.3, 2] rad/s, phase in
//!     [−π, π];
//!   - heading: k in [1, 12], θ_d = θ0 − e with the heading error e in
//!     [−1.2, 1.2] rad;
//!   - two-step with a fixed switch: a first stage as heading, with k in
//!     [3, 12], until a time in [0.3, 0.6] × the duration (on the step
//!     grid); then k in [0.5, 3] towards θ_d + [−0.5, 0.5];
//!   - two-step with a settled switch: the same stages, the first until the
//!     heading has settled, with a deadline at 0.6 × the duration.
//!
//! Seeds are split into two disjoint sets ([`SeedSet`]): calibration seeds
//! below [`VALIDATION_SEEDS_FROM`], where any constant may be measured, and
//! validation seeds from it on, which are never used to choose a number.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::control::{Control, Stage, Until};
use crate::{Initial, Params, Scenario};

/// The smallest factor a parameter is drawn at, against the paper's.
pub const PARAM_LOW: f64 = 0.4;
/// The largest factor a parameter is drawn at, against the paper's.
pub const PARAM_HIGH: f64 = 2.5;
/// The first validation seed; calibration seeds are below it.
pub const VALIDATION_SEEDS_FROM: u64 = 1_000_000;

/// A control kind of the family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    LockedC1Positive,
    LockedC1Negative,
    Sine,
    Heading,
    TwoStepFixed,
    TwoStepSettled,
}

impl Family {
    pub const ALL: [Family; 6] = [
        Family::LockedC1Positive,
        Family::LockedC1Negative,
        Family::Sine,
        Family::Heading,
        Family::TwoStepFixed,
        Family::TwoStepSettled,
    ];

    /// The kind a seed draws.
    pub fn of_seed(seed: u64) -> Family {
        Family::ALL[(seed % Family::ALL.len() as u64) as usize]
    }

    pub fn name(self) -> &'static str {
        match self {
            Family::LockedC1Positive => "locked-c1-positive",
            Family::LockedC1Negative => "locked-c1-negative",
            Family::Sine => "sine",
            Family::Heading => "heading",
            Family::TwoStepFixed => "two-step-fixed",
            Family::TwoStepSettled => "two-step-settled",
        }
    }
}

/// Which of the two disjoint seed sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SeedSet {
    /// Seeds 0, 1, …: where constants may be measured.
    Calibration,
    /// Seeds from [`VALIDATION_SEEDS_FROM`] on: never used to set a number.
    Validation,
}

impl SeedSet {
    /// The `index`-th seed of the set.
    pub fn seed(self, index: u64) -> u64 {
        match self {
            SeedSet::Calibration => index,
            SeedSet::Validation => VALIDATION_SEEDS_FROM + index,
        }
    }

    /// The set a seed belongs to.
    pub fn of(seed: u64) -> SeedSet {
        if seed < VALIDATION_SEEDS_FROM {
            SeedSet::Calibration
        } else {
            SeedSet::Validation
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            SeedSet::Calibration => "calibration",
            SeedSet::Validation => "validation",
        }
    }
}

/// The drawn scenario called `name` (`family-KIND-SEED`, as [`draw`] names
/// it), so that any scenario of the study can be run again by name.
pub fn named(name: &str) -> Option<Scenario> {
    let (kind, seed) = name.strip_prefix("family-")?.rsplit_once('-')?;
    let seed: u64 = seed.parse().ok()?;
    (Family::of_seed(seed).name() == kind).then(|| draw(seed))
}

/// The scenario `seed` draws, named `family-KIND-SEED`.
pub fn draw(seed: u64) -> Scenario {
    let family = Family::of_seed(seed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // Redraws are rare (a negative c1 needs b·m_h > aM) and bounded: the
    // draw is deterministic, and a valid scenario turns up within a few.
    for _ in 0..1000 {
        if let Some(s) = attempt(&mut rng, family, seed) {
            return s;
        }
    }
    unreachable!("the family's distribution yields a valid scenario within 1000 draws")
}

fn attempt(rng: &mut ChaCha8Rng, family: Family, seed: u64) -> Option<Scenario> {
    let paper = Params::default();
    let mut factor = || rng.gen_range(PARAM_LOW.ln()..PARAM_HIGH.ln()).exp();
    let params = Params {
        m_t: paper.m_t * factor(),
        m_h: paper.m_h * factor(),
        i_t: paper.i_t * factor(),
        i_h: paper.i_h * factor(),
        a: paper.a * factor(),
        b: paper.b * factor(),
    };
    let sample = 0.01;
    let duration = (rng.gen_range(10.0..60.0f64) / sample).round() * sample;
    let dt = 1e-3;
    let pi = std::f64::consts::PI;
    let mut initial = Initial {
        x: rng.gen_range(-1.0..1.0),
        y: rng.gen_range(-1.0..1.0),
        theta: rng.gen_range(-pi..pi),
        phi: rng.gen_range(-1.0..1.0),
        alpha: rng.gen_range(-1.0..1.0),
        j_lt: rng.gen_range(-0.5..1.0),
        j_rw: rng.gen_range(-0.5..0.5),
    };
    let heading = |rng: &mut ChaCha8Rng, k_low: f64, theta: f64| {
        let k = rng.gen_range(k_low..12.0);
        let error: f64 = rng.gen_range(-1.2..1.2);
        (k, theta - error)
    };
    let control = match family {
        Family::LockedC1Positive => {
            initial.alpha = 0.0;
            if params.c1(initial.phi) <= 0.0 {
                return None;
            }
            Control::Locked
        }
        Family::LockedC1Negative => {
            initial.alpha = 0.0;
            let ratio = params.a * (params.m_t + params.m_h) / (params.b * params.m_h);
            if ratio >= 0.95 {
                return None;
            }
            // |φ0| where cos φ0 < −ratio, short of π by a margin so that
            // c1 is clearly negative.
            let low = (-ratio).acos();
            let magnitude = rng.gen_range(low + 0.05..pi);
            initial.phi = if rng.gen_bool(0.5) {
                magnitude
            } else {
                -magnitude
            };
            if params.c1(initial.phi) >= 0.0 {
                return None;
            }
            Control::Locked
        }
        Family::Sine => Control::Sine {
            amplitude: rng.gen_range(0.2..1.5),
            omega: rng.gen_range(0.3..2.0),
            phase: rng.gen_range(-pi..pi),
        },
        Family::Heading => {
            let (k, theta_d) = heading(rng, 1.0, initial.theta);
            Control::Heading { k, theta_d }
        }
        Family::TwoStepFixed | Family::TwoStepSettled => {
            let (k, theta_d) = heading(rng, 3.0, initial.theta);
            let (until, deadline) = if family == Family::TwoStepFixed {
                let at = (rng.gen_range(0.3..0.6) * duration / dt).round() * dt;
                (Until::At(at), None)
            } else {
                (
                    Until::Settled,
                    Some((0.6 * duration / sample).round() * sample),
                )
            };
            Control::TwoStep {
                stages: vec![
                    Stage {
                        k,
                        theta_d,
                        until: Some(until),
                        deadline,
                    },
                    Stage {
                        k: rng.gen_range(0.5..3.0),
                        theta_d: theta_d + rng.gen_range(-0.5..0.5),
                        until: None,
                        deadline: None,
                    },
                ],
            }
        }
    };
    let scenario = Scenario {
        name: format!("family-{}-{seed}", family.name()),
        duration,
        dt,
        sample,
        params,
        initial,
        control,
    };
    scenario.validate().ok().map(|()| scenario)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_seed_draws_a_valid_scenario_of_its_kind() {
        for seed in (0..120).chain(VALIDATION_SEEDS_FROM..VALIDATION_SEEDS_FROM + 120) {
            let s = draw(seed);
            s.validate().unwrap();
            let family = Family::of_seed(seed);
            assert!(s.name.contains(family.name()), "{}", s.name);
            assert!((10.0..=60.0).contains(&s.duration), "{}", s.duration);
            let c1 = s.params.c1(s.initial.phi);
            match family {
                Family::LockedC1Positive => assert!(c1 > 0.0, "{seed}: {c1}"),
                Family::LockedC1Negative => assert!(c1 < 0.0, "{seed}: {c1}"),
                _ => {}
            }
            let paper = Params::default().named();
            for ((name, value), (_, paper)) in s.params.named().into_iter().zip(paper) {
                let f = value / paper;
                assert!((PARAM_LOW..=PARAM_HIGH).contains(&f), "{seed} {name}: {f}");
            }
        }
    }

    #[test]
    fn a_seed_names_one_scenario_and_the_sets_are_disjoint() {
        assert_eq!(draw(7), draw(7));
        assert_eq!(named("family-sine-8"), Some(draw(8)));
        assert_eq!(named("family-heading-8"), None, "seed 8 draws a sine gait");
        assert_eq!(named("family-sine-x"), None);
        assert_ne!(draw(7), draw(13));
        assert_eq!(
            SeedSet::of(SeedSet::Calibration.seed(999_999)),
            SeedSet::Calibration
        );
        assert_eq!(
            SeedSet::of(SeedSet::Validation.seed(0)),
            SeedSet::Validation
        );
    }
}
