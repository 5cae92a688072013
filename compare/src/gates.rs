//! The pass/fail gates, and the one policy that turns an engine's measured
//! [`Accuracy`] into limits.
//!
//! Every limit comes from the engine's own stated measurement (declared
//! once in the engine's crate) or from [`models::Settle`]'s band. The
//! policy is the same for every engine:
//! - open loop, the agreement limit is the engine's measured bound, in
//!   units that carry over between scenarios where the engine states one
//!   ([`Quantity::MomentumHeadingRelative`]: each quantity's error over
//!   dt·Ω times how far it travels), else absolute (a trajectory judged by
//!   one tolerance);
//! - closed loop, it is that bound scaled by the scenario's measured
//!   amplification A ([`crate::amplification`]): an engine whose open-loop
//!   error is ε differs from the reference by up to about A·ε once the
//!   heading is fed back;
//! - slip, hinge error and energy drift apply where the engine states them
//!   (energy only with a locked head);
//! - a closed loop whose reference settles must settle too;
//! - where the engine states its convergence, its model error (the
//!   trajectory extrapolated to dt → 0, [`crate::extrapolation`]) and its
//!   shadow windows' model error (the largest and the median window error
//!   extrapolated to dt → 0, [`crate::shadow`]) may not exceed the stated model error (× A
//!   for the trajectory in closed loop) plus [`EXTRAPOLATION_MARGIN`] times
//!   the extrapolation's own uncertainty plus [`EXTRAPOLATION_RESOLUTION`]
//!   times the error extrapolated away. These separate a wrong model from a
//!   coarse step, so they can fail where pointwise agreement cannot. The
//!   trajectory's is judged only in the asymptotic range; the windows', short
//!   enough to be amplified little, always;
//! - in closed loop, each outcome (final θ, final J_LT, final |φ̇|, J_RW's
//!   late amplitude, settling time) may differ from the reference's by at
//!   most [`OUTCOME_MARGIN`] × its own Richardson estimate of its step error
//!   at dt, where it converges steadily (else it is not judged and says so).
//!
//! Every result says whether it could have failed on this run
//! ([`GateResult::can_fail`]): a limit beyond the range the reference
//! sweeps, or an extrapolation outside the engine's asymptotic range,
//! passes whatever the engine does, and is reported as such.

use models::{Accuracy, Measured, Scenario};
use serde::Serialize;

use crate::extrapolation::{ModelError, Scalar};
use crate::metrics::EngineMetrics;

/// How many times the extrapolation's own uncertainty (its change when the
/// steps are halved) a model error may reach. A correct first-order engine
/// with a smooth error expansion sits at 4/3 (derived); measured 0.85–1.72
/// for both rapier engines over the built-ins, and 19 to 4e6 for the 2 %
/// parameter mutants of rapier. 3 stands 1.7× above the worst correct
/// engine and 6× below the weakest mutant.
pub const EXTRAPOLATION_MARGIN: f64 = 3.0;

/// The smallest fraction of the step error it removes that an
/// extrapolation resolves: below it, what is left is the engines' solver
/// residuals and rounding, not a model. Measured on the open-loop built-ins
/// for correct engines, extrapolated window error over the window error at
/// dt: ≤ 1.3e-4 (rapier-impulse, locked; its hinge residual is 4e-9 rad).
/// 1e-3 stands 7.7× above it; a mutant's error does not fall with dt, so
/// its ratio is near 1.
pub const EXTRAPOLATION_RESOLUTION: f64 = 1e-3;

/// Open-loop (locked, sine) or closed-loop (heading, two-step) scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    OpenLoop,
    ClosedLoop,
}

impl Kind {
    pub fn of(scenario: &Scenario) -> Kind {
        if scenario.control.is_closed_loop() {
            Kind::ClosedLoop
        } else {
            Kind::OpenLoop
        }
    }
}

