//! How one engine's run of a scenario compares with the reference's, at
//! common sample times, and the engine's own diagnostics over the run.

use std::time::{Duration, Instant};

use models::{Control, Engine, EngineError, Recorded, Scenario};
use serde::Serialize;

use crate::difference::{Differences, PerQuantity};
use crate::error::CompareError;
use crate::series::max_abs_in;
use crate::shadow::Shadow;
use crate::store::{self, Kept, Storage};
use crate::torque::{torque_check, work_energy, TorqueCheck, WorkEnergy};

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
    /// θ at the end (rad).
    pub final_heading: f64,
    /// J_LT at the end (kg·m/s).
    pub final_j_lt: f64,
    /// [`models::Settle::DEFAULT`]'s settling time on the final θ_d (s).
    pub settling_time: Option<f64>,
    /// |φ̇| at the end (rad/s).
    pub final_hinge_rate: f64,
    /// Largest |J_RW| over the last quarter of the run (kg·m²/s): the
    /// amplitude of J_RW's late oscillation.
    pub late_j_rw_amplitude: f64,
}

/// One of [`Outcomes`]' fields, as a type: what the outcome gates and the
/// refinement join on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    FinalHeading,
    FinalJLt,
    FinalHingeRate,
    LateJRwAmplitude,
    SettlingTime,
}

impl Outcomes {
    /// Each outcome with its value, the settling time where there is one.
    pub fn each(&self) -> Vec<(Outcome, f64)> {
        let mut out = vec![
            (Outcome::FinalHeading, self.final_heading),
            (Outcome::FinalJLt, self.final_j_lt),
            (Outcome::FinalHingeRate, self.final_hinge_rate),
            (Outcome::LateJRwAmplitude, self.late_j_rw_amplitude),
        ];
        if let Some(t) = self.settling_time {
            out.push((Outcome::SettlingTime, t));
        }
        out
    }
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
    /// The engine's τ against the torque the reduced model needs at the
    /// engine's state; `None` where the run reports no torque.
    pub torque: Option<TorqueCheck>,
    /// T(t) − T(t₀) against the hinge's work; `None` where the run reports
    /// no torque.
    pub work_energy: Option<WorkEnergy>,
    /// The shadow windows' summary (see [`crate::shadow`]).
    pub shadow: Option<ShadowSummary>,
    /// Wall time of the run (s).
    pub wall_time: f64,
    pub steps_per_second: f64,
}

/// What metrics.json and tables show of the shadow windows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShadowSummary {
    /// Window length (s).
    pub window: f64,
    /// Largest window error: max |ΔJ_LT|, |ΔJ_RW|, |Δθ| inside a window.
    pub max: f64,
    pub median: f64,
    /// Start (s) of the window with the largest error.
    pub t_max: f64,
    /// Largest |lateral slip| (m/s) at a window start, which the restart drops.
    pub dropped_slip: f64,
    /// Largest of |Δx|, |Δy| (m) inside any window.
    pub position: f64,
}

impl From<&Shadow> for ShadowSummary {
    fn from(s: &Shadow) -> Self {
        ShadowSummary {
            window: s.window,
            max: s.max,
            median: s.median,
            t_max: s.t_max,
            dropped_slip: s.dropped_slip,
            position: s
                .windows
                .iter()
                .map(|w| w.max.x.max(w.max.y))
                .fold(0.0, f64::max),
        }
    }
}

/// A run with its wall time.
pub struct TimedRun {
    pub result: Result<Kept, EngineError>,
    /// Includes writing the run to disk where `storage` puts it there: a
    /// sample's 120 bytes, buffered, against an engine step's microseconds.
    pub wall_time: Duration,
}

/// Runs `scenario` on `engine`, timing it, and keeps the run as `storage`
/// says.
pub fn timed_run(
    engine: &dyn Engine,
    scenario: &Scenario,
    storage: Storage,
) -> Result<TimedRun, CompareError> {
    let start = Instant::now();
    let result = store::record(engine, scenario, storage)?;
    Ok(TimedRun {
        result,
        wall_time: start.elapsed(),
    })
}

/// Compares `run` with `reference`, sampled at the same times.
pub fn measure(
    scenario: &Scenario,
    run: &dyn Recorded,
    reference: &dyn Recorded,
    wall_time: Duration,
) -> EngineMetrics {
    let differences = Differences::of(run, reference).summary();
    let e0 = run.first().kinetic_energy;
    let energy_drift = matches!(scenario.control, Control::Locked).then(|| {
        run.samples()
            .map(|s| (s.kinetic_energy - e0).abs() / e0)
            .fold(0.0, f64::max)
    });
    let seconds = wall_time.as_secs_f64();
    EngineMetrics {
        max_abs_error: differences.max,
        rms_error: differences.rms,
        final_error: differences.last,
        lateral_slip: max_rms(run.samples().map(|s| s.lateral_slip)),
        slip_scale: scenario.dt
            * run
                .samples()
                .map(|s| {
                    s.state.forward_speed().abs() * (s.state.theta_dot.abs() + s.state.alpha.abs())
                })
                .fold(0.0, f64::max),
        energy_drift,
        hinge_error: max_rms(run.samples().map(|s| s.hinge_error)),
        outcomes: outcomes(scenario, run),
        torque: torque_check(scenario, run),
        work_energy: work_energy(scenario, run),
        shadow: None,
        wall_time: seconds,
        steps_per_second: scenario.steps() as f64 / seconds.max(1e-9),
    }
}

/// The outcomes of a closed-loop run; `None` in open loop.
pub fn outcomes(scenario: &Scenario, run: &dyn Recorded) -> Option<Outcomes> {
    let theta_d = scenario.control.final_theta_d()?;
    let last = run.last();
    let end = last.state.t;
    Some(Outcomes {
        final_heading: last.state.theta,
        final_j_lt: last.momenta.j_lt,
        settling_time: models::Settle::DEFAULT.settling_time(run.samples(), theta_d),
        final_hinge_rate: last.state.alpha.abs(),
        late_j_rw_amplitude: max_abs_in(run, 0.75 * end, end, |s| s.momenta.j_rw),
    })
}
