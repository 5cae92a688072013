//! The pass/fail gates, and the one policy that turns an engine's measured
//! [`Accuracy`] into limits.
//!
//! Every limit comes from the engine's own stated measurement (declared
//! once in the engine's crate) or from a band of [`crate::bands`]. The
//! policy is the same for every engine:
//! - open loop, the agreement limit is the engine's measured bound;
//! - closed loop, it is that bound scaled by the scenario's measured
//!   amplification A ([`crate::amplification`]): an engine whose open-loop
//!   error is ε differs from the reference by up to about A·ε once the
//!   heading is fed back. Where A·ε exceeds the range the reference sweeps,
//!   the gate cannot fail, and says so;
//! - slip, hinge error and energy drift apply where the engine states them
//!   (energy only with a locked head);
//! - a closed loop whose reference settles must settle too.

use models::{Accuracy, Measured, Scenario};
use serde::Serialize;

use crate::bands::HEADING_BAND;
use crate::metrics::EngineMetrics;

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
    /// Largest |lateral slip| over dt·max|v|(|θ̇| + |α|): the slip of a
    /// velocity-level constraint in units of its first-order defect.
    LateralSlipRelative,
    /// |θ − θ_d| at the end of a closed-loop run whose reference settles
    /// within [`HEADING_BAND`] of θ_d (rad).
    FinalHeadingError,
    /// Largest |φ_engine − φ_commanded| (rad).
    HingeError,
    /// Largest |T − T₀|/T₀ with a locked head.
    EnergyDrift,
}

impl Quantity {
    /// How tables name it.
    pub fn label(&self) -> &'static str {
        match self {
            Quantity::MomentumHeadingError => "max |ΔJ_LT|, |ΔJ_RW|, |Δθ|",
            Quantity::LateralSlipRelative => "max |slip| / (dt·max|v|(|θ̇|+|α|))",
            Quantity::FinalHeadingError => "final |θ − θ_d|",
            Quantity::HingeError => "max |hinge error|",
            Quantity::EnergyDrift => "max |ΔT|/T0",
        }
    }
}

/// A limit on one measured quantity, before any scaling by A.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gate {
    pub quantity: Quantity,
    pub bound: Measured,
}

/// A closed loop whose reference settles must settle too.
const SETTLES: Measured = Measured::new(
    HEADING_BAND,
    "the settling band; applied where the reference settles",
);

/// The gates an engine of this accuracy is judged by, in table order.
pub fn gates_for(accuracy: &Accuracy) -> Vec<Gate> {
    let gate = |quantity, bound: Option<Measured>| bound.map(|bound| Gate { quantity, bound });
    [
        gate(Quantity::MomentumHeadingError, Some(accuracy.agreement)),
        gate(Quantity::LateralSlipRelative, accuracy.slip_relative),
        gate(Quantity::EnergyDrift, accuracy.energy_drift),
        gate(Quantity::FinalHeadingError, Some(SETTLES)),
        gate(Quantity::HingeError, accuracy.hinge_error),
    ]
    .into_iter()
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
    /// Where the limit comes from; says so when the gate cannot fail here.
    pub basis: String,
    /// The limit is beyond anything the run could show: the gate passes
    /// whatever the engine does, and is reported as such.
    pub vacuous: bool,
}

/// What the gates need to know of the reference run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceFacts {
    /// It ends within the settling band of the final θ_d.
    pub settles: bool,
    /// The largest of the ranges (max − min) of J_LT, J_RW and θ.
    pub range: f64,
}

/// Whether a gate applies to this run: energy only with a locked head,
/// the final heading only in closed loops whose reference settles.
fn applies(g: &Gate, scenario: &Scenario, metrics: &EngineMetrics, facts: &ReferenceFacts) -> bool {
    match g.quantity {
        Quantity::EnergyDrift => metrics.energy_drift.is_some(),
        Quantity::FinalHeadingError => Kind::of(scenario) == Kind::ClosedLoop && facts.settles,
        _ => true,
    }
}

/// Applies the gates of an engine of `accuracy` to its metrics on
/// `scenario`; `amplification` is the scenario's measured A, for closed
/// loops; `reference` what the reference did.
pub fn evaluate(
    accuracy: &Accuracy,
    scenario: &Scenario,
    metrics: &EngineMetrics,
    amplification: Option<f64>,
    reference: &ReferenceFacts,
) -> Vec<GateResult> {
    let theta_d = scenario.control.final_theta_d();
    gates_for(accuracy)
        .iter()
        .filter(|g| applies(g, scenario, metrics, reference))
        .map(|g| {
            let value = value_of(g.quantity, metrics, theta_d);
            let (limit, mut basis) = (g.bound.limit, g.bound.basis.to_string());
            let mut vacuous = false;
            let limit = match (g.quantity, Kind::of(scenario), amplification) {
                (Quantity::MomentumHeadingError, Kind::ClosedLoop, Some(a)) => {
                    let scaled = limit * a;
                    basis.push_str(&format!(" × measured amplification A = {a:.3e}"));
                    if scaled >= reference.range {
                        vacuous = true;
                        basis.push_str(&format!(
                            "; exceeds the range the reference sweeps ({:.2e}), so it cannot fail here",
                            reference.range
                        ));
                    }
                    scaled
                }
                _ => limit,
            };
            GateResult {
                quantity: g.quantity,
                value,
                limit,
                // NaN fails: a comparison with NaN is false.
                passed: value <= limit,
                basis,
                vacuous,
            }
        })
        .collect()
}

fn value_of(quantity: Quantity, m: &EngineMetrics, theta_d: Option<f64>) -> f64 {
    match quantity {
        Quantity::MomentumHeadingError => m.max_abs_error.momentum_heading(),
        Quantity::LateralSlipRelative => m.lateral_slip.max / m.slip_scale.max(f64::MIN_POSITIVE),
        Quantity::FinalHeadingError => match (m.outcomes, theta_d) {
            (Some(o), Some(d)) => (o.final_heading - d).abs(),
            _ => f64::NAN,
        },
        Quantity::HingeError => m.hinge_error.max,
        Quantity::EnergyDrift => m.energy_drift.unwrap_or(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXACT: Accuracy = Accuracy {
        agreement: Measured::new(1e-9, "test"),
        slip_relative: None,
        energy_drift: None,
        hinge_error: None,
    };

    #[test]
    fn every_engine_gets_agreement_and_settling_gates() {
        let quantities: Vec<Quantity> = gates_for(&EXACT).iter().map(|g| g.quantity).collect();
        assert_eq!(
            quantities,
            [Quantity::MomentumHeadingError, Quantity::FinalHeadingError]
        );
        let full = Accuracy {
            slip_relative: Some(Measured::new(0.5, "s")),
            energy_drift: Some(Measured::new(1e-3, "e")),
            hinge_error: Some(Measured::new(1e-4, "h")),
            ..EXACT
        };
        assert_eq!(gates_for(&full).len(), 5);
    }
}
