//! The checks applied to a run, and the one policy that turns an engine's
//! measured [`Accuracy`] into limits.
//!
//! Checks come in two families ([`Family`]):
//! - **correctness**: whether the engine's landfish is the paper's. Their
//!   limits come from the run itself: what remains as dt → 0 (the
//!   trajectory's model error, the shadow windows' and the closed-loop
//!   outcomes' extrapolations, each with its uncertainty from the engine's
//!   own runs at dt, dt/2 and dt/4), or, for an engine at rounding level
//!   and for a trajectory judged by one tolerance, the agreement it claims.
//!   A failure means the engine's landfish is not the paper's (exit 3);
//! - **accuracy at this dt**: the agreement, position, slip, hinge, torque
//!   and work–energy figures against what the engine states of itself
//!   (measured on the built-ins at dt = 1e-3). A step error larger than on
//!   the built-ins is not a wrong landfish, so these are numbers, not
//!   verdicts, unless the user holds the engine to them
//!   ([`Policy::hold_accuracy`]); a trajectory judged `--like` an engine is
//!   held to them.
//!
//! The limits:
//! - open loop, the agreement limit is the engine's measured bound, in
//!   units that carry over between scenarios where the engine states one
//!   ([`Quantity::MomentumHeadingRelative`]: each quantity's error over
//!   dt·Ω times how far it travels), else absolute (a trajectory judged by
//!   one tolerance);
//! - closed loop, it is that bound scaled by the scenario's measured
//!   amplification A ([`crate::amplification`]): an engine whose open-loop
//!   error is ε differs from the reference by up to about A·ε once the
//!   heading is fed back;
//! - a closed loop whose reference settles must settle too;
//! - where the engine states its convergence, its model error (the
//!   trajectory extrapolated to dt → 0, [`crate::extrapolation`]) and its
//!   shadow windows' model error (the largest and the median window error
//!   extrapolated to dt → 0, [`crate::shadow`]) may not exceed the stated model error (× A
//!   for a whole run's trajectory in closed loop) plus [`EXTRAPOLATION_MARGIN`] times
//!   the extrapolation's own uncertainty plus [`EXTRAPOLATION_RESOLUTION`]
//!   (the windows: [`WINDOW_RESOLUTION`]) times the error extrapolated
//!   away. These separate a wrong model from a
//!   coarse step. The trajectory's is judged only in the asymptotic range;
//!   the windows', short enough to be amplified little, always. A closed
//!   loop is refined by default over windows restarted at the reference's
//!   state ([`crate::restarted`]): the trajectory and the windows are then
//!   those of the restarted runs, which the loop cannot part, and its
//!   stated model error is not scaled by A;
//! - in closed loop refined over whole runs, each outcome (final θ, final
//!   J_LT, final |φ̇|, J_RW's late amplitude, settling time) may differ
//!   from the reference's by at most [`OUTCOME_MARGIN`] × its own
//!   Richardson estimate of its step error at dt, where it converges
//!   steadily; refined over restarted windows, which have no whole run's
//!   outcome, they are not judged.
//!
//! A check that cannot be made is *not judged* and says why
//! ([`GateResult::not_judged`]): an extrapolation outside the asymptotic
//! range, no runs at dt/2 and dt/4 (a trajectory made elsewhere, or a
//! comparison made without them), a column the run lacks, a limit wider
//! than the range the reference sweeps (it could not fail). It never counts
//! as a pass.

use models::{Accuracy, Measured, Scenario};
use serde::{Deserialize, Serialize};

use crate::extrapolation::{Levels, ModelError, Scalar};
use crate::metrics::{EngineMetrics, Outcome};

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

/// [`EXTRAPOLATION_RESOLUTION`] for the shadow windows' extrapolations: a
/// largest or a median window error is a maximum or a median over windows,
/// and over time within each, whose location moves with the step, so it is
/// rougher in dt than a trajectory, and its extrapolation leaves more
/// behind. Measured on the calibration seeds 0–59 of the random family
/// (`landfish calibrate --set calibration`; never on validation seeds): the
/// fraction of the window error a correct engine's extrapolation leaves
/// beyond its stated model error and 3 × its uncertainty is at most 1.25e-2
/// (rapier-impulse, `family-heading-27`, the median window), 2.2e-3
/// (rapier, `family-heading-3`, median), 1.8e-3 (rapier-impulse,
/// `family-locked-c1-positive-12`, largest window). 0.04 stands 3.2× above
/// the worst; a mutant's window error does not fall with dt, so its
/// fraction is near 1.
pub const WINDOW_RESOLUTION: f64 = 0.04;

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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
    /// Whether the quantity is an error per step: its value is an error
    /// divided by dt (and by rates and lengths of the reference), so the
    /// same error reads twice the value at half the step.
    pub fn per_step(&self) -> bool {
        matches!(
            self,
            Quantity::MomentumHeadingRelative
                | Quantity::PositionError
                | Quantity::LateralSlipRelative
                | Quantity::TorqueError
                | Quantity::WorkEnergyResidual
        )
    }

    /// How tables name it.
    pub fn label(&self) -> &'static str {
        match self {
            Quantity::MomentumHeadingError => "max |ΔJ_LT|, |ΔJ_RW|, |Δθ|",
            Quantity::MomentumHeadingRelative => "max |Δq| / (dt·Ω·V_q), q = J_LT, J_RW, θ",
            Quantity::PositionError => "max |Δx|, |Δy| / (L·dt·max(|θ̇|+|α|+|v|/a))",
            Quantity::LateralSlipRelative => "max |slip| / (dt·max|v|(|θ̇|+|α|))",
            Quantity::FinalHeadingError => "final |θ − θ_d|",
            Quantity::HingeError => "max |hinge error|",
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

    /// Its name in a verdict line: the serialised name in words.
    pub fn name(&self) -> &'static str {
        match self {
            Quantity::MomentumHeadingError => "agreement",
            Quantity::MomentumHeadingRelative => "relative agreement",
            Quantity::PositionError => "position",
            Quantity::LateralSlipRelative => "lateral slip",
            Quantity::FinalHeadingError => "final heading error",
            Quantity::HingeError => "hinge error",
            Quantity::TorqueError => "torque",
            Quantity::WorkEnergyResidual => "work–energy residual",
            Quantity::ModelError => "model error",
            Quantity::ShadowModelError => "shadow window model error",
            Quantity::ShadowMedianModelError => "median shadow window model error",
            Quantity::FinalHeading => "final heading",
            Quantity::FinalJLt => "final J_LT",
            Quantity::FinalHingeRate => "final hinge rate",
            Quantity::LateJRwAmplitude => "late J_RW amplitude",
            Quantity::SettlingTime => "settling time",
        }
    }
}

