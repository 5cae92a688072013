//! What an engine states of its own accuracy: the measured numbers its
//! gates are built from. Each engine crate declares its [`Accuracy`] once,
//! beside the model it measures, with the measurement that gave each
//! number; the comparison (`compare`) turns it into limits by one policy
//! for every engine.

/// One measured bound: the value a gate allows, and where it comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// The bound (in the unit of the quantity it bounds).
    pub limit: f64,
    /// The measurement or derivation behind it, for the report.
    pub basis: &'static str,
}

impl Measured {
    pub const fn new(limit: f64, basis: &'static str) -> Measured {
        Measured { limit, basis }
    }
}

/// The step the engines' absolute figures were measured at (s): the
/// built-ins' dt.
pub const STATED_DT: f64 = 1e-3;

/// An engine's measured accuracy at the built-ins' dt = 1e-3 s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accuracy {
    /// The step the absolute figures (`agreement`, `hinge_error`) hold at:
    /// [`STATED_DT`] for an engine's measured ones, which have no basis at
    /// another step (those in per-step units carry over); `None` for a
    /// limit that holds at any step (a user's own tolerance).
    pub stated_dt: Option<f64>,
    /// The figures were measured on the very scenario and dt they judge
    /// (a trajectory judged like an engine, `compare::like`): applied as
    /// they are, not scaled by the closed loop's amplification as a figure
    /// stated on the built-ins is.
    pub measured_on_scenario: bool,
    /// Largest max |ΔJ_LT| (kg·m/s), |ΔJ_RW| (kg·m²/s), |Δθ| (rad) against
    /// the reference in open loop, at the built-ins' dt and scales: the
    /// project's open-loop target. The agreement gate of an engine that
    /// states nothing else (a user's trajectory judged by one tolerance).
    pub agreement: Measured,
    /// The agreement in units that carry over between scenarios: the
    /// largest over q = J_LT, J_RW, θ of max |Δq| / (dt·Ω·V_q), V_q the
    /// total variation of q on the reference (Σ |Δq| between samples) and Ω
    /// its largest |θ̇| + |α| + |v|/a (1/s): a first-order engine's error
    /// per step, summed over how far q travels. Where stated it is the
    /// agreement gate, instead of `agreement`.
    pub agreement_relative: Option<Measured>,
    /// Largest of max |Δx|, |Δy| in open loop, over L·dt·Ω: L the
    /// reference's path length (m), Ω its largest |θ̇| + |α| + |v|/a (1/s).
    /// `None` (here and in `torque`, `work_energy`) where nothing is
    /// stated: a user's trajectory judged by one tolerance.
    pub position: Option<Measured>,
    /// Largest |lateral slip| over dt·max|v|(|θ̇| + |α|): the slip in units
    /// of a velocity-level constraint's first-order defect. `None` for
    /// engines that impose the constraint exactly.
    pub slip_relative: Option<Measured>,
    /// Largest |φ_engine − φ_commanded| (rad). `None` for engines that
    /// impose φ exactly.
    pub hinge_error: Option<Measured>,
    /// Largest |τ_engine − τ_needed| in units of a first-order torque
    /// defect (`compare::torque::TorqueCheck::per_step_change`): the engine's
    /// hinge torque against the torque the reduced model needs at the
    /// engine's own state (see `compare::torque`).
    pub torque: Option<Measured>,
    /// The engine reports as its τ the reduced model's own torque at its
    /// state (`Params::hinge_torque`), the very function the torque check
    /// evaluates: for it that check would compare a function with itself,
    /// so it is listed as not judged.
    pub own_torque: bool,
    /// Largest |T(t) − T(t₀) − ∫τ·α dt| over dt·max(gross work, max T)
    /// (1/s): the work–energy balance per step.
    pub work_energy: Option<Measured>,
    /// How the engine converges as dt → 0, for the gates that separate its
    /// model error from its step error. `None` for an engine whose error is
    /// at rounding level already (nothing to extrapolate).
    pub convergence: Option<Convergence>,
}

impl Accuracy {
    /// An accuracy that states the agreement bound and nothing else: only
    /// the agreement gate (and the settling gate every run has) applies.
    pub const fn agreement_only(agreement: Measured) -> Accuracy {
        Accuracy {
            stated_dt: None,
            measured_on_scenario: false,
            agreement,
            agreement_relative: None,
            position: None,
            slip_relative: None,
            hinge_error: None,
            torque: None,
            own_torque: false,
            work_energy: None,
            convergence: None,
        }
    }
}

/// An engine's convergence in dt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// The measured order p: the error falls as dt^p.
    pub order: u32,
    /// What the engine's model may differ from the reduced equations as
    /// dt → 0, in open loop: max |ΔJ_LT|, |ΔJ_RW|, |Δθ| of its trajectory
    /// extrapolated to dt → 0. Zero for a model whose equations are the
    /// paper's.
    pub model_error: Measured,
}
