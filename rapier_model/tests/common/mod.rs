//! Shared helpers of the rapier_model tests: running an engine against the
//! adaptive analytic reference, measuring the closed loop's sensitivity, and
//! random scenarios.
#![allow(dead_code)] // Each test binary uses its own subset.

use analytic::AdaptiveEngine;
use models::{run, Control, Engine, Initial, Params, Scenario, Trajectory};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier_model::{RapierEngine, RapierImpulseEngine};

/// The open-loop agreement required by issue 3: |ΔJ_LT|, |ΔJ_RW| (kg·m/s,
/// kg·m²/s) and |Δθ| (rad) against the reference over the whole run, at
/// dt = 1e-3.
pub const OPEN_LOOP_TOLERANCE: f64 = 1e-3;

/// Both rapier variants, by name.
pub fn engines() -> [(&'static str, Box<dyn Engine>); 2] {
    [
        ("rapier", Box::new(RapierEngine::default())),
        ("rapier-impulse", Box::new(RapierImpulseEngine::default())),
    ]
}

pub fn reference(scenario: &Scenario) -> Trajectory {
    run(&AdaptiveEngine::default(), scenario).expect("the reference runs")
}

/// Largest deviations of a run from the reference over all samples.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Deviation {
    pub j_lt: f64,
    pub j_rw: f64,
    pub theta: f64,
}

impl Deviation {
    pub fn between(run: &Trajectory, reference: &Trajectory) -> Deviation {
        assert_eq!(
            run.samples.len(),
            reference.samples.len(),
            "same sample grid"
        );
        let mut d = Deviation::default();
        for (s, r) in run.samples.iter().zip(&reference.samples) {
            assert!((s.state.t - r.state.t).abs() < 1e-9, "same sample times");
            d.j_lt = d.j_lt.max((s.momenta.j_lt - r.momenta.j_lt).abs());
            d.j_rw = d.j_rw.max((s.momenta.j_rw - r.momenta.j_rw).abs());
            d.theta = d.theta.max((s.state.theta - r.state.theta).abs());
        }
        d
    }

    pub fn max(&self) -> f64 {
        self.j_lt.max(self.j_rw).max(self.theta)
    }

    pub fn scaled(&self, factor: f64) -> Deviation {
        Deviation {
            j_lt: self.j_lt * factor,
            j_rw: self.j_rw * factor,
            theta: self.theta * factor,
        }
    }

    /// Every component within the corresponding one of `bound`.
    pub fn within(&self, bound: &Deviation) -> bool {
        self.j_lt <= bound.j_lt && self.j_rw <= bound.j_rw && self.theta <= bound.theta
    }
}

/// The initial-heading change used to measure the closed loop's sensitivity
/// (rad): small enough to stay in the linear regime over 60 s (at 1e-6 the
/// largest reference deviation in the built-ins is 3.5e-2 in J_RW, still a
/// small fraction of J_RW's range), large enough to stand far above the
/// reference's own 1e-12 tolerance.
pub const SENSITIVITY_PERTURBATION: f64 = 1e-6;

/// The closed loop's gain: how much the analytic reference's largest
/// |ΔJ_LT|, |ΔJ_RW|, |Δθ| over the run grow per radian of initial-heading
/// change, measured with [`SENSITIVITY_PERTURBATION`].
pub fn heading_gain(scenario: &Scenario, reference: &Trajectory) -> Deviation {
    let mut shifted = scenario.clone();
    shifted.initial.theta += SENSITIVITY_PERTURBATION;
    let perturbed = run(&AdaptiveEngine::default(), &shifted).expect("the reference runs");
    Deviation::between(&perturbed, reference).scaled(1.0 / SENSITIVITY_PERTURBATION)
}

/// The closed-loop bound for a scenario: an engine whose open-loop error is
/// at most `OPEN_LOOP_TOLERANCE` injects errors of that size into the loop,
/// which the loop amplifies as it amplifies a change of θ0:
///
/// ```text
/// bound_q = G_q · OPEN_LOOP_TOLERANCE,   G_q = max_t |Δq(t)| / δθ0,
/// ```
///
/// for q = J_LT, J_RW, θ, with G measured on the reference itself
/// ([`heading_gain`]). The heading is the loop's own input (the controller
/// feeds back θ); the bound treats the engine's whole error as one initial
/// heading error of the open-loop size. It is an estimate, not a theorem:
/// errors enter all along the run and in every component. (Perturbing
/// J_LT0 and J_RW0 as well was tried and gave no larger gain on the
/// scenarios tested.) The open-loop runs meet 1e-3 with a margin of 5
/// (largest measured 1.9e-4, sine J_LT).
pub fn closed_loop_bound(scenario: &Scenario, reference: &Trajectory) -> Deviation {
    heading_gain(scenario, reference).scaled(OPEN_LOOP_TOLERANCE)
}