/// Which question a check answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Whether the engine's landfish is the paper's: a limit the run itself
    /// sets (its refinement), a user's own tolerance, or the agreement of an
    /// engine at rounding level. A failure is a disagreement.
    Correctness,
    /// How accurate the engine is at this dt against what it states of
    /// itself on the built-ins: a figure, binding only where the engine is
    /// held to it ([`Policy::hold_accuracy`]).
    Accuracy,
}

/// A limit on one measured quantity, before any scaling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gate {
    pub quantity: Quantity,
    pub bound: Measured,
    pub family: Family,
}

/// The outcome gates, in table order.
const OUTCOMES: [Quantity; 5] = [
    Quantity::FinalHeading,
    Quantity::FinalJLt,
    Quantity::FinalHingeRate,
    Quantity::LateJRwAmplitude,
    Quantity::SettlingTime,
];

/// The outcome an outcome gate limits.
fn outcome_of(q: Quantity) -> Outcome {
    match q {
        Quantity::FinalHeading => Outcome::FinalHeading,
        Quantity::FinalJLt => Outcome::FinalJLt,
        Quantity::FinalHingeRate => Outcome::FinalHingeRate,
        Quantity::LateJRwAmplitude => Outcome::LateJRwAmplitude,
        _ => Outcome::SettlingTime,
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
///
/// The agreement is a correctness check only for an engine that states no
/// convergence: one at rounding level (RK4), whose claim is that it *is*
/// the reduced model, or a trajectory judged by the user's own tolerance.
/// For an engine with a step error it is that engine's accuracy at this dt.
pub fn gates_for(accuracy: &Accuracy) -> Vec<Gate> {
    use Family::{Accuracy as Stated, Correctness};
    let gate = |quantity, bound: Option<Measured>, family| {
        bound.map(|bound| Gate {
            quantity,
            bound,
            family,
        })
    };
    let model = accuracy.convergence.map(|c| c.model_error);
    let agreement = if accuracy.convergence.is_some() {
        Stated
    } else {
        Correctness
    };
    [
        gate(
            Quantity::MomentumHeadingError,
            Some(accuracy.agreement),
            agreement,
        ),
        gate(
            Quantity::MomentumHeadingRelative,
            accuracy.agreement_relative,
            agreement,
        ),
        gate(Quantity::PositionError, accuracy.position, agreement),
        gate(Quantity::ModelError, model, Correctness),
        gate(Quantity::ShadowModelError, model, Correctness),
        gate(Quantity::ShadowMedianModelError, model, Correctness),
        gate(
            Quantity::LateralSlipRelative,
            accuracy.slip_relative,
            Stated,
        ),
        gate(Quantity::TorqueError, accuracy.torque, Stated),
        gate(Quantity::WorkEnergyResidual, accuracy.work_energy, Stated),
        gate(Quantity::FinalHeadingError, Some(SETTLES), Correctness),
        gate(Quantity::HingeError, accuracy.hinge_error, Stated),
    ]
    .into_iter()
    .chain(accuracy.convergence.into_iter().flat_map(|_| {
        OUTCOMES.map(|q| {
            Some(Gate {
                quantity: q,
                bound: OUTCOME,
                family: Correctness,
            })
        })
    }))
    .flatten()
    .collect()
}

/// What makes a check binding, beyond its family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Policy {
    /// Hold the engine to the accuracy it states at this dt: an accuracy
    /// check that exceeds its figure fails the comparison too.
    pub hold_accuracy: bool,
}

/// A check applied to a run. Built only by this module's judge: whether it
/// passed cannot be set from outside. A check not judged for want of data
/// has no value and no limit (NaN, written as null).
#[derive(Debug, Clone, Serialize)]
pub struct GateResult {
    quantity: Quantity,
    family: Family,
    value: f64,
    limit: f64,
    /// Whether the check was made; `false` with [`GateResult::not_judged`]
    /// saying why.
    judged: bool,
    /// `None` where not judged.
    passed: Option<bool>,
    /// Whether it decides the verdict: every correctness check, and the
    /// accuracy checks where the engine is held to them.
    binding: bool,
    /// Where the limit comes from.
    basis: String,
    /// Why the check could not be made, where it could not.
    not_judged: Option<String>,
}

/// Equal where every field is, a NaN value or limit equal to a NaN: two
/// runs not judged for the same reason are the same result.
impl PartialEq for GateResult {
    fn eq(&self, other: &Self) -> bool {
        let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
        self.quantity == other.quantity
            && self.family == other.family
            && same(self.value, other.value)
            && same(self.limit, other.limit)
            && self.judged == other.judged
            && self.passed == other.passed
            && self.binding == other.binding
            && self.basis == other.basis
            && self.not_judged == other.not_judged
    }
}

impl GateResult {
    pub fn quantity(&self) -> Quantity {
        self.quantity
    }
    pub fn family(&self) -> Family {
        self.family
    }
    pub fn value(&self) -> f64 {
        self.value
    }
    pub fn limit(&self) -> f64 {
        self.limit
    }
    pub fn basis(&self) -> &str {
        &self.basis
    }
    pub fn judged(&self) -> bool {
        self.judged
    }
    /// `Some(true)` passed, `Some(false)` exceeded its limit, `None` not
    /// judged.
    pub fn passed(&self) -> Option<bool> {
        self.passed
    }
    /// Judged and over its limit.
    pub fn exceeded(&self) -> bool {
        self.passed == Some(false)
    }
    pub fn binding(&self) -> bool {
        self.binding
    }
    pub fn not_judged(&self) -> Option<&str> {
        self.not_judged.as_deref()
    }
    /// value / limit (NaN where either is not finite and positive).
    pub fn ratio(&self) -> f64 {
        if self.limit > 0.0 {
            self.value / self.limit
        } else {
            f64::NAN
        }
    }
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
    pub name: Outcome,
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
    /// Why coarser steps were asked for and dt/2 and dt/4 run instead;
    /// `None` where the refinement is from the steps asked for.
    pub fallback: Option<String>,
    /// The window (s), where the runs at dt, dt/2 and dt/4 were restarted
    /// at the reference's state every window ([`crate::restarted`]): their
    /// trajectory and windows are then the restarted runs', not amplified
    /// by the loop, and no outcome of a whole run is refined. `None` where
    /// the runs are whole.
    pub restarted_windows: Option<f64>,
    /// Where the refinement is a mutant's borrowed from its unmutated
    /// engine's runs ([`crate::borrowed`]): only its trajectory's model
    /// error is judged. In no output: only the failures of mutants whose
    /// comparisons are not written carry one.
    #[serde(skip)]
    pub borrowed: Option<crate::borrowed::Borrowed>,
    /// The engine judged again at a quarter of the step, where the only
    /// checks that failed were ones a step error alone can fail
    /// ([`unconfirmed`]); `None` where none was needed.
    pub confirmation: Option<Confirmation>,
}

/// The same engine on the same scenario judged at a quarter of the step
/// (its run there refined at the quarter's half and quarter in turn, not
/// confirmed again), for checks a step error alone can fail at dt
/// ([`unconfirmed`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Confirmation {
    /// The step of the confirming run (s).
    pub dt: f64,
    /// Its checks.
    pub gates: Vec<GateResult>,
    /// Why the engine's run (or its refinement) failed at dt/4, where it
    /// did: the check then fails, as the run failed.
    pub run_failure: Option<String>,
    /// Why it could not be made, where it could not (the quarter step is
    /// not on the sample grid, the reference cannot be integrated there):
    /// the check is then not judged.
    pub not_made: Option<String>,
    /// The confirmation a quarter of the step above this one, where the
    /// checks failed again but fell like a step error
    /// ([`fell_like_a_step_error`]), so that the comparison went a
    /// quarter further down ([`goes_further`]); `None` at dt/4.
    pub coarser: Option<Box<Confirmation>>,
}

