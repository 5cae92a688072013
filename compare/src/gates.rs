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
    /// Largest |lateral slip| over dt·max|v|(|θ̇| + |α|): the slip of a
    /// velocity-level constraint in units of its first-order defect.
    LateralSlipRelative,
    /// |θ − θ_d| at the end of a closed-loop run whose reference settles
    /// within 0.02 rad of θ_d (rad).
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
            Quantity::LateralSlip => "max |lateral slip|",
            Quantity::LateralSlipRelative => "max |slip| / (dt·max|v|(|θ̇|+|α|))",
            Quantity::FinalHeadingError => "final |θ − θ_d|",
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

/// The agreement target of the engine issues for open-loop runs at
/// dt = 1e-3. Measured max: rapier 1.9e-4, rapier-impulse 1.5e-4 (sine),
/// ≤ 2.8e-4 on locked-c1-negative's 60 s.
const ENGINE_AGREEMENT: Gate = gate(
    Quantity::MomentumHeadingError,
    1e-3,
    "engine issues' target at dt = 1e-3; rapier measured ≤ 2.8e-4",
);

/// The wheel of both rapier variants is a velocity constraint met after
/// each of 4 substeps; the axis then turns by θ̇·dt/4 per substep, which
/// leaves a slip of c·dt·|v|(|θ̇| + |α|) with c = 1/2 derived for a locked
/// head and 0.500 measured; 0.11–0.16 with a moving head
/// (rapier_model/tests/diagnostics.rs). 0.55 allows for the maxima of slip
/// and scale not coinciding.
const RAPIER_SLIP: Gate = gate(
    Quantity::LateralSlipRelative,
    0.55,
    "velocity constraint's first-order defect: c = 1/2 derived, 0.500 measured",
);

/// Kinetic-energy drift with a locked head: measured 1.7e-5 (rapier,
/// locked), 3.2e-4 (rapier, locked-c1-negative, 60 s).
const RAPIER_ENERGY: Gate = gate(
    Quantity::EnergyDrift,
    1e-3,
    "measured ≤ 3.2e-4 (locked-c1-negative, 60 s)",
);

/// A closed loop whose reference settles must settle too: the band is the
/// settling band of the issue, 0.02 rad.
const SETTLES: Gate = gate(
    Quantity::FinalHeadingError,
    crate::claims::HEADING_BAND,
    "the settling band; applied where the reference settles",
);

const RAPIER: &[Gate] = &[
    ENGINE_AGREEMENT,
    RAPIER_SLIP,
    RAPIER_ENERGY,
    SETTLES,
    // The hinge is a generalized coordinate driven by a rigid velocity row:
    // only rounding is left, measured ≤ 2.8e-14 (two-step, 60 s).
    gate(
        Quantity::HingeError,
        1e-12,
        "rounding only: measured ≤ 2.8e-14",
    ),
];

const RAPIER_IMPULSE: &[Gate] = &[
    ENGINE_AGREEMENT,
    RAPIER_SLIP,
    RAPIER_ENERGY,
    SETTLES,
    // One PGS sweep per substep leaves one step's residual in the motor
    // row: measured ≤ 5.8e-6 (two-step), 3.3e-6 (heading-k10), 4e-9 (locked).
    gate(
        Quantity::HingeError,
        1.2e-5,
        "one step's PGS residual: measured ≤ 5.8e-6",
    ),
];

/// MuJoCo enforces the wheel's friction at the acceleration level without a
/// J̇q̇ term, so the turning constraint direction leaves a steady slip; with
/// solref's time constant at 2·dt it is about dt·|v|·|θ̇|: measured 0.950 of
/// dt·max|v|(|θ̇| + |α|) with the head locked, 0.21–0.27 with it moving
/// (mujoco_model/src/mjcf.rs).
const MUJOCO: &[Gate] = &[
    gate(
        Quantity::MomentumHeadingError,
        1e-3,
        "engine issues' target at dt = 1e-3; MuJoCo measured ≤ 4.8e-4",
    ),
    gate(
        Quantity::LateralSlipRelative,
        1.05,
        "acceleration-level friction, time constant 2·dt: measured 0.950",
    ),
    // Measured 2.5e-5 (locked), 1.6e-4 (locked-c1-negative, 60 s).
    gate(
        Quantity::EnergyDrift,
        1e-3,
        "measured ≤ 1.6e-4 (locked-c1-negative, 60 s)",
    ),
    SETTLES,
    // Position and velocity servos with gains from the hinge's effective
    // inertia over dt: second order in dt, measured ≤ 5.1e-5 (two-step).
    gate(
        Quantity::HingeError,
        1e-4,
        "servo lag, second order: measured ≤ 5.1e-5",
    ),
];

/// The gates for `engine`; empty for the reference, which is what the
/// others are measured against. They are stated for the built-ins' dt =
/// 1e-3; a run at another dt is judged by the same numbers.
pub fn gates_for(engine: &str) -> &'static [Gate] {
    match engine {
        "analytic" => RK4,
        "rapier" => RAPIER,
        "rapier-impulse" => RAPIER_IMPULSE,
        "mujoco" => MUJOCO,
        _ => &[],
    }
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
fn applies(
    g: &Gate,
    scenario: &Scenario,
    metrics: &EngineMetrics,
    reference_settles: bool,
) -> bool {
    match g.quantity {
        Quantity::EnergyDrift => metrics.energy_drift.is_some(),
        Quantity::FinalHeadingError => Kind::of(scenario) == Kind::ClosedLoop && reference_settles,
        _ => true,
    }
}

/// Applies every gate of `engine` to its metrics on `scenario`;
/// `amplification` is the scenario's measured A, for closed loops;
/// `reference` what the reference did: whether it settles, and the range
/// its J_LT, J_RW and θ sweep (a limit beyond that range cannot fail, and
/// the gate says so).
pub fn evaluate(
    engine: &str,
    scenario: &Scenario,
    metrics: &EngineMetrics,
    amplification: Option<f64>,
    reference: &ReferenceFacts,
) -> Vec<GateResult> {
    let reference_settles = reference.settles;
    gates_for(engine)
        .iter()
        .filter(|g| applies(g, scenario, metrics, reference_settles))
        .map(|g| {
            let value = value_of(g.quantity, metrics, crate::metrics::final_theta_d(&scenario.control));
            let (limit, basis) = match (g.quantity, Kind::of(scenario), amplification) {
                (Quantity::MomentumHeadingError, Kind::ClosedLoop, Some(a)) => {
                    let limit = g.limit * a;
                    let mut basis = format!("{} × measured amplification A = {a:.3e}", g.basis);
                    if limit >= reference.range {
                        basis.push_str(&format!(
                            "; exceeds the range the reference sweeps ({:.2e}), so it cannot fail here",
                            reference.range
                        ));
                    }
                    (limit, basis)
                }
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

fn value_of(quantity: Quantity, m: &EngineMetrics, theta_d: Option<f64>) -> f64 {
    match quantity {
        Quantity::MomentumHeadingError => m.max_abs_error.momentum_heading(),
        Quantity::LateralSlip => m.lateral_slip.max,
        Quantity::LateralSlipRelative => m.lateral_slip.max / m.slip_scale.max(f64::MIN_POSITIVE),
        Quantity::FinalHeadingError => match (m.outcomes, theta_d) {
            (Some(o), Some(d)) => (o.final_heading - d).abs(),
            _ => f64::NAN,
        },
        Quantity::HingeError => m.hinge_error.max,
        Quantity::EnergyDrift => m.energy_drift.unwrap_or(0.0),
    }
}