/// What a gate limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Largest of max |ΔJ_LT|, |ΔJ_RW|, |Δθ| against the reference.
    MomentumHeadingError,
    /// Largest over q = J_LT, J_RW, θ of max |Δq| / (dt·Ω·V_q): V_q the
    /// reference's total variation of q, Ω its largest
    /// [`crate::scales::motion_rate`]; the agreement in units of a
    /// first-order engine's per-step defect, summed over q's travel.
    MomentumHeadingRelative,
    /// Largest of max |Δx|, |Δy| over L·dt·Ω, L the reference's path
    /// length and Ω its largest [`crate::scales::motion_rate`]: position
    /// relative to the distance travelled, per step (open loop).
    PositionError,
    /// Largest |lateral slip| over dt·max|v|(|θ̇| + |α|): the slip of a
    /// velocity-level constraint in units of its first-order defect.
    LateralSlipRelative,
    /// |θ − θ_d| at the end of a closed-loop run whose reference ends
    /// settled ([`models::Settle::DEFAULT`]) on θ_d (rad).
    FinalHeadingError,
    /// Largest |φ_engine − φ_commanded| (rad).
    HingeError,
    /// Largest |T − T₀|/T₀ with a locked head.
    EnergyDrift,
    /// Largest |τ_engine − τ_needed| in units of a first-order engine's
    /// torque defect (see [`crate::torque::TorqueCheck::per_step_change`]).
    TorqueError,
    /// Largest work–energy residual over dt·max(gross work, max T) (1/s).
    WorkEnergyResidual,
    /// max |ΔJ_LT|, |ΔJ_RW|, |Δθ| of the trajectory extrapolated to dt → 0.
    ModelError,
    /// The largest shadow-window error extrapolated to dt → 0.
    ShadowModelError,
    /// The median shadow-window error extrapolated to dt → 0: where the
    /// runs at dt, dt/2 and dt/4 part (a closed loop that amplifies their
    /// differences), the largest window falls in a different place in each
    /// and its extrapolation loses its footing; the median of the windows
    /// does not.
    ShadowMedianModelError,
    /// Closed-loop outcomes against the reference's, each within
    /// [`OUTCOME_MARGIN`] × its own Richardson estimate of its step error.
    FinalHeading,
    FinalJLt,
    FinalHingeRate,
    LateJRwAmplitude,
    SettlingTime,
}

impl Quantity {
    /// How tables name it.
    pub fn label(&self) -> &'static str {
        match self {
            Quantity::MomentumHeadingError => "max |ΔJ_LT|, |ΔJ_RW|, |Δθ|",
            Quantity::MomentumHeadingRelative => "max |Δq| / (dt·Ω·V_q), q = J_LT, J_RW, θ",
            Quantity::PositionError => "max |Δx|, |Δy| / (L·dt·max(|θ̇|+|α|+|v|/a))",
            Quantity::LateralSlipRelative => "max |slip| / (dt·max|v|(|θ̇|+|α|))",
            Quantity::FinalHeadingError => "final |θ − θ_d|",
            Quantity::HingeError => "max |hinge error|",
            Quantity::EnergyDrift => "max |ΔT|/T0",
            Quantity::TorqueError => "max |Δτ| / (dt·(max|τ̇| + max(|θ̇|+|α|+|v|/a)·max|τ|))",
            Quantity::WorkEnergyResidual => "max |ΔT − ∫τα dt| / (dt·max(∫|τα| dt, T))",
            Quantity::ModelError => "model error (dt → 0)",
            Quantity::ShadowModelError => "shadow window error (dt → 0)",
            Quantity::ShadowMedianModelError => "median shadow window error (dt → 0)",
            Quantity::FinalHeading => "|final θ − reference's|",
            Quantity::FinalJLt => "|final J_LT − reference's|",
            Quantity::FinalHingeRate => "|final |φ̇| − reference's|",
            Quantity::LateJRwAmplitude => "|late |J_RW| amplitude − reference's|",
            Quantity::SettlingTime => "|settling time − reference's|",
        }
    }
}

/// A limit on one measured quantity, before any scaling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gate {
    pub quantity: Quantity,
    pub bound: Measured,
}

/// The outcome gates, in table order, with the name each outcome has in
/// [`crate::metrics::Outcomes::named`].
const OUTCOMES: [Quantity; 5] = [
    Quantity::FinalHeading,
    Quantity::FinalJLt,
    Quantity::FinalHingeRate,
    Quantity::LateJRwAmplitude,
    Quantity::SettlingTime,
];

fn outcome_name(q: Quantity) -> &'static str {
    match q {
        Quantity::FinalHeading => "final_heading",
        Quantity::FinalJLt => "final_j_lt",
        Quantity::FinalHingeRate => "final_hinge_rate",
        Quantity::LateJRwAmplitude => "late_j_rw_amplitude",
        _ => "settling_time",
    }
}