impl Confirmation {
    /// The confirming run's step as a fraction of the scenario's: 4 at
    /// dt/4, 16 at dt/16.
    pub fn divisor(&self) -> u32 {
        4 * self.coarser.as_ref().map_or(1, |c| c.divisor())
    }
}

/// How many quarter steps a confirmation goes down at most: dt/4, then
/// dt/16 where every check that failed at dt/4 fell there like a step
/// error. Each costs four times the one before (the run at dt/16 and its
/// refinement take 112 runs' time at dt), so it is made only where the
/// trend asks for it, and it stops there: a check that still fails at
/// dt/16 fails (whether it fell again there is the calibration study's
/// question, [`crate::calibration`]); a step error that outlasts dt/16 is
/// a known limit of this depth.
pub const CONFIRMATION_QUARTERS: u32 = 2;

/// A value that fell to less than this fraction of its value a quarter of
/// the step coarser fell like a step error (a first-order error falls to
/// a quarter, a second-order one to a sixteenth); one that did not
/// persists. The same cut decides where a confirmation goes a quarter
/// further down and, in the calibration study, whether a disagreement is a
/// finding or a false alarm.
pub const STEP_ERROR_FALL: f64 = 0.5;

/// Whether a check's value fell like a step error from `coarse` to `finer`
/// over a quarter of the step ([`STEP_ERROR_FALL`]); a value that is not a
/// number did not fall.
pub fn fell_like_a_step_error(coarse: f64, finer: f64) -> bool {
    finer < STEP_ERROR_FALL * coarse
}

/// Whether a confirmation `c` goes a quarter of the step further down:
/// the run there was whole, and every binding check that failed at the
/// step above (`failed_above`, whose values are that step's) failed
/// there again, each having fallen like a step error. A check that did
/// not fall persists and decides there.
pub fn goes_further(failed_above: &[GateResult], c: &Confirmation) -> bool {
    if c.run_failure.is_some()
        || c.not_made.is_some()
        || c.divisor() >= 4u32.pow(CONFIRMATION_QUARTERS)
    {
        return false;
    }
    let mut again = failed_above
        .iter()
        .filter(|g| g.binding() && g.exceeded() && confirmable(g.quantity))
        .filter_map(|above| {
            c.gates
                .iter()
                .find(|g| g.quantity == above.quantity && g.exceeded())
                .map(|g| (above.value, g.value))
        })
        .peekable();
    again.peek().is_some() && again.all(|(coarse, finer)| fell_like_a_step_error(coarse, finer))
}

/// Whether a disagreement confirmed at a finer step persists there, read
/// from the confirmation's own runs: its run failed, or a binding check
/// that failed at dt (`at_dt`, the checks at dt) did not fall like a step
/// error ([`fell_like_a_step_error`]) from a quarter of the step above the
/// finest (the coarser confirmation, or dt: a check confirmed failing
/// keeps its value at dt) to the finest. `None` where the confirmation
/// could not be made.
pub fn persisted(at_dt: &[GateResult], c: &Confirmation) -> Option<bool> {
    if c.not_made.is_some() {
        return None;
    }
    if c.run_failure.is_some() {
        return Some(true);
    }
    let above = c.coarser.as_deref().map_or(at_dt, |up| &up.gates);
    Some(persisted_between(at_dt, above, &c.gates))
}

/// Whether a binding check that failed at dt (`at_dt`) did not fall like
/// a step error from its value in `coarse` to its value in `finer`, a
/// quarter of the step below; a check not judged in one of them does
/// not.
pub fn persisted_between(
    at_dt: &[GateResult],
    coarse: &[GateResult],
    finer: &[GateResult],
) -> bool {
    let value_at = |gates: &[GateResult], quantity: Quantity| {
        gates
            .iter()
            .find(|g| g.quantity == quantity && g.judged())
            .map(|g| g.value)
    };
    at_dt
        .iter()
        .filter(|g| g.binding() && g.exceeded())
        .any(
            |f| match (value_at(coarse, f.quantity), value_at(finer, f.quantity)) {
                (Some(coarse), Some(finer)) => !fell_like_a_step_error(coarse, finer),
                _ => false,
            },
        )
}

