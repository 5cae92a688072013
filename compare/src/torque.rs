//! Instantaneous checks of the hinge torque, which no feedback amplifies:
//! the torque check (an engine's τ against the torque the reduced model
//! needs at the engine's own state) and the work–energy balance (the
//! wheel's constraint does no work, so T(t) − T(t₀) = ∫τ·α dt).
//!
//! Both use the scenario's parameters, not the engine's: an engine whose
//! model is wrong applies the torque its own model needs and keeps its own
//! energy balance, and fails here because the paper's landfish would need
//! another torque and hold another energy.

use models::{sample_torque, Recorded, Scenario};

use crate::scales::motion_rate;
use serde::Serialize;

/// How long (s) after the start, and after each switch of a two-step
/// controller, the torque check leaves to the engines' hinge servos. A
/// servo without torque feed-forward starts from zero torque where the
/// reduced model needs its full torque at once, and meets a jump of the
/// commanded α̇ at a switch late; the head lags until the servo has built
/// the torque, which then rings down. Measured on locked-c1-negative (the
/// built-in with the largest torque at the start, 0.14 N·m) at 1 ms
/// samples: MuJoCo's difference falls from 0.15 N·m to its floor of 2.5e-5
/// within 0.15 s (40 Hz ringing), rapier-impulse's from 0.09 within 0.05 s;
/// rapier's multibody motor is rigid and has none. The settling's largest
/// difference is reported apart, never dropped.
pub const SERVO_SETTLING: f64 = 0.2;

/// The torque check's summary over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TorqueCheck {
    /// Largest |τ_engine − τ_needed| (N·m) outside the servos' settling
    /// ([`SERVO_SETTLING`] after the start and after each switch).
    pub max_difference: f64,
    /// Largest |τ_engine − τ_needed| (N·m) within the servos' settling.
    pub settling_max_difference: f64,
    /// Time of the largest difference (s).
    pub t_max: f64,
    /// Largest |τ_needed| over the run (N·m).
    pub max_torque: f64,
    /// Largest |Δτ_needed/Δt| between samples (N·m/s): how fast the torque
    /// changes, the scale of a one-step timing error.
    pub max_torque_rate: f64,
    /// Largest [`motion_rate`] over the run (1/s): one step's worth of it
    /// is a first-order engine's relative defect in the velocities and the
    /// geometry a torque is computed from.
    pub max_rate: f64,
}

impl TorqueCheck {
    /// The largest difference relative to the largest torque.
    pub fn relative(&self) -> f64 {
        self.max_difference / self.max_torque.max(f64::MIN_POSITIVE)
    }

    /// The largest difference in units of a first-order engine's torque
    /// defect, dt·(max|τ̇| + Ω·max|τ|) with Ω = max(|θ̇| + |α| + |v|/a):
    /// the torque's change over one step (an actuator applying each step's
    /// torque a fraction of a step early or late) plus one step's turn of
    /// the links or travel of the wheel's contact point, relative, in the
    /// torque itself. A correct step-wise engine sits near 1 whatever the
    /// scenario; a model whose parameters are off by a fraction ε sits
    /// near ε/(dt·Ω).
    pub fn per_step_change(&self, dt: f64) -> f64 {
        let scale = dt * (self.max_torque_rate + self.max_rate * self.max_torque);
        self.max_difference / scale.max(f64::MIN_POSITIVE)
    }
}

/// The work–energy balance's summary over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WorkEnergy {
    /// Largest |T(t) − T(t₀) − W(t)| (J), W the hinge's work since t₀.
    pub max_residual: f64,
    /// Time of the largest residual (s).
    pub t_max: f64,
    /// Largest T over the run (J).
    pub max_energy: f64,
    /// The hinge's total work ∫|τ·α| dt (J) over the run.
    pub gross_work: f64,
}

impl WorkEnergy {
    /// The largest residual relative to the largest kinetic energy.
    pub fn relative(&self) -> f64 {
        self.max_residual / self.max_energy.max(f64::MIN_POSITIVE)
    }