/// How many times an outcome's own Richardson estimate of its step error
/// the outcome may differ from the reference's. A correct engine in its
/// asymptotic range sits at 1; measured 0.38–1.61 for rapier,
/// rapier-impulse and MuJoCo over the closed-loop built-ins where the
/// outcome converges steadily (final θ, final J_LT, final |φ̇|, J_RW's late
/// amplitude), and 3.2 to 200 for 2 % and 5 % mutants of I_h. 3 stands
/// 1.9× above the worst correct engine.
pub const OUTCOME_MARGIN: f64 = 3.0;

const OUTCOME: Measured = Measured::new(
    OUTCOME_MARGIN,
    "× the outcome's own Richardson estimate of its step error at dt",
);

/// A closed loop whose reference settles must settle too.
const SETTLES: Measured = Measured::new(
    models::Settle::DEFAULT.band,
    "the settling band; applied where the reference ends settled",
);

/// The gates an engine of this accuracy is judged by, in table order.
pub fn gates_for(accuracy: &Accuracy) -> Vec<Gate> {
    let gate = |quantity, bound: Option<Measured>| bound.map(|bound| Gate { quantity, bound });
    let model = accuracy.convergence.map(|c| c.model_error);
    [
        gate(Quantity::MomentumHeadingError, Some(accuracy.agreement)),
        gate(
            Quantity::MomentumHeadingRelative,
            accuracy.agreement_relative,
        ),
        gate(Quantity::PositionError, accuracy.position),
        gate(Quantity::ModelError, model),
        gate(Quantity::ShadowModelError, model),
        gate(Quantity::ShadowMedianModelError, model),
        gate(Quantity::LateralSlipRelative, accuracy.slip_relative),
        gate(Quantity::EnergyDrift, accuracy.energy_drift),
        gate(Quantity::TorqueError, accuracy.torque),
        gate(Quantity::WorkEnergyResidual, accuracy.work_energy),
        gate(Quantity::FinalHeadingError, Some(SETTLES)),
        gate(Quantity::HingeError, accuracy.hinge_error),
    ]
    .into_iter()
    .chain(accuracy.convergence.into_iter().flat_map(|_| {
        OUTCOMES.map(|q| {
            Some(Gate {
                quantity: q,
                bound: OUTCOME,
            })
        })
    }))
    .flatten()
    .collect()
}

/// A gate applied to a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GateResult {
    pub quantity: Quantity,
    pub value: f64,
    pub limit: f64,
    pub passed: bool,
    /// Where the limit comes from; says why when the gate cannot fail here.
    pub basis: String,
    /// Whether an engine that follows the reference's kind of motion could
    /// fail this gate on this run: false where the limit exceeds the range
    /// the reference sweeps (only an engine that leaves that range entirely
    /// fails), or where an extrapolation is outside the asymptotic range
    /// (not judged: the gate passes and says why).
    pub can_fail: bool,
}

/// What the gates need to know of the reference run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceFacts {
    /// It ends within the settling band of the final θ_d.
    pub settles: bool,
    /// The largest of the ranges (max − min) of J_LT, J_RW and θ.
    pub range: f64,
    /// The ranges of J_LT, J_RW and θ, one by one.
    pub ranges: [f64; 3],
    /// The total variations of J_LT, J_RW and θ (Σ |Δq| between samples).
    pub variation: [f64; 3],
    /// The distance T travels (m).
    pub path_length: f64,
    /// The largest [`crate::scales::motion_rate`] over the run (1/s).
    pub motion_rate: f64,
}

/// One closed-loop outcome at dt, dt/2, dt/4 beside the reference's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OutcomeConvergence {
    pub name: &'static str,
    pub reference: f64,
    pub convergence: Scalar,
}

/// What the runs at dt/2 and dt/4 showed, for the convergence gates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Refinement {
    /// The trajectory extrapolated to dt → 0.
    pub trajectory: ModelError,
    /// The largest shadow-window error at dt, dt/2, dt/4, extrapolated.
    pub shadow: Scalar,
    /// The median shadow-window error at dt, dt/2, dt/4, extrapolated.
    pub shadow_median: Scalar,
    /// The closed-loop outcomes, where the engine and the reference have
    /// them (settling time only where all settle).
    pub outcomes: Vec<OutcomeConvergence>,
}

/// What a run offers the gates beyond its metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evidence<'a> {
    pub metrics: &'a EngineMetrics,
    /// The scenario's measured amplification A, for closed loops.
    pub amplification: Option<f64>,
    pub reference: &'a ReferenceFacts,
    /// `None` where the engine was not run at dt/2 and dt/4.
    pub refinement: Option<&'a Refinement>,
}

