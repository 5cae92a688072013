//! The hinge's velocity motor: how rapier's hinge is made to land on the
//! command that [`models::HingeCommand`] integrates from the controller
//! (evaluated every step on rapier's own state).
//!
//! The hinge is driven by a velocity motor without position gain and with
//! an effectively infinite damping gain, i.e. a rigid velocity constraint
//! on the hinge rate, solved by rapier together with the wheel (and, in
//! `rapier-impulse`, the hinge's own joint rows), so the reaction of the
//! head's acceleration on the tail is rapier's, not ours. Its target is the
//! constant rate that carries rapier's hinge from where it is, φ_n, onto the
//! commanded angle φ_c(n+1) at the end of the step:
//!
//! ```text
//! target = (φ_c(n+1) − φ_n)/dt,
//! ```
//!
//! the step's mean commanded rate (α_c(n) + α_c(n+1))/2 plus a
//! correction of whatever the solver left unresolved in the previous step.
//! The tracking error φ − φ_c is that residual, reported by
//! `hinge_error()`. rapier's hinge rate read back at t_n+1 is this mean
//! rate, which lags the commanded α_c(n+1) by dt/2·α̇: a first-order
//! lag of the kind every velocity of a semi-implicit Euler step has.

use models::CommandStep;

/// Damping gain of the hinge's velocity motor (rapier's acceleration-based
/// motor model, 1/s). rapier's motor row has compliance 1/(dt·damping)
/// relative to its effective mass; at a substep of 2.5e-4 s this gain makes
/// that 4e-9, a rigid constraint for every purpose here, while staying
/// finite (an infinite gain gives 0·∞ in rapier's coefficients).
pub const HINGE_MOTOR_DAMPING: f64 = 1e12;

/// The hinge rate target (rad/s) of a step: the rate that carries the
/// hinge from its angle `phi` (rad) at the step's start onto the command's
/// angle at the step's end, over the step `dt` (s).
pub fn motor_target(command: &CommandStep, phi: f64, dt: f64) -> f64 {
    (command.phi_end - phi) / dt
}
