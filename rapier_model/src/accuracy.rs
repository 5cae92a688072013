//! The accuracy both rapier variants state of themselves at dt = 1e-3 s,
//! measured against the analytic reference; the comparison's gates are
//! built from these numbers (tests in `tests/` re-measure each).

use models::{Accuracy, Convergence, Measured};

/// Open-loop agreement: measured max |ΔJ_LT|, |ΔJ_RW|, |Δθ| 1.9e-4
/// (rapier, sine), 1.5e-4 (rapier-impulse, sine), ≤ 2.8e-4 over
/// locked-c1-negative's 60 s; the bound is the project's open-loop target
/// at dt = 1e-3, a margin of 3.5 over the worst measured.
const AGREEMENT: Measured = Measured::new(
    1e-3,
    "open-loop target at dt = 1e-3; rapier measured ≤ 2.8e-4",
);

/// Open-loop agreement in units that carry over, max |Δq| / (dt·Ω·V_q)
/// over J_LT, J_RW, θ (see [`Accuracy::agreement_relative`]): measured
/// 0.080–0.24 (rapier) and 0.045–0.26 (rapier-impulse) on the open-loop
/// built-ins, and up to 0.27 and 0.30 on 8 random locked and sine
/// scenarios whose absolute errors span 2.6e-6 to 8.1e-3 (a sine gait 2.4×
/// faster than the paper's: 8× the absolute target). 1 stands 3.4× above
/// the largest.
const AGREEMENT_RELATIVE: Measured = Measured::new(
    1.0,
    "per-step defect dt·Ω·V, summed over each quantity's travel: both rapier engines measured ≤ 0.30",
);

/// Position in open loop, max |Δx|, |Δy| over L·dt·max(|θ̇| + |α| +
/// |v|/a) (L the reference's path length): measured ≤ 0.27 (rapier,
/// locked-c1-negative) and ≤ 0.06 (rapier-impulse) on the built-ins, up to
/// 0.25 and 0.24 on 16 random open-loop scenarios (the landfish integration
/// test `position`); 2 % parameter mutants give 0.66–165.
const POSITION: Measured = Measured::new(
    0.5,
    "relative to the path, per step: measured ≤ 0.27 (built-ins), 0.25 (random)",
);

/// The wheel is a velocity constraint met after each of 4 substeps; the
/// axis then turns by θ̇·dt/4 per substep, which leaves a slip of
/// c·dt·|v|(|θ̇| + |α|) with c = 1/2 derived for a locked head and 0.500
/// measured; 0.11–0.16 with a moving head. 0.55 allows for the maxima of
/// slip and scale not coinciding.
const SLIP: Measured = Measured::new(
    0.55,
    "velocity constraint's first-order defect: c = 1/2 derived, 0.500 measured",
);

/// Both variants converge at first order (measured 0.96–1.02), and their
/// equations are the paper's: the trajectory extrapolated to dt → 0 from
/// dt, dt/2, dt/4 differs from the reference by 0.85–1.72 × the
/// extrapolation's own change on halving the steps (4/3 derived for a
/// smooth first-order expansion) on every built-in, so no model error is
/// stated beyond that uncertainty.
const CONVERGENCE: Convergence = Convergence {
    order: 1,
    model_error: Measured::new(
        0.0,
        "the paper's equations: extrapolated error measured 0.85–1.72 × its uncertainty",
    ),
};

/// The hinge torque, read from the head's momentum over each step, against
/// the torque the reduced equations need at rapier's state, in units of a
/// first-order torque defect (`compare::torque`), outside the servos'
/// settling: measured ≤ 0.69 (rapier) and ≤ 0.30 (rapier-impulse) on the
/// built-ins, up to 1.71 and 1.42 on random scenarios with a locked head
/// (the landfish integration test `torque`, 24 scenarios of every kind).
/// A 2 % error in any parameter gives 3.2 or more on `locked`.
const TORQUE_MULTIBODY: Measured = Measured::new(2.5, "first-order torque defect: measured ≤ 1.71");
const TORQUE_IMPULSE: Measured = Measured::new(2.0, "first-order torque defect: measured ≤ 1.42");

/// The work–energy residual per step, over dt·max(gross work, max T)
/// (1/s): measured ≤ 1.91 on the built-ins (rapier-impulse, two-step), up
/// to 1.69 on random scenarios. Every step-wise engine shows about the
/// same: its τ is the mean over the step before a sample, half a step
/// behind the α it is multiplied with.
const WORK: Measured = Measured::new(3.0, "one step's lag of τ behind α: measured ≤ 1.91");

/// `rapier` (multibody): the hinge is a generalized coordinate driven by a
/// rigid velocity row, so only rounding is left in its tracking error:
/// measured ≤ 2.8e-14 (two-step, 60 s).
pub const MULTIBODY_ACCURACY: Accuracy = Accuracy {
    stated_dt: Some(models::STATED_DT),
    measured_on_scenario: false,
    agreement: AGREEMENT,
    agreement_relative: Some(AGREEMENT_RELATIVE),
    position: Some(POSITION),
    slip_relative: Some(SLIP),
    hinge_error: Some(Measured::new(1e-12, "rounding only: measured ≤ 2.8e-14")),
    torque: Some(TORQUE_MULTIBODY),
    own_torque: false,
    work_energy: Some(WORK),
    convergence: Some(CONVERGENCE),
};

/// `rapier-impulse`: one PGS sweep per substep leaves one step's residual
/// in the hinge motor's row: measured ≤ 5.75e-6 rad (two-step), 3.3e-6
/// (heading-k10), 4e-9 (locked).
pub const IMPULSE_ACCURACY: Accuracy = Accuracy {
    stated_dt: Some(models::STATED_DT),
    measured_on_scenario: false,
    agreement: AGREEMENT,
    agreement_relative: Some(AGREEMENT_RELATIVE),
    position: Some(POSITION),
    slip_relative: Some(SLIP),
    hinge_error: Some(Measured::new(
        1.2e-5,
        "one step's PGS residual: measured ≤ 5.75e-6",
    )),
    torque: Some(TORQUE_IMPULSE),
    own_torque: false,
    work_energy: Some(WORK),
    convergence: Some(CONVERGENCE),
};
