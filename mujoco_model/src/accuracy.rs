//! The accuracy the MuJoCo model states of itself at dt = 1e-3 s, measured
//! against the analytic reference; the comparison's gates are built from
//! these numbers. The integration tests re-measure each by applying those
//! gates to every built-in (`tests/integration/agreement.rs`); the
//! measurements are collected in `docs/mujoco-model.md`, *Accuracy*.

use models::{Accuracy, Convergence, Measured};

/// - Agreement: measured max |ΔJ_LT|, |ΔJ_RW|, |Δθ| 2.2e-4 (locked), 4.8e-4
///   (sine), 3.8e-4 (locked-c1-negative); the bound is the project's
///   open-loop target at dt = 1e-3.
/// - Position in open loop, max |Δx|, |Δy| over L·dt·max(|θ̇| + |α| +
///   |v|/a): measured 0.10–0.44 on the built-ins, up to 0.76 on 16 random
///   open-loop scenarios (the landfish integration test `position`); 2 %
///   parameter mutants give 2.2–200.
/// - Slip: MuJoCo enforces the wheel's friction at the acceleration level
///   without a J̇q̇ term, so the turning constraint direction leaves a
///   steady slip; with solref's time constant at 2·dt it is about
///   dt·|v|·|θ̇|: measured 0.950 of dt·max|v|(|θ̇| + |α|) with the head
///   locked, 0.21–0.27 with it moving.
/// - Energy drift with a locked head: measured 2.5e-5 (locked), 1.6e-4
///   (locked-c1-negative, 60 s).
/// - Hinge: position and velocity servos with gains from the hinge's
///   effective inertia over dt: second order in dt, measured ≤ 5.1e-5 rad
///   (two-step).
/// - Torque: the servos' force on the hinge (computed at each Euler step's
///   start and held over it) against the torque the reduced equations need
///   at MuJoCo's state, in units of a first-order torque defect (see
///   `compare::torque`), outside the servos' settling: measured ≤ 0.64 on
///   the built-ins (0.15 N·m within the settling on locked-c1-negative),
///   up to 0.80 on random scenarios (the landfish integration test
///   `torque`); a 2 % error in m_h gives 2.8 on `locked`.
/// - Work–energy residual per step over dt·max(gross work, max T):
///   measured ≤ 0.91 (1/s) on the built-ins, up to 1.41 on random
///   scenarios, like every step-wise engine (τ half a step behind α).
/// - Convergence: first order (error ratios 1.93–2.04 per halving). The
///   trajectory extrapolated to dt → 0 from dt, dt/2, dt/4 still differs
///   from the reference in open loop: measured 1.2e-5 (locked), 1.8e-5
///   (sine), 4.1e-5 (locked-c1-negative), against the extrapolation's own
///   uncertainty of 3e-8 to 2e-6: MuJoCo's model is not exactly the reduced
///   equations at that level. The bound, 1e-4, is 2.4 × the largest.
pub const ACCURACY: Accuracy = Accuracy {
    agreement: Measured::new(
        1e-3,
        "open-loop target at dt = 1e-3; MuJoCo measured ≤ 4.8e-4",
    ),
    position: Some(Measured::new(
        1.2,
        "relative to the path, per step: measured ≤ 0.44 (built-ins), 0.76 (random sine)",
    )),
    slip_relative: Some(Measured::new(
        1.05,
        "acceleration-level friction, time constant 2·dt: measured 0.950",
    )),
    energy_drift: Some(Measured::new(
        1e-3,
        "measured ≤ 1.6e-4 (locked-c1-negative, 60 s)",
    )),
    hinge_error: Some(Measured::new(
        1e-4,
        "servo lag, second order: measured ≤ 5.1e-5",
    )),
    torque: Some(Measured::new(
        1.5,
        "first-order torque defect: measured ≤ 0.80",
    )),
    work_energy: Some(Measured::new(
        3.0,
        "one step's lag of τ behind α: measured ≤ 1.41",
    )),
    convergence: Some(Convergence {
        order: 1,
        model_error: Measured::new(
            1e-4,
            "extrapolated to dt → 0: measured ≤ 4.1e-5 in open loop",
        ),
    }),
};