/// The correctness checks a step error alone can fail at dt, so that a
/// failure of theirs is confirmed at a quarter of the step
/// ([`unconfirmed`]). A window error is a maximum (or median) over windows
/// whose worst one can move with the step: where a loop spins up inside
/// one window, three steps can agree on a trend (ratio within
/// [`crate::extrapolation::STEADY_RATIO`]) that a fourth does not continue.
/// The final heading error is held to the settling band, a limit no
/// refinement scales: a loop the step slows settles late. The trajectory's
/// model error, which catches every power threshold on the built-ins, has
/// its own asymptotic test and decides at once.
pub fn confirmable(quantity: Quantity) -> bool {
    matches!(
        quantity,
        Quantity::ShadowModelError | Quantity::ShadowMedianModelError | Quantity::FinalHeadingError
    )
}

/// Whether `gates`, judged on `refinement`, fail only on checks a step
/// error alone can fail ([`confirmable`]), not yet confirmed at a quarter
/// of the step: then the comparison judges the engine there
/// ([`Refinement::confirmation`]) before it says the engine disagrees. A
/// borrowed refinement is never confirmed: a mutant that passes on it is
/// judged on its own runs.
pub fn unconfirmed(gates: &[GateResult], refinement: &Refinement) -> bool {
    refinement.confirmation.is_none() && refinement.borrowed.is_none() && step_error_alone(gates)
}