    /// The largest residual per step (1/s): relative to the larger of the
    /// hinge's gross work and the largest kinetic energy, over dt. A
    /// first-order engine's energy error grows by a fixed fraction of the
    /// energy it moves per unit time and step size, so this stays put
    /// across scenarios and steps.
    pub fn per_step(&self, dt: f64) -> f64 {
        self.max_residual / (dt * self.gross_work.max(self.max_energy)).max(f64::MIN_POSITIVE)
    }
}

/// The times (s) at which the commanded α̇ jumps: the start and each
/// switch of the schedule.
fn command_jumps(scenario: &Scenario) -> Vec<f64> {
    std::iter::once(0.0)
        .chain(
            scenario
                .schedule()
                .switch_steps()
                .map(|step| step as f64 * scenario.dt),
        )
        .collect()
}

/// The torque check of `run` on `scenario`; `None` where the run reports
/// no torque.
pub fn torque_check(scenario: &Scenario, run: &dyn Recorded) -> Option<TorqueCheck> {
    // The run's own switches: a stage that ends when settled ended where
    // this run's heading settled.
    let replayed = scenario.replaying(run.switches());
    let schedule = replayed.schedule();
    let jumps = command_jumps(&replayed);
    // A run no longer than the settling is judged whole.
    let settling = |t: f64| {
        scenario.duration > SERVO_SETTLING
            && jumps.iter().any(|&j| t >= j && t < j + SERVO_SETTLING)
    };
    let mut check = TorqueCheck {
        max_difference: 0.0,
        settling_max_difference: 0.0,
        t_max: 0.0,
        max_torque: 0.0,
        max_torque_rate: 0.0,
        max_rate: 0.0,
    };
    let mut previous: Option<(f64, f64)> = None;
    let mut any = false;
    for s in run.samples() {
        let needed = sample_torque(&scenario.params, &schedule, scenario.dt, &s.state);
        check.max_torque = check.max_torque.max(needed.abs());
        check.max_rate = check.max_rate.max(motion_rate(&scenario.params, &s.state));
        if let Some((t0, tau0)) = previous {
            // A switch makes the needed torque jump between the sample
            // before it (the old law's last step) and the next: that is not
            // a rate, and would loosen the check over the whole run.
            let jumps_here = jumps[1..].iter().any(|&j| t0 <= j && j < s.state.t);
            if !jumps_here {
                let rate = ((needed - tau0) / (s.state.t - t0)).abs();
                check.max_torque_rate = check.max_torque_rate.max(rate);
            }
        }
        previous = Some((s.state.t, needed));
        if let Some(tau) = s.tau {
            any = true;
            let difference = (tau - needed).abs();
            // NaN propagates: `max` would drop it.
            if settling(s.state.t) {
                if difference > check.settling_max_difference || difference.is_nan() {
                    check.settling_max_difference = difference;
                }
            } else if difference > check.max_difference || difference.is_nan() {
                check.max_difference = difference;
                check.t_max = s.state.t;
            }
        }
    }
    any.then_some(check)
}