/// Whether a gate applies to this run: energy only with a locked head, the
/// final heading only in closed loops whose reference settles, the
/// convergence gates only where the refinement runs were made; the
/// agreement in open loop in units that carry over where the engine states
/// them, else (and in closed loop always) absolute × A.
///
/// Why not the relative agreement × A in closed loop: it is so loose that
/// no closed-loop gate could fail. Measured on rapier and rapier-impulse,
/// correct engines sit at 1e-5 to 1.4e-3 of that limit on the closed-loop
/// built-ins and 8 random heading scenarios, and every one of those limits
/// exceeds the range its quantities sweep; the absolute target × A can
/// fail on heading-k5 and the random heading runs in the paper's regime.
fn applies(g: &Gate, scenario: &Scenario, e: &Evidence, relative_agreement: bool) -> bool {
    let open = Kind::of(scenario) == Kind::OpenLoop;
    match g.quantity {
        Quantity::MomentumHeadingRelative => open,
        Quantity::MomentumHeadingError => !(open && relative_agreement),
        Quantity::EnergyDrift => e.metrics.energy_drift.is_some(),
        Quantity::PositionError => Kind::of(scenario) == Kind::OpenLoop,
        Quantity::TorqueError => e.metrics.torque.is_some(),
        Quantity::WorkEnergyResidual => e.metrics.work_energy.is_some(),
        Quantity::FinalHeadingError => {
            Kind::of(scenario) == Kind::ClosedLoop && e.reference.settles
        }
        Quantity::ModelError | Quantity::ShadowModelError | Quantity::ShadowMedianModelError => {
            e.refinement.is_some()
        }
        q if OUTCOMES.contains(&q) => e
            .refinement
            .is_some_and(|r| r.outcomes.iter().any(|o| o.name == outcome_name(q))),
        _ => true,
    }
}

/// Applies the gates of an engine of `accuracy` to the evidence of its run
/// of `scenario`.
pub fn evaluate(accuracy: &Accuracy, scenario: &Scenario, e: &Evidence) -> Vec<GateResult> {
    let relative = accuracy.agreement_relative.is_some();
    gates_for(accuracy)
        .iter()
        .filter(|g| applies(g, scenario, e, relative))
        .map(|g| judge(g, scenario, e))
        .collect()
}

