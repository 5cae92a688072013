//! The pass/fail gates: one tolerance per scenario kind, engine and
//! quantity, each derived from a measurement named beside it. This is the
//! one place tolerances of the comparison live.
//!
//! Closed-loop scenarios scale the open-loop agreement limit by the
//! scenario's measured amplification A (see [`crate::sensitivity`]): an
//! engine whose open-loop error is ε differs from the reference by up to
//! about A·ε once the heading is fed back.

use models::Scenario;
use serde::Serialize;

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
    /// Largest |lateral slip| (m/s).
    LateralSlip,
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
            Quantity::LateralSlip => "max |lateral slip|",
            Quantity::HingeError => "max |hinge error|",
            Quantity::EnergyDrift => "max |ΔT|/T0",
        }
    }
}

/// A limit on one measured quantity, for open-loop scenarios.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gate {
    pub quantity: Quantity,
    pub limit: f64,
    /// The measurement the limit comes from.
    pub basis: &'static str,
}

/// A gate applied to a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GateResult {
    pub quantity: Quantity,
    pub value: f64,
    pub limit: f64,
    pub passed: bool,
    pub basis: String,
}

const fn gate(quantity: Quantity, limit: f64, basis: &'static str) -> Gate {
    Gate {
        quantity,
        limit,
        basis,
    }
}

/// RK4 at dt = 1e-3 against DOP853 at 1e-12: the foundation issue's 1e-9.
/// Measured at dt = 1e-3: 1.5e-14 (locked), 3.3e-14 (sine), 5.0e-14
/// (locked-c1-negative); fourth order (ratio 16 per halving of dt).
const RK4: &[Gate] = &[gate(
    Quantity::MomentumHeadingError,
    1e-9,
    "RK4 at dt = 1e-3: ≤ 5e-14 measured on the open-loop built-ins",
)];

/// The gates for `engine`; empty for the reference, which is what the
/// others are measured against.
pub fn gates_for(engine: &str) -> &'static [Gate] {
    match engine {
        "analytic" => RK4,
        _ => &[],
    }
}

/// Applies every gate of `engine` to its metrics on `scenario`;
/// `amplification` is the scenario's measured A, for closed loops.
pub fn evaluate(
    engine: &str,
    scenario: &Scenario,
    metrics: &EngineMetrics,
    amplification: Option<f64>,
) -> Vec<GateResult> {
    gates_for(engine)
        .iter()
        .map(|g| {
            let value = value_of(g.quantity, metrics);
            let (limit, basis) = match (g.quantity, Kind::of(scenario), amplification) {
                (Quantity::MomentumHeadingError, Kind::ClosedLoop, Some(a)) => (
                    g.limit * a,
                    format!("{} × measured amplification A = {a:.3e}", g.basis),
                ),
                _ => (g.limit, g.basis.to_string()),
            };
            GateResult {
                quantity: g.quantity,
                value,
                limit,
                // NaN fails: a comparison with NaN is false.
                passed: value <= limit,
                basis,
            }
        })
        .collect()
}

fn value_of(quantity: Quantity, m: &EngineMetrics) -> f64 {
    match quantity {
        Quantity::MomentumHeadingError => m.max_abs_error.momentum_heading(),
        Quantity::LateralSlip => m.lateral_slip.max,
        Quantity::HingeError => m.hinge_error.max,
        Quantity::EnergyDrift => m.energy_drift.unwrap_or(0.0),
    }
}