/// The work–energy balance of `run` on `scenario`, from its first sample
/// with a torque; `None` where it has fewer than three.
///
/// W is integrated by Simpson's rule over pairs of sample intervals, each
/// segment between the command's jumps on its own (a two-step switch makes
/// α̇ and τ jump, where a parabola through the samples would not hold), the
/// odd interval a segment may leave by the trapezoid rule; the residual is
/// checked at the end of each pair or interval. At 0.01 s samples the quadrature error is
/// far below any engine's: measured ≤ 5e-13 of max T on the reference at
/// 1 ms samples, 8.5e-6 per step at 0.01 s (the trapezoid rule alone left
/// 1.8e-5 of max T on `sine`).
pub fn work_energy(scenario: &Scenario, run: &dyn Recorded) -> Option<WorkEnergy> {
    struct Point {
        t: f64,
        energy: f64,
        power: f64,
    }
    // What the balance needs of each sample (24 bytes, against a sample's
    // 128), kept because Simpson's pairs are laid out between switches.
    let points: Vec<Point> = run
        .samples()
        .filter_map(|s| {
            s.tau.map(|tau| Point {
                t: s.state.t,
                energy: s.state.kinetic_energy(&scenario.params),
                power: tau * s.state.alpha,
            })
        })
        .collect();
    if points.len() < 3 {
        return None;
    }
    let energy0 = points[0].energy;
    let mut balance = WorkEnergy {
        max_residual: 0.0,
        t_max: points[0].t,
        max_energy: points.iter().map(|p| p.energy).fold(0.0, f64::max),
        gross_work: 0.0,
    };
    // Segments between switches. A switch on a sample time ends its
    // segment there, and that sample's power is the old law's (its torque
    // is that of the step before it); a switch between two samples leaves
    // the interval across it to the trapezoid rule, a jump inside it that
    // no rule through the samples resolves (validation only puts switches
    // on the step grid, the built-ins put them on the sample grid).
    // The run's own switches: a stage that ends when settled ended where
    // this run's heading settled.
    let replayed = scenario.replaying(run.switches());
    let jumps = command_jumps(&replayed);
    let tolerance = 1e-9 * scenario.sample;
    let mut segments: Vec<(usize, usize, bool)> = Vec::new();
    let mut start = 0;
    let mut starts_at_switch = false;
    for &j in &jumps[1..] {
        let Some(k) = points.iter().position(|p| p.t >= j - tolerance) else {
            break;
        };
        if k <= start {
            continue;
        }
        if (points[k].t - j).abs() <= tolerance {
            segments.push((start, k, starts_at_switch));
            (start, starts_at_switch) = (k, true);
        } else {
            segments.push((start, k - 1, starts_at_switch));
            segments.push((k - 1, k, false));
            (start, starts_at_switch) = (k, false);
        }
    }
    segments.push((start, points.len() - 1, starts_at_switch));
    let mut work = 0.0;
    let check = |work: f64, p: &Point, balance: &mut WorkEnergy| {
        let residual = (p.energy - energy0 - work).abs();
        if residual > balance.max_residual || residual.is_nan() {
            balance.max_residual = residual;
            balance.t_max = p.t;
        }
    };
    for (first, last, starts_at_switch) in segments {
        let mut i = first;
        // The first interval after a switch on a sample: the sample at the
        // switch carries the old law's power, so the new law's is taken
        // from the samples after it, by the quadratic through the next
        // three, h·(23p₁ − 16p₂ + 5p₃)/12, or by p₁ where there are fewer.
        if starts_at_switch && i < last {
            let h = points[i + 1].t - points[i].t;
            let (p1, p2, p3) = (i + 1, i + 2, i + 3);
            work += if p3 <= last {
                h / 12.0
                    * (23.0 * points[p1].power - 16.0 * points[p2].power + 5.0 * points[p3].power)
            } else {
                h * points[p1].power
            };
            balance.gross_work += h * points[p1].power.abs();
            check(work, &points[p1], &mut balance);
            i += 1;
        }
        while i < last {
            let (p0, p1) = (&points[i], &points[i + 1]);
            let h0 = p1.t - p0.t;
            if i + 2 <= last {
                let p2 = &points[i + 2];
                // Simpson's rule in its form for unequal halves: the last
                // sample interval of a run may be shorter.
                let h1 = p2.t - p1.t;
                let h = h0 + h1;
                work += h / 6.0
                    * ((2.0 - h1 / h0) * p0.power
                        + h * h / (h0 * h1) * p1.power
                        + (2.0 - h0 / h1) * p2.power);
                balance.gross_work += 0.5
                    * (h0 * (p0.power.abs() + p1.power.abs())
                        + h1 * (p1.power.abs() + p2.power.abs()));
                check(work, p2, &mut balance);
                i += 2;
            } else {
                work += 0.5 * h0 * (p0.power + p1.power);
                balance.gross_work += 0.5 * h0 * (p0.power.abs() + p1.power.abs());
                check(work, p1, &mut balance);
                i += 1;
            }
        }
    }
    Some(balance)
}
