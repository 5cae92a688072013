//! The hinge torque τ rapier applied over a step, read from the head's own
//! motion. rapier does not write a multibody joint's motor impulse back
//! (0.36.1: "no impulse writeback for internal constraints"), so τ is
//! taken from the one body the hinge alone acts on: the head. Its
//! Newton–Euler equations with the hinge's force F at T, b behind H along
//! the head's axis e, are m_h·a_H = F and I_h·ψ̈ = τ − b·e × F, so over a
//! step
//!
//! ```text
//! τ·dt = I_h·Δψ̇ + m_h·b·(e × Δv_H),
//! ```
//!
//! with e taken at mid-step (the mean of its directions before and after):
//! a second-order rule for the step's mean torque. Nothing of the reduced
//! model enters; the comparison's torque check holds it against the
//! torque the reduced equations need.

use models::Params;
use rapier2d_f64::prelude::*;

/// The head's velocity and axis at one instant.
#[derive(Debug, Clone, Copy)]
pub struct HeadMotion {
    /// Velocity of the head's centre H (m/s).
    linvel: Vector,
    /// The head's angular velocity ψ̇ (rad/s).
    angvel: f64,
    /// The head's unit axis e, from T towards H.
    axis: Vector,
}

impl HeadMotion {
    /// The motion of the head body now.
    pub fn of(head: &RigidBody) -> HeadMotion {
        HeadMotion {
            linvel: head.linvel(),
            angvel: head.angvel(),
            axis: *head.rotation() * Vector::X,
        }
    }
}

/// The mean hinge torque (N·m) over a step of `dt` (s) that took the head
/// from `before` to `after`.
pub fn hinge_torque(params: &Params, before: HeadMotion, after: HeadMotion, dt: f64) -> f64 {
    let e = (before.axis + after.axis).normalize();
    let dv = after.linvel - before.linvel;
    let e_cross_dv = e.x * dv.y - e.y * dv.x;
    (params.i_h * (after.angvel - before.angvel) + params.m_h * params.b * e_cross_dv) / dt
}