/// Some binding check fails, and every one that does is one a step error
/// alone can fail ([`confirmable`]): the run at dt cannot say the engine
/// disagrees until they are confirmed at a quarter of the step.
pub fn step_error_alone(gates: &[GateResult]) -> bool {
    let mut failed = gates
        .iter()
        .filter(|g| g.binding() && g.exceeded())
        .peekable();
    failed.peek().is_some() && failed.all(|g| confirmable(g.quantity))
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

/// Whether a gate belongs on this run's table at all: the relative
/// agreement in open loop where the engine states it, the absolute one
/// otherwise (in closed loop always); position in open loop only; the final
/// heading and the outcomes in closed loop only. A check
/// that belongs but cannot be made is listed as not judged ([`why_not`]).
///
/// Why not the relative agreement × A in closed loop: it is so loose that
/// no closed-loop gate could fail. Measured on rapier and rapier-impulse,
/// correct engines sit at 1e-5 to 1.4e-3 of that limit on the closed-loop
/// built-ins and 8 random heading scenarios, and every one of those limits
/// exceeds the range its quantities sweep.
fn belongs(g: &Gate, scenario: &Scenario, relative_agreement: bool) -> bool {
    let open = Kind::of(scenario) == Kind::OpenLoop;
    match g.quantity {
        Quantity::MomentumHeadingRelative => open,
        Quantity::MomentumHeadingError => !(open && relative_agreement),
        Quantity::PositionError => open,
        Quantity::FinalHeadingError => !open,
        q if OUTCOMES.contains(&q) => !open,
        _ => true,
    }
}

/// Why a mutant's shadow windows and outcomes are not judged on a refinement
/// borrowed from its unmutated engine.
const BORROWED: &str = "refined on the unmutated engine's runs, which are not the mutant's windows or outcomes (judged on the mutant's own runs where nothing else fails)";

/// Why a check that belongs cannot be made on this run, if it cannot.
fn why_not(g: &Gate, scenario: &Scenario, e: &Evidence, accuracy: &Accuracy) -> Option<String> {
    let no_refinement = || {
        e.refinement.is_none().then(|| {
            "no runs at dt/2 and dt/4 (a trajectory made elsewhere, a comparison made without them, or a run judged at dt alone)".to_string()
        })
    };
    match g.quantity {
        Quantity::TorqueError | Quantity::WorkEnergyResidual if e.metrics.torque.is_none() => {
            Some("the run has no hinge torque τ".to_string())
        }
        // The agreement and position of an engine at rounding level (its
        // correctness claim, with no order to scale it by) have no basis at
        // another dt: the position's per-step unit carries over only for a
        // first-order engine. An accuracy figure of an engine with an order
        // is scaled to the run's dt instead ([`at_dt`]).
        Quantity::MomentumHeadingError | Quantity::PositionError
            if g.family == Family::Correctness =>
        {
            accuracy.stated_dt.and_then(|at| {
                // Equal to rounding: a dt given as 0.001 or computed as 1e-3.
                ((scenario.dt - at).abs() > 1e-9 * at).then(|| {
                    format!(
                        "stated at dt = {at:e} only, an absolute figure with no basis at dt = {}",
                        scenario.dt
                    )
                })
            })
        }
        Quantity::TorqueError if accuracy.own_torque => Some(
            "the engine reports the reduced model's own torque at its state, which is what the check computes: it would compare a function with itself"
                .to_string(),
        ),
        Quantity::FinalHeadingError if !e.reference.settles => {
            Some("the reference does not end settled".to_string())
        }
        Quantity::ModelError => no_refinement(),
        Quantity::ShadowModelError | Quantity::ShadowMedianModelError => {
            no_refinement().or_else(|| {
                e.refinement
                    .and_then(|r| r.borrowed)
                    .map(|_| BORROWED.to_string())
            })
        }
        q if OUTCOMES.contains(&q) => no_refinement().or_else(|| {
            let r = e.refinement.expect("checked above");
            if r.borrowed.is_some() {
                return Some(BORROWED.to_string());
            }
            if r.restarted_windows.is_some() {
                return Some(
                    "refined over windows restarted at the reference's state, which have no outcome of a whole run"
                        .to_string(),
                );
            }
            (!r.outcomes.iter().any(|o| o.name == outcome_of(q))).then(|| {
                "the outcome is not defined on every run (settling time needs all to settle)"
                    .to_string()
            })
        }),
        _ => None,
    }
}

/// Applies the gates of an engine of `accuracy` to the evidence of its run
/// of `scenario`, binding as `policy` says.
pub fn evaluate(
    accuracy: &Accuracy,
    scenario: &Scenario,
    e: &Evidence,
    policy: Policy,
) -> Vec<GateResult> {
    let relative = accuracy.agreement_relative.is_some();
    gates_for(accuracy)
        .iter()
        .filter(|g| belongs(g, scenario, relative))
        .map(|g| {
            let m = match why_not(g, scenario, e, accuracy) {
                Some(reason) => Measurement {
                    value: f64::NAN,
                    limit: f64::NAN,
                    basis: g.bound.basis.to_string(),
                    not_judged: Some(reason),
                },
                None => measure(g, accuracy, scenario, e),
            };
            let binding = g.family == Family::Correctness || policy.hold_accuracy;
            let at_dt = judge(g, m.clone(), e.reference.range, binding);
            // Failed at dt (judged, over its limit), a check a step error
            // alone can fail stands on the engine's runs at a quarter of
            // the step, where they were made.
            match e.refinement.and_then(|r| r.confirmation.as_ref()) {
                Some(c) if at_dt.exceeded() && confirmable(g.quantity) => {
                    judge(g, confirmed(m, g.quantity, c), e.reference.range, binding)
                }
                _ => at_dt,
            }
        })
        .collect()
}

/// A check's measurement, before it is judged.
#[derive(Clone)]
struct Measurement {
    value: f64,
    limit: f64,
    basis: String,
    /// Why it cannot be judged on this run, where it cannot.
    not_judged: Option<String>,
}

/// The check's value and limit on this run, and whether its own
/// statistics let it be judged.
fn measure(g: &Gate, accuracy: &Accuracy, scenario: &Scenario, e: &Evidence) -> Measurement {
    match g.quantity {
        Quantity::MomentumHeadingError => agreement(g, accuracy, scenario, e),
        Quantity::MomentumHeadingRelative => relative_agreement(g, scenario, e),
        Quantity::PositionError => position(g, scenario, e),
        Quantity::ModelError => model_error(g, scenario, e),
        Quantity::ShadowModelError | Quantity::ShadowMedianModelError => shadow_model_error(g, e),
        Quantity::LateralSlipRelative => stated(
            g,
            e.metrics.lateral_slip.max / e.metrics.slip_scale.max(f64::MIN_POSITIVE),
        ),
        Quantity::FinalHeadingError => stated(
            g,
            match (e.metrics.outcomes, scenario.control.final_theta_d()) {
                (Some(o), Some(d)) => (o.final_heading - d).abs(),
                _ => f64::NAN,
            },
        ),
        Quantity::HingeError => {
            let mut m = stated(g, e.metrics.hinge_error.max);
            m.limit = at_dt(m.limit, accuracy, scenario, &mut m.basis);
            m
        }
        Quantity::TorqueError => torque(g, scenario, e),
        Quantity::WorkEnergyResidual => work_energy(g, scenario, e),
        q => outcome(g, q, e),
    }
}

/// The one place a [`GateResult`] is made: `m` judged against its limit,
/// unless it could not be made or its limit exceeds what the reference
/// sweeps.
fn judge(g: &Gate, m: Measurement, range: f64, binding: bool) -> GateResult {
    let Measurement {
        value,
        limit,
        mut basis,
        mut not_judged,
    } = m;
    let bounded_by_range = matches!(
        g.quantity,
        Quantity::MomentumHeadingError
            | Quantity::ModelError
            | Quantity::ShadowModelError
            | Quantity::ShadowMedianModelError
    );
    if not_judged.is_none() && bounded_by_range && limit >= range {
        not_judged = Some(format!(
            "the limit {limit:.2e} exceeds the range the reference sweeps ({range:.2e}), so it could not fail"
        ));
    }
    if let Some(reason) = &not_judged {
        basis.push_str(&format!("; not judged: {reason}"));
    }
    let judged = not_judged.is_none();
    GateResult {
        quantity: g.quantity,
        family: g.family,
        value,
        limit,
        judged,
        // NaN fails: a comparison with NaN is false.
        passed: judged.then_some(value <= limit),
        binding,
        basis,
        not_judged,
    }
}

/// The limit scaled by the measured amplification A in closed loop, with
/// the basis saying so.
fn amplified(limit: f64, scenario: &Scenario, e: &Evidence, basis: &mut String) -> f64 {
    match (Kind::of(scenario), e.amplification) {
        (Kind::ClosedLoop, Some(a)) => {
            basis.push_str(&format!(" × measured amplification A = {a:.3e}"));
            limit * a
        }
        _ => limit,
    }
}

fn stated(g: &Gate, value: f64) -> Measurement {
    Measurement {
        value,
        limit: g.bound.limit,
        basis: g.bound.basis.to_string(),
        not_judged: None,
    }
}

/// An absolute accuracy figure stated at `stated_dt`, scaled to the run's
/// dt by the engine's order of convergence (dt/stated_dt)^p, with the basis
/// saying so; unchanged where the run is at the stated dt or nothing is
/// stated (a correctness check is refused at another dt instead, in
/// [`why_not`]).
fn at_dt(limit: f64, accuracy: &Accuracy, scenario: &Scenario, basis: &mut String) -> f64 {
    match (accuracy.stated_dt, accuracy.convergence) {
        (Some(at), Some(c)) if (scenario.dt - at).abs() > 1e-9 * at => {
            let factor = (scenario.dt / at).powi(c.order as i32);
            basis.push_str(&format!(
                " × (dt / {at:e})^{} = {factor:.3e}: stated at dt = {at:e}, scaled by the engine's order",
                c.order
            ));
            limit * factor
        }
        _ => limit,
    }
}

fn agreement(g: &Gate, accuracy: &Accuracy, scenario: &Scenario, e: &Evidence) -> Measurement {
    let mut basis = g.bound.basis.to_string();
    let limit = at_dt(g.bound.limit, accuracy, scenario, &mut basis);
    // A figure measured on this scenario already holds the closed loop's
    // amplification.
    let limit = if accuracy.measured_on_scenario {
        limit
    } else {
        amplified(limit, scenario, e, &mut basis)
    };
    Measurement {
        value: e.metrics.max_abs_error.momentum_heading(),
        limit,
        basis,
        not_judged: None,
    }
}

fn relative_agreement(g: &Gate, scenario: &Scenario, e: &Evidence) -> Measurement {
    let q = &e.metrics.max_abs_error;
    let errors = [q.j_lt, q.j_rw, q.theta];
    let scales = relative_scales(scenario, e.reference);
    // NaN propagates: `f64::max` would drop it.
    let value = errors
        .iter()
        .zip(&scales)
        .map(|(d, s)| d / s.max(f64::MIN_POSITIVE))
        .fold(0.0, |m, v| if v.is_nan() || v > m { v } else { m });
    // Open loop only ([`belongs`]): no amplification.
    let limit = g.bound.limit;
    let basis = format!(
        "{}; max |ΔJ_LT|, |ΔJ_RW|, |Δθ| {:.2e}, {:.2e}, {:.2e} against dt·Ω·V {:.2e}, {:.2e}, {:.2e}",
        g.bound.basis, errors[0], errors[1], errors[2], scales[0], scales[1], scales[2]
    );
    // It can fail only where some quantity's own limit lies inside the
    // range that quantity sweeps.
    let ranges = e.reference.ranges;
    let not_judged = (!scales.iter().zip(&ranges).any(|(s, r)| limit * s < *r)).then(|| {
        format!(
            "the limit exceeds the range each quantity sweeps ({:.2e}, {:.2e}, {:.2e}), so it could not fail",
            ranges[0], ranges[1], ranges[2]
        )
    });
    Measurement {
        value,
        limit,
        basis,
        not_judged,
    }
}

fn position(g: &Gate, scenario: &Scenario, e: &Evidence) -> Measurement {
    let q = &e.metrics.max_abs_error;
    let scale = e.reference.path_length * scenario.dt * e.reference.motion_rate;
    Measurement {
        value: q.x.max(q.y) / scale.max(f64::MIN_POSITIVE),
        limit: g.bound.limit,
        basis: format!(
            "{}; max |Δx|, |Δy| {:.2e} m over a path of {:.3} m",
            g.bound.basis,
            q.x.max(q.y),
            e.reference.path_length
        ),
        not_judged: None,
    }
}

fn model_error(g: &Gate, scenario: &Scenario, e: &Evidence) -> Measurement {
    let refinement = e.refinement.expect("judged only with a refinement");
    let m = &refinement.trajectory;
    let mut basis = g.bound.basis.to_string();
    // Restarted at the reference's state every window, the runs are
    // amplified over one window only, not over the loop's whole run.
    let stated = match refinement.restarted_windows {
        Some(w) => {
            basis.push_str(&format!(
                ", over {w} s windows restarted at the reference's state"
            ));
            g.bound.limit
        }
        None => amplified(g.bound.limit, scenario, e, &mut basis),
    };
    basis.push_str(&format!(
        " + {EXTRAPOLATION_MARGIN} × the extrapolation's uncertainty {:.2e} + {EXTRAPOLATION_RESOLUTION} × the step error {:.2e}",
        m.uncertainty, m.step_error
    ));
    let limit =
        stated + EXTRAPOLATION_MARGIN * m.uncertainty + EXTRAPOLATION_RESOLUTION * m.step_error;
    if let Some(why) = &e.refinement.expect("checked above").fallback {
        basis.push_str(&format!("; refined at dt/2 and dt/4: {why}"));
    }
    if let Some(b) = &refinement.borrowed {
        basis.push_str(&format!(
            "; the mutant's run at dt refined on the unmutated engine's runs, the uncertainty including {} × its relative effect {:.2e} × their step correction {:.2e}",
            crate::borrowed::SPREAD,
            b.relative_effect,
            b.step_correction
        ));
    }
    match m.model_error {
        Some(v) => Measurement {
            value: v,
            limit,
            basis,
            not_judged: None,
        },
        None => Measurement {
            value: m.step_error,
            limit,
            basis,
            not_judged: Some(not_asymptotic(m)),
        },
    }
}

fn shadow_model_error(g: &Gate, e: &Evidence) -> Measurement {
    let r = e.refinement.expect("judged only with a refinement");
    let s = match g.quantity {
        Quantity::ShadowModelError => &r.shadow,
        _ => &r.shadow_median,
    };
    let mut basis = format!(
        "{} + {EXTRAPOLATION_MARGIN} × the extrapolation's uncertainty {:.2e} + {WINDOW_RESOLUTION} × the window error {:.2e}",
        g.bound.basis,
        s.uncertainty,
        s.at_dt()
    );
    let limit =
        g.bound.limit + EXTRAPOLATION_MARGIN * s.uncertainty + WINDOW_RESOLUTION * s.at_dt();
    // A model error shows as a window error that stops falling with the
    // step, never as one that grows: where it grows at each halving the
    // runs at dt, dt/2 and dt/4 have parted (a chaotic loop) and the
    // windows compare different motions.
    let [v1, v2, v4] = s.values;
    if v1 < v2 && v2 < v4 {
        return Measurement {
            value: s.extrapolated.abs(),
            limit,
            basis,
            not_judged: Some(format!(
                "the window errors grow as the step falls ({v1:.2e}, {v2:.2e}, {v4:.2e} at {}): the runs part, and the windows compare different motions",
                Levels { steps: s.steps }.names()
            )),
        };
    }
    // Judged in and out of the asymptotic range: where the window errors
    // do not fall steadily the uncertainty is large and the limit with it;
    // where they do not fall at all (a wrong model) the uncertainty is
    // small and the extrapolated value is the window error itself.
    let value = s.extrapolated.abs();
    if !s.asymptotic {
        basis.push_str(&format!(
            "; outside the asymptotic range (ratio {:.2})",
            s.ratio
        ));
    }
    Measurement {
        value,
        limit,
        basis,
        not_judged: None,
    }
}

/// A check over its limit at dt, standing on the engine's own runs at a
/// quarter of the step, or at a sixteenth where it fell there like a step
/// error without passing ([`Confirmation`]): judged on the finest runs
/// where they could be made and passed; failed, with its value at dt,
/// where it failed there too; not judged where they could not be made.
fn confirmed(at_dt: Measurement, quantity: Quantity, c: &Confirmation) -> Measurement {
    let (value, limit) = (at_dt.value, at_dt.limit);
    let at = format!("at dt/{} = {:.3e} s", c.divisor(), c.dt);
    // The values it fell through on the way down, coarsest first.
    let mut above = Vec::new();
    let mut next = c.coarser.as_deref();
    while let Some(up) = next {
        if let Some(q) = up.gates.iter().find(|q| q.quantity == quantity) {
            above.push(format!("{:.2e} at dt/{}", q.value, up.divisor()));
        }
        next = up.coarser.as_deref();
    }
    above.reverse();
    let fell = if above.is_empty() {
        String::new()
    } else {
        format!(", falling like a step error ({})", above.join(", "))
    };
    let not_judged = |why: String| Measurement {
        not_judged: Some(why),
        ..at_dt.clone()
    };
    if let Some(why) = &c.run_failure {
        return Measurement {
            basis: format!(
                "{}; confirmed {at}{fell}, where the run fails: {why}",
                at_dt.basis
            ),
            ..at_dt
        };
    }
    match (&c.not_made, c.gates.iter().find(|q| q.quantity == quantity)) {
        (Some(why), _) => not_judged(format!(
            "not confirmed at a finer step: {value:.2e} exceeds {limit:.1e} at dt{fell}, and {at} {why}"
        )),
        (None, Some(q)) if q.passed == Some(true) => Measurement {
            value: q.value,
            limit: q.limit,
            basis: format!(
                "judged {at}, where the runs at dt ({value:.2e} against {limit:.1e}) failed it{fell}: {}",
                q.basis
            ),
            not_judged: None,
        },
        (None, Some(q)) if q.passed == Some(false) => Measurement {
            basis: format!(
                "{}; confirmed {at}{fell}: {:.2e} exceeds {:.1e}",
                at_dt.basis, q.value, q.limit
            ),
            ..at_dt
        },
        (None, q) => not_judged(format!(
            "not confirmed at a finer step: {value:.2e} exceeds {limit:.1e} at dt{fell}, and {at} it is not judged ({})",
            q.and_then(|q| q.not_judged()).unwrap_or("no such check")
        )),
    }
}

fn outcome(g: &Gate, q: Quantity, e: &Evidence) -> Measurement {
    let o = e
        .refinement
        .and_then(|r| r.outcomes.iter().find(|o| o.name == outcome_of(q)))
        .expect("judged only where the outcome was measured");
    let c = &o.convergence;
    let estimate = (c.at_dt() - c.extrapolated).abs();
    let levels = Levels { steps: c.steps }.names();
    let not_judged = (!c.asymptotic).then(|| {
        format!(
            "does not converge steadily: the differences at {levels} fall by {:.2}",
            c.ratio
        )
    });
    Measurement {
        value: (c.at_dt() - o.reference).abs(),
        limit: g.bound.limit * estimate,
        basis: format!(
            "{OUTCOME_MARGIN} × the Richardson estimate {estimate:.2e} of its step error (values at {levels}: {:.4e}, {:.4e}, {:.4e})",
            c.values[0], c.values[1], c.values[2]
        ),
        not_judged,
    }
}

fn torque(g: &Gate, scenario: &Scenario, e: &Evidence) -> Measurement {
    let t = e.metrics.torque.expect("judged only with a torque");
    Measurement {
        value: t.per_step_change(scenario.dt),
        limit: g.bound.limit,
        basis: format!(
            "{}; max |Δτ| {:.2e} N·m of max |τ| {:.2e} outside the servos' settling ({:.2e} within it)",
            g.bound.basis, t.max_difference, t.max_torque, t.settling_max_difference
        ),
        not_judged: None,
    }
}

fn work_energy(g: &Gate, scenario: &Scenario, e: &Evidence) -> Measurement {
    let w = e.metrics.work_energy.expect("judged only with a torque");
    Measurement {
        value: w.per_step(scenario.dt),
        limit: g.bound.limit,
        basis: format!(
            "{}; max residual {:.2e} J of max T {:.2e} J",
            g.bound.basis, w.max_residual, w.max_energy
        ),
        not_judged: None,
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

fn not_asymptotic(m: &ModelError) -> String {
    let levels = Levels { steps: m.steps };
    format!(
        "not in the asymptotic range: the differences at {} fall by {:.2}, not {} ± 30 %, so no model error is given",
        levels.names(),
        m.ratio,
        levels.expected_ratio(m.order)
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
            hinge_error: Some(Measured::new(1e-4, "h")),
            convergence: Some(Convergence {
                order: 1,
                model_error: Measured::new(0.0, "m"),
            }),
            ..EXACT
        };
        assert_eq!(gates_for(&full).len(), 15);
    }

    /// A binding correctness result, as the judge makes it; not judged
    /// where `value` is NaN.
    fn result(quantity: Quantity, value: f64, limit: f64) -> GateResult {
        let gate = Gate {
            quantity,
            bound: Measured::new(0.0, "test"),
            family: Family::Correctness,
        };
        let m = Measurement {
            value,
            limit,
            basis: "test".into(),
            not_judged: value.is_nan().then(|| "no such runs".to_string()),
        };
        judge(&gate, m, f64::INFINITY, true)
    }

    fn refinement(confirmation: Option<Confirmation>) -> Refinement {
        let scalar = Scalar::new(Levels::HALVING, [4.0, 2.0, 1.0], 1);
        Refinement {
            trajectory: ModelError {
                order: 1,
                steps: Levels::HALVING.steps,
                ratio: 2.0,
                asymptotic: true,
                step_error: 1.0,
                model_error: Some(0.0),
                uncertainty: 0.0,
            },
            shadow: scalar,
            shadow_median: scalar,
            outcomes: Vec::new(),
            fallback: None,
            restarted_windows: Some(1.0),
            borrowed: None,
            confirmation,
        }
    }

    #[test]
    fn only_checks_a_step_error_can_fail_ask_for_a_finer_step() {
        let r = refinement(None);
        let window = result(Quantity::ShadowModelError, 2.0, 1.0);
        let median = result(Quantity::ShadowMedianModelError, 0.5, 1.0);
        let model = result(Quantity::ModelError, 2.0, 1.0);
        assert!(unconfirmed(&[window.clone(), median.clone()], &r));
        let heading = result(Quantity::FinalHeadingError, 0.04, 0.02);
        assert!(unconfirmed(&[window.clone(), heading], &r));
        // A trajectory's model error decides without the finer runs.
        assert!(!unconfirmed(&[window.clone(), model], &r));
        // Nothing failed: nothing to confirm.
        assert!(!unconfirmed(std::slice::from_ref(&median), &r));
        // Confirmed once, never again.
        let done = refinement(Some(Confirmation {
            dt: 2.5e-4,
            gates: vec![median],
            run_failure: None,
            not_made: None,
            coarser: None,
        }));
        assert!(!unconfirmed(&[window], &done));
    }

    #[test]
    fn a_confirmed_disagreement_persists_where_its_finest_step_did_not_fall_from_the_one_above() {
        let q = Quantity::ShadowModelError;
        let at = |value: f64, coarser: Option<Confirmation>| Confirmation {
            dt: 2.5e-4,
            gates: vec![result(q, value, 0.5)],
            run_failure: None,
            not_made: None,
            coarser: coarser.map(Box::new),
        };
        let at_dt = [result(q, 2.0, 0.5)];
        // Confirmed at dt/4: from 2.0 at dt, to 0.6 it fell like a step
        // error, to 1.5 it did not.
        assert_eq!(persisted(&at_dt, &at(0.6, None)), Some(false));
        assert_eq!(persisted(&at_dt, &at(1.5, None)), Some(true));
        // Confirmed at dt/16 through 0.9 at dt/4: read against 0.9, not
        // against dt's 2.0, which 0.8 would have fallen from.
        assert_eq!(persisted(&at_dt, &at(0.8, Some(at(0.9, None)))), Some(true));
        assert_eq!(
            persisted(&at_dt, &at(0.2, Some(at(0.9, None)))),
            Some(false)
        );
        // Not judged at the finest step: it does not persist.
        assert_eq!(persisted(&at_dt, &at(f64::NAN, None)), Some(false));
        // The run failed there: it persists; not made: no answer.
        let failed = Confirmation {
            run_failure: Some("diverged".into()),
            ..at(0.1, None)
        };
        assert_eq!(persisted(&at_dt, &failed), Some(true));
        let not_made = Confirmation {
            not_made: Some("not on the grid".into()),
            ..at(0.1, None)
        };
        assert_eq!(persisted(&at_dt, &not_made), None);
    }

    #[test]
    fn a_window_check_stands_on_what_the_quarter_step_says() {
        let at_dt = || Measurement {
            value: 2.0,
            limit: 1.0,
            basis: "at dt".into(),
            not_judged: None,
        };
        let q = Quantity::ShadowModelError;
        let with = |gates: Vec<GateResult>, not_made: Option<String>| Confirmation {
            dt: 2.5e-4,
            gates,
            run_failure: None,
            not_made,
            coarser: None,
        };
        // Passes at dt/4: judged there, on its value and limit there.
        let m = confirmed(at_dt(), q, &with(vec![result(q, 0.3, 0.9)], None));
        assert_eq!((m.value, m.limit, m.not_judged), (0.3, 0.9, None));
        // Fails there too: fails, on its value at dt.
        let m = confirmed(at_dt(), q, &with(vec![result(q, 3.0, 0.9)], None));
        assert_eq!((m.value, m.limit, m.not_judged), (2.0, 1.0, None));
        assert!(m.basis.contains("confirmed at dt/4"), "{}", m.basis);
        // Could not be made there: not judged, never passed.
        let m = confirmed(
            at_dt(),
            q,
            &with(Vec::new(), Some("not on the grid".into())),
        );
        assert!(m.not_judged.unwrap().contains("not on the grid"));
        // The engine's run fails there: the check fails, as the run does.
        let failing = Confirmation {
            run_failure: Some("diverged".into()),
            ..with(Vec::new(), None)
        };
        let m = confirmed(at_dt(), q, &failing);
        assert_eq!((m.value, m.limit, m.not_judged), (2.0, 1.0, None));
        let m = confirmed(at_dt(), q, &with(vec![result(q, f64::NAN, f64::NAN)], None));
        assert!(m.not_judged.unwrap().contains("no such runs"));
    }

    #[test]
    fn a_check_that_falls_like_a_step_error_without_passing_goes_a_quarter_further() {
        let q = Quantity::FinalHeadingError;
        let at_dt = [result(q, 0.33, 0.02)];
        let at = |gates: Vec<GateResult>, coarser: Option<Confirmation>| Confirmation {
            dt: 2.5e-4,
            gates,
            run_failure: None,
            not_made: None,
            coarser: coarser.map(Box::new),
        };
        // Fell eightfold and still fails: a step error's trend, not yet in.
        let quarter = at(vec![result(q, 0.0405, 0.02)], None);
        assert!(goes_further(&at_dt, &quarter));
        // Fell by less than half: it persists, and the quarter decides.
        assert!(!goes_further(&at_dt, &at(vec![result(q, 0.2, 0.02)], None)));
        // Passed at the quarter: nothing left to confirm.
        assert!(!goes_further(
            &at_dt,
            &at(vec![result(q, 0.01, 0.02)], None)
        ));
        // A run that failed there, or none made: no trend to follow.
        let failed_run = Confirmation {
            run_failure: Some("diverged".into()),
            ..at(vec![result(q, 0.0405, 0.02)], None)
        };
        assert!(!goes_further(&at_dt, &failed_run));
        // At a sixteenth it stops, whatever the trend.
        let sixteenth = at(vec![result(q, 0.005, 0.004)], Some(quarter.clone()));
        assert_eq!(sixteenth.divisor(), 16);
        assert!(!goes_further(&quarter.gates, &sixteenth));
        // Passing at the sixteenth, the check is judged there and says
        // what it fell through.
        let passing = at(vec![result(q, 0.01, 0.02)], Some(quarter.clone()));
        let m = confirmed(
            Measurement {
                value: 0.33,
                limit: 0.02,
                basis: "at dt".into(),
                not_judged: None,
            },
            q,
            &passing,
        );
        assert_eq!(
            (m.value, m.limit, m.not_judged.as_deref()),
            (0.01, 0.02, None)
        );
        assert!(m.basis.contains("at dt/16"), "{}", m.basis);
        assert!(m.basis.contains("4.05e-2 at dt/4"), "{}", m.basis);
    }
}