fn judge(g: &Gate, scenario: &Scenario, e: &Evidence) -> GateResult {
    let closed = Kind::of(scenario) == Kind::ClosedLoop;
    let amplified = |limit: f64, basis: &mut String| match (closed, e.amplification) {
        (true, Some(a)) => {
            basis.push_str(&format!(" × measured amplification A = {a:.3e}"));
            limit * a
        }
        _ => limit,
    };
    let mut basis = g.bound.basis.to_string();
    let mut can_fail = true;
    // Outside the asymptotic range there is no model error to judge.
    let mut judged = true;
    let (value, limit) = match g.quantity {
        Quantity::MomentumHeadingError => (
            e.metrics.max_abs_error.momentum_heading(),
            amplified(g.bound.limit, &mut basis),
        ),
        Quantity::MomentumHeadingRelative => {
            let q = &e.metrics.max_abs_error;
            let errors = [q.j_lt, q.j_rw, q.theta];
            let scales = relative_scales(scenario, e.reference);
            // NaN propagates: `f64::max` would drop it.
            let value = errors
                .iter()
                .zip(&scales)
                .map(|(d, s)| d / s.max(f64::MIN_POSITIVE))
                .fold(0.0, |m, v| if v.is_nan() || v > m { v } else { m });
            // Open loop only ([`applies`]): no amplification.
            let limit = g.bound.limit;
            basis.push_str(&format!(
                "; max |ΔJ_LT|, |ΔJ_RW|, |Δθ| {:.2e}, {:.2e}, {:.2e} against dt·Ω·V {:.2e}, {:.2e}, {:.2e}",
                errors[0], errors[1], errors[2], scales[0], scales[1], scales[2]
            ));
            // It can fail only where some quantity's own limit lies inside
            // the range that quantity sweeps.
            let ranges = e.reference.ranges;
            if !scales.iter().zip(&ranges).any(|(s, r)| limit * s < *r) {
                can_fail = false;
                basis.push_str(&format!(
                    "; the limit exceeds the range each quantity sweeps ({:.2e}, {:.2e}, {:.2e}), so it cannot fail here",
                    ranges[0], ranges[1], ranges[2]
                ));
            }
            (value, limit)
        }
        Quantity::PositionError => {
            let q = &e.metrics.max_abs_error;
            let scale = e.reference.path_length * scenario.dt * e.reference.motion_rate;
            basis.push_str(&format!(
                "; max |Δx|, |Δy| {:.2e} m over a path of {:.3} m",
                q.x.max(q.y),
                e.reference.path_length
            ));
            (q.x.max(q.y) / scale.max(f64::MIN_POSITIVE), g.bound.limit)
        }
        Quantity::ModelError => {
            let m = &e
                .refinement
                .expect("applies only with a refinement")
                .trajectory;
            let stated = amplified(g.bound.limit, &mut basis);
            basis.push_str(&format!(
                " + {EXTRAPOLATION_MARGIN} × the extrapolation's uncertainty {:.2e} + {EXTRAPOLATION_RESOLUTION} × the step error {:.2e}",
                m.uncertainty, m.step_error
            ));
            let limit = stated
                + EXTRAPOLATION_MARGIN * m.uncertainty
                + EXTRAPOLATION_RESOLUTION * m.step_error;
            match m.model_error {
                Some(v) => (v, limit),
                None => {
                    can_fail = false;
                    judged = false;
                    basis = not_asymptotic(m.ratio, m.order);
                    (m.step_error, limit)
                }
            }
        }
        Quantity::ShadowModelError | Quantity::ShadowMedianModelError => {
            let r = e.refinement.expect("applies only with a refinement");
            let s = match g.quantity {
                Quantity::ShadowModelError => &r.shadow,
                _ => &r.shadow_median,
            };
            basis.push_str(&format!(
                " + {EXTRAPOLATION_MARGIN} × the extrapolation's uncertainty {:.2e} + {EXTRAPOLATION_RESOLUTION} × the window error {:.2e}",
                s.uncertainty, s.values[0]
            ));
            let limit = g.bound.limit
                + EXTRAPOLATION_MARGIN * s.uncertainty
                + EXTRAPOLATION_RESOLUTION * s.values[0];
            // Judged in and out of the asymptotic range: where the window
            // errors do not fall steadily the uncertainty is large and the
            // limit with it; where they do not fall at all (a wrong model)
            // the uncertainty is small and the extrapolated value is the
            // window error itself.
            if !s.asymptotic {
                basis.push_str(&format!(
                    "; outside the asymptotic range (ratio {:.2})",
                    s.ratio
                ));
            }
            (s.extrapolated.abs(), limit)
        }
        Quantity::LateralSlipRelative => (
            e.metrics.lateral_slip.max / e.metrics.slip_scale.max(f64::MIN_POSITIVE),
            g.bound.limit,
        ),
        Quantity::FinalHeadingError => (
            match (e.metrics.outcomes, scenario.control.final_theta_d()) {
                (Some(o), Some(d)) => (o.final_heading - d).abs(),
                _ => f64::NAN,
            },
            g.bound.limit,
        ),
        Quantity::HingeError => (e.metrics.hinge_error.max, g.bound.limit),
        q @ (Quantity::FinalHeading
        | Quantity::FinalJLt
        | Quantity::FinalHingeRate
        | Quantity::LateJRwAmplitude
        | Quantity::SettlingTime) => {
            let o = e
                .refinement
                .and_then(|r| r.outcomes.iter().find(|o| o.name == outcome_name(q)))
                .expect("applies only where the outcome was measured");
            let c = &o.convergence;
            let estimate = (c.values[0] - c.extrapolated).abs();
            basis = format!(
                "{OUTCOME_MARGIN} × the Richardson estimate {estimate:.2e} of its step error (values at dt, dt/2, dt/4: {:.4e}, {:.4e}, {:.4e})",
                c.values[0], c.values[1], c.values[2]
            );
            if !c.asymptotic {
                can_fail = false;
                judged = false;
                basis = format!(
                    "does not converge steadily: the differences at dt, dt/2, dt/4 fall by {:.2}, so not judged",
                    c.ratio
                );
            }
            ((c.values[0] - o.reference).abs(), g.bound.limit * estimate)
        }
        Quantity::EnergyDrift => (e.metrics.energy_drift.unwrap_or(0.0), g.bound.limit),
        Quantity::TorqueError => {
            let t = e.metrics.torque.expect("applies only with a torque");
            basis.push_str(&format!(
                "; max |Δτ| {:.2e} N·m of max |τ| {:.2e} outside the servos' settling ({:.2e} within it)",
                t.max_difference, t.max_torque, t.settling_max_difference
            ));
            (t.per_step_change(scenario.dt), g.bound.limit)
        }
        Quantity::WorkEnergyResidual => {
            let w = e.metrics.work_energy.expect("applies only with a torque");
            basis.push_str(&format!(
                "; max residual {:.2e} J of max T {:.2e} J",
                w.max_residual, w.max_energy
            ));
            (w.per_step(scenario.dt), g.bound.limit)
        }
    };
    let bounded_by_range = matches!(
        g.quantity,
        Quantity::MomentumHeadingError
            | Quantity::ModelError
            | Quantity::ShadowModelError
            | Quantity::ShadowMedianModelError
    );
    if can_fail && bounded_by_range && limit >= e.reference.range {
        can_fail = false;
        basis.push_str(&format!(
            "; exceeds the range the reference sweeps ({:.2e}), so it cannot fail here",
            e.reference.range
        ));
    }
    GateResult {
        quantity: g.quantity,
        value,
        limit,
        // NaN fails: a comparison with NaN is false. A limit beyond the
        // reference's range is still applied (an engine far off fails it),
        // only it cannot tell a near miss.
        passed: !judged || value <= limit,
        basis,
        can_fail,
    }
}

