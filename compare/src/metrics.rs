//! Agreement of one engine's run with the reference, at common sample times.
//!
//! Errors are absolute differences from the `analytic-adaptive` run of the
//! same scenario: J_LT in kg·m/s, J_RW in kg·m²/s, θ and φ in rad, x and y
//! in m.

use std::time::{Duration, Instant};

use models::{Control, Engine, EngineError, Sample, Scenario, Trajectory};
use serde::Serialize;

use crate::claims::HEADING_BAND;
use crate::series::settling_time;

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
    fn differences(a: &Sample, b: &Sample) -> PerQuantity {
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

/// Max and RMS of a quantity over a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct MaxRms {
    pub max: f64,
    pub rms: f64,
}

fn max_rms(values: impl Iterator<Item = f64>) -> MaxRms {
    let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0usize);
    for v in values {
        max = max.max(v.abs());
        sum += v * v;
        n += 1;
    }
    MaxRms {
        max,
        rms: (sum / n.max(1) as f64).sqrt(),
    }
}

/// Outcomes of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Outcomes {
    pub final_heading: f64,
    pub final_j_lt: f64,
    /// First time after which |θ − θ_d| stays below 0.02 rad (s).
    pub settling_time: Option<f64>,
}

/// How one engine did on one scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EngineMetrics {
    pub max_abs_error: PerQuantity,
    pub rms_error: PerQuantity,
    pub final_error: PerQuantity,
    /// Lateral velocity of the wheel's contact point (m/s).
    pub lateral_slip: MaxRms,
    /// dt·max_t |v|(|θ̇| + |α|) (m/s): the scale of the slip a velocity-level
    /// constraint leaves after one step's rotation of the wheel's axis.
    pub slip_scale: f64,
    /// Largest |T − T₀| / T₀ over the run, for a locked head only.
    pub energy_drift: Option<f64>,
    /// φ_engine − φ_commanded (rad).
    pub hinge_error: MaxRms,
    pub outcomes: Option<Outcomes>,
    /// Wall time of the run (s).
    pub wall_time: f64,
    pub steps_per_second: f64,
}

/// A run with its wall time.
pub struct TimedRun {
    pub result: Result<Trajectory, EngineError>,
    pub wall_time: Duration,
}

/// Runs `scenario` on `engine`, timing it.
pub fn timed_run(engine: &dyn Engine, scenario: &Scenario) -> TimedRun {
    let start = Instant::now();
    let result = models::run(engine, scenario);
    TimedRun {
        result,
        wall_time: start.elapsed(),
    }
}

/// Compares `run` with `reference`, sampled at the same times.
pub fn measure(
    scenario: &Scenario,
    run: &Trajectory,
    reference: &Trajectory,
    wall_time: Duration,
) -> EngineMetrics {
    assert_eq!(
        run.samples.len(),
        reference.samples.len(),
        "runs of one scenario share sample times"
    );
    let diffs: Vec<PerQuantity> = run
        .samples
        .iter()
        .zip(&reference.samples)
        .map(|(a, b)| PerQuantity::differences(a, b))
        .collect();
    let max_abs_error = diffs
        .iter()
        .fold(PerQuantity::default(), |acc, d| acc.zip(*d, f64::max));
    let sum_sq = diffs.iter().fold(PerQuantity::default(), |acc, d| {
        acc.zip(*d, |a, b| a + b * b)
    });
    let n = diffs.len() as f64;
    let rms_error = sum_sq.zip(sum_sq, |a, _| (a / n).sqrt());
    let e0 = run.samples[0].kinetic_energy;
    let energy_drift = matches!(scenario.control, Control::Locked).then(|| {
        run.samples
            .iter()
            .map(|s| (s.kinetic_energy - e0).abs() / e0)
            .fold(0.0, f64::max)
    });
    let seconds = wall_time.as_secs_f64();
    EngineMetrics {
        max_abs_error,
        rms_error,
        final_error: *diffs.last().expect("a run has samples"),
        lateral_slip: max_rms(run.samples.iter().map(|s| s.lateral_slip)),
        slip_scale: scenario.dt
            * run
                .samples
                .iter()
                .map(|s| {
                    s.state.forward_speed().abs() * (s.state.theta_dot.abs() + s.state.alpha.abs())
                })
                .fold(0.0, f64::max),
        energy_drift,
        hinge_error: max_rms(run.samples.iter().map(|s| s.hinge_error)),
        outcomes: outcomes(scenario, run),
        wall_time: seconds,
        steps_per_second: scenario.steps() as f64 / seconds.max(1e-9),
    }
}

/// The heading the controller finally aims for, for closed-loop scenarios.
pub fn final_theta_d(control: &Control) -> Option<f64> {
    match control {
        Control::Heading { theta_d, .. } => Some(*theta_d),
        Control::TwoStep { stages } => stages.last().map(|s| s.theta_d),
        _ => None,
    }
}

fn outcomes(scenario: &Scenario, run: &Trajectory) -> Option<Outcomes> {
    let theta_d = final_theta_d(&scenario.control)?;
    let last = run.last();
    Some(Outcomes {
        final_heading: last.state.theta,
        final_j_lt: last.momenta.j_lt,
        settling_time: settling_time(run, theta_d, HEADING_BAND),
    })
}

/// Largest |ΔJ_LT|, |ΔJ_RW|, |Δθ| between two runs sampled alike.
pub fn max_momentum_heading_error(run: &Trajectory, reference: &Trajectory) -> f64 {
    run.samples
        .iter()
        .zip(&reference.samples)
        .map(|(a, b)| PerQuantity::differences(a, b).momentum_heading())
        .fold(0.0, f64::max)
}
