//! The accuracy the MuJoCo model states of itself at dt = 1e-3 s, measured
//! against the analytic reference; the comparison's gates are built from
//! these numbers. The integration tests re-measure each by applying those
//! gates to every built-in (`tests/integration/agreement.rs`); the
//! measurements are collected in `docs/mujoco-model.md`, *Accuracy*.

use models::{Accuracy, Convergence, Measured};

/// All at 4 MuJoCo steps a harness step ([`crate::Settings::substeps`]);
/// the numbers at one step a harness step are in `docs/mujoco-model.md`.
/// - Agreement: measured max |ΔJ_LT|, |ΔJ_RW|, |Δθ| 6.0e-5 (locked),
///   1.19e-4 (sine), 6.3e-5 (locked-c1-negative); the bound is the
///   project's open-loop target at dt = 1e-3.
/// - Position in open loop, max |Δx|, |Δy| over L·dt·max(|θ̇| + |α| +
///   |v|/a): measured 0.027–0.078 on the built-ins, up to 0.19 on 16 random
///   open-loop scenarios (the landfish integration test `position`).
/// - Slip: MuJoCo enforces the wheel's friction at the acceleration level
///   without a J̇q̇ term, so the turning constraint direction leaves a
///   steady slip; with solref's time constant at 2 physics steps h = dt/4
///   it is about h·|v|·|θ̇|: measured 0.2375 (= 0.950/4) of
///   dt·max|v|(|θ̇| + |α|) with the head locked, 0.054–0.068 with it
///   moving.
/// - Hinge: position and velocity servos with gains from the hinge's
///   effective inertia over the physics step: second order in dt, measured
///   ≤ 3.2e-6 rad (two-step).
/// - Torque: the servos' force on the hinge (computed at each Euler step's
///   start and held over it, averaged over the harness step) against the
///   torque the reduced equations need at MuJoCo's state, in units of a
///   first-order torque defect (see `compare::torque`), outside the
///   servos' settling: measured ≤ 0.37 on the built-ins, up to 0.50 on
///   random scenarios (the landfish integration test `torque`); a 2 %
///   error in m_h gives 3.1 on `locked`.
/// - Work–energy residual per step over dt·max(gross work, max T):
///   measured ≤ 0.87 (1/s) on the built-ins, up to 1.39 on random
///   scenarios, like every step-wise engine (τ half a step behind α).
/// - Convergence: first order. The trajectory extrapolated to dt → 0 from
///   dt, dt/2, dt/4 still differs from the reference in open loop:
///   measured 1.2e-5 (locked), 1.6e-5 (sine), 4.2e-5 (locked-c1-negative):
///   MuJoCo's model is not exactly the reduced equations at that level.
///   The bound, 1e-4, is 2.4 × the largest.
pub const ACCURACY: Accuracy = Accuracy {
    stated_dt: Some(models::STATED_DT),
    measured_on_scenario: false,
    // In units that carry over (max |Δq| / (dt·Ω·V_q), see
    // `Accuracy::agreement_relative`): measured 0.043–0.15 on the open-loop
    // built-ins and up to 0.29 on 8 random locked and sine scenarios (rapier's
    // worst 0.30); 1 stands 3.4× above it.
    agreement_relative: Some(Measured::new(
        1.0,
        "per-step defect dt·Ω·V, summed over each quantity's travel: MuJoCo measured ≤ 0.29",
    )),
    agreement: Measured::new(
        1e-3,
        "open-loop target at dt = 1e-3; MuJoCo measured ≤ 1.2e-4",
    ),
    position: Some(Measured::new(
        0.4,
        "relative to the path, per step: measured ≤ 0.078 (built-ins), 0.19 (random)",
    )),
    slip_relative: Some(Measured::new(
        0.3,
        "acceleration-level friction, time constant 2 physics steps: 0.950/4 measured",
    )),
    hinge_error: Some(Measured::new(
        1e-4,
        "servo lag, second order: measured ≤ 3.2e-6",
    )),
    torque: Some(Measured::new(
        1.0,
        "first-order torque defect: measured ≤ 0.50",
    )),
    own_torque: false,
    work_energy: Some(Measured::new(
        3.0,
        "one step's lag of τ behind α: measured ≤ 1.39",
    )),
    convergence: Some(Convergence {
        order: 1,
        model_error: Measured::new(
            1e-4,
            "extrapolated to dt → 0: measured ≤ 4.2e-5 in open loop",
        ),
    }),
};