/// dt·Ω·V_q for q = J_LT, J_RW, θ: what a first-order engine's error in q
/// grows to, per unit of the relative agreement bound; each at least
/// [`STILL_QUANTITY`] × the largest of the three.
fn relative_scales(scenario: &Scenario, reference: &ReferenceFacts) -> [f64; 3] {
    let scales = reference
        .variation
        .map(|v| scenario.dt * reference.motion_rate * v);
    let largest = scales.into_iter().fold(0.0, f64::max);
    scales.map(|s| s.max(STILL_QUANTITY * largest))
}

/// The smallest scale of one quantity in the relative agreement, as a
/// fraction of the largest of J_LT's, J_RW's and θ's: a quantity the
/// reference leaves (nearly) still, as θ on a straight run, would otherwise
/// be judged against a vanishing scale, and rounding would fail it. Below
/// every ratio measured (the smallest, 0.07, on a random locked run), so it
/// changes no measured value.
const STILL_QUANTITY: f64 = 1e-2;

fn not_asymptotic(ratio: f64, order: u32) -> String {
    format!(
        "not in the asymptotic range: the differences at dt, dt/2, dt/4 fall by {ratio:.2}, not {} ± 30 %, so no model error is given",
        2u32.pow(order)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use models::Convergence;

    const EXACT: Accuracy = Accuracy::agreement_only(Measured::new(1e-9, "test"));

    #[test]
    fn a_quantity_the_reference_leaves_still_keeps_a_scale() {
        // θ constant on a straight run: its scale is a hundredth of the
        // largest, not zero, so rounding in θ cannot fail the gate.
        let facts = ReferenceFacts {
            settles: false,
            range: 1.0,
            ranges: [1.0, 0.5, 0.0],
            variation: [2.0, 1.0, 0.0],
            path_length: 1.0,
            motion_rate: 0.5,
        };
        let scenario = models::builtin("locked").unwrap();
        let s = relative_scales(&scenario, &facts);
        let dt = scenario.dt;
        assert_eq!(s[0], dt * 0.5 * 2.0);
        assert_eq!(s[1], dt * 0.5 * 1.0);
        assert_eq!(s[2], STILL_QUANTITY * s[0]);
    }

    #[test]
    fn every_engine_gets_agreement_and_settling_gates() {
        let quantities: Vec<Quantity> = gates_for(&EXACT).iter().map(|g| g.quantity).collect();
        assert_eq!(
            quantities,
            [Quantity::MomentumHeadingError, Quantity::FinalHeadingError]
        );
        let full = Accuracy {
            position: Some(Measured::new(0.5, "p")),
            torque: Some(Measured::new(2.0, "t")),
            work_energy: Some(Measured::new(3.0, "w")),
            slip_relative: Some(Measured::new(0.5, "s")),
            energy_drift: Some(Measured::new(1e-3, "e")),
            hinge_error: Some(Measured::new(1e-4, "h")),
            convergence: Some(Convergence {
                order: 1,
                model_error: Measured::new(0.0, "m"),
            }),
            ..EXACT
        };
        assert_eq!(gates_for(&full).len(), 16);
    }
}