/// A built-in scenario, optionally at another dt (the sample grid stays).
pub fn builtin(name: &str, dt: f64) -> Scenario {
    let mut scenario = Scenario::resolve(name).expect("a built-in");
    scenario.dt = dt;
    scenario.validate().expect("a valid scenario");
    scenario
}

fn uniform(rng: &mut ChaCha8Rng, low: f64, high: f64) -> f64 {
    rng.gen_range(low..high)
}

fn random_params(rng: &mut ChaCha8Rng) -> Params {
    Params {
        m_t: uniform(rng, 0.5, 2.0),
        m_h: uniform(rng, 0.5, 3.0),
        i_t: uniform(rng, 0.5, 2.0),
        i_h: uniform(rng, 0.5, 2.0),
        a: uniform(rng, 0.5, 1.5),
        b: uniform(rng, 0.5, 1.5),
    }
}

fn random_initial(rng: &mut ChaCha8Rng, alpha: f64) -> Initial {
    Initial {
        x: uniform(rng, -1.0, 1.0),
        y: uniform(rng, -1.0, 1.0),
        theta: uniform(rng, -3.0, 3.0),
        phi: uniform(rng, -1.0, 1.0),
        alpha,
        j_lt: uniform(rng, -1.0, 1.0),
        j_rw: uniform(rng, -1.0, 1.0),
    }
}

/// Random open-loop scenarios (20 s at step `dt`): parameters, initial
/// state and momenta drawn uniformly in ranges around the paper's, with a
/// locked head or a sine gait, from a fixed seed.
pub fn random_open_loop(seed: u64, count: usize, dt: f64) -> Vec<Scenario> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|i| {
            let params = random_params(&mut rng);
            let (control, alpha) = if i % 2 == 0 {
                (Control::Locked, 0.0)
            } else {
                let control = Control::Sine {
                    amplitude: uniform(&mut rng, 0.5, 1.5),
                    omega: uniform(&mut rng, 0.5, 2.0),
                    phase: uniform(&mut rng, -3.0, 3.0),
                };
                (control, uniform(&mut rng, -1.0, 1.0))
            };
            let initial = random_initial(&mut rng, alpha);
            scenario(
                format!("random-open-{seed}-{i}"),
                params,
                initial,
                control,
                dt,
            )
        })
        .collect()
}

/// Random closed-loop scenarios (20 s at step `dt`): heading control with
/// k in [2, 10] towards θ_d in [−0.5, 0.5], from a fixed seed, starting
/// with a heading error θ0 − θ_d of at most `max_heading_error` (rad).
///
/// The error bounds the speeds the loop reaches: α̇ = k(θ − θ_d) spins the
/// head up until the heading settles. The paper's runs start 0.5 rad off
/// (heading-k5/k10) or 0.8 (two-step) and reach |α| ≤ 4 rad/s; a start
/// 2.4 rad off (seed 5, scenario 2 with no limit) reaches 16 rad/s.
pub fn random_closed_loop(
    seed: u64,
    count: usize,
    dt: f64,
    max_heading_error: f64,
) -> Vec<Scenario> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|i| {
            let params = random_params(&mut rng);
            let k = uniform(&mut rng, 2.0, 10.0);
            let theta_d = uniform(&mut rng, -0.5, 0.5);
            let alpha = uniform(&mut rng, -1.0, 1.0);
            let mut initial = random_initial(&mut rng, alpha);
            let heading_error = initial.theta - theta_d;
            initial.theta = theta_d + heading_error.clamp(-max_heading_error, max_heading_error);
            let control = Control::Heading { k, theta_d };
            scenario(
                format!("random-closed-{seed}-{i}"),
                params,
                initial,
                control,
                dt,
            )
        })
        .collect()
}

fn scenario(name: String, params: Params, initial: Initial, control: Control, dt: f64) -> Scenario {
    let scenario = Scenario {
        name,
        duration: 20.0,
        dt,
        sample: 0.01,
        params,
        initial,
        control,
    };
    scenario.validate().expect("random scenarios are valid");
    scenario
}
