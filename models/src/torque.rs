//! The hinge torque τ (N·m): what the hinge actuator must apply to the head
//! for the hinge to accelerate at α̇, from the φ-equation of the Lagrangian
//! (1) with the constraint (2). The constraint has no φ component, so no
//! multiplier enters that equation; the tail's acceleration it needs comes
//! from the other three equations and the constraint's time derivative.
//!
//! Sign: τ acts on the head, positive counter-clockwise, and its reaction
//! −τ on the tail. The power the actuator delivers is τ·α; the wheel's
//! reaction does no work on the constraint surface, so T(t) − T(0) =
//! ∫τ·α dt.
//!
//! Derivation, in the tail's frame (u forward, n to the left; e the head's
//! axis, e⊥ its normal, ψ = θ + φ):
//!
//! ```text
//! a_T = A_u·u + A_n·n,   A_n = a·θ̈ + v·θ̇            (constraint, d/dt)
//! a_H = a_T + b·ψ̈·e⊥ − b·ψ̇²·e
//! u:  m_t·A_u + m_h·(u·a_H) = 0                      (no force along u)
//! n:  m_t·A_n + m_h·(n·a_H) = λ                      (the wheel's reaction)
//! θ:  I_t·θ̈ + I_h·ψ̈ + m_h·b·(e⊥·a_H) = −a·λ          (moments about T)
//! φ:  τ = I_h·ψ̈ + m_h·b·(e⊥·a_H)                     (the head alone)
//! ```
//!
//! with ψ̈ = θ̈ + α̇; the u equation gives A_u, the θ equation (λ from the
//! n equation) is linear in θ̈, and the φ equation then gives τ.

use crate::params::Params;
use crate::schedule::Schedule;
use crate::state::State;

/// The torque (N·m) the reduced model needs at a sample taken at `state`,
/// on the step grid of `dt` (s): with the hinge accelerating as the law of
/// the sample's last step commands at that state. The analytic engines
/// report it as their τ; the comparison's torque check holds every other
/// engine's τ against it.
pub fn sample_torque(params: &Params, schedule: &Schedule, dt: f64, state: &State) -> f64 {
    let step = (state.t / dt).round() as u64;
    let alpha_dot = schedule.law_before(step).alpha_dot(state.t, state.theta);
    params.hinge_torque(state, alpha_dot)
}

impl Params {
    /// The hinge torque (N·m) that makes the hinge accelerate at
    /// `alpha_dot` (rad/s²) from `state`, with the wheel rolling without
    /// slip. Uses the state's forward speed and turning rate as they are,
    /// so it applies to an engine's own (slightly slipping) state too.
    pub fn hinge_torque(&self, state: &State, alpha_dot: f64) -> f64 {
        let (m_h, i_t, i_h, a, b) = (self.m_h, self.i_t, self.i_h, self.a, self.b);
        let m = self.total_mass();
        let bm = b * m_h;
        let (sin_phi, cos_phi) = state.phi.sin_cos();
        let v = state.forward_speed();
        let theta_dot = state.theta_dot;
        let psi_dot = theta_dot + state.alpha;
        let psi_dot2 = psi_dot * psi_dot;
        // A_u = (b·m_h/M)·(ψ̈·sin φ + ψ̇²·cos φ): substituted below as
        // A_u = β·sin φ·θ̈ + A_u0.
        let beta = bm / m;
        let a_u0 = beta * (sin_phi * alpha_dot + psi_dot2 * cos_phi);
        // θ equation: c_theta·θ̈ + rest = 0.
        let c_theta =
            i_t + i_h + bm * b - bm * beta * sin_phi * sin_phi + 2.0 * a * bm * cos_phi + a * a * m;
        let rest = (i_h + bm * b) * alpha_dot - bm * sin_phi * a_u0
            + (bm * cos_phi + a * m) * v * theta_dot
            + a * bm * (cos_phi * alpha_dot - psi_dot2 * sin_phi);
        let theta_ddot = -rest / c_theta;
        let psi_ddot = theta_ddot + alpha_dot;
        let a_u = beta * sin_phi * theta_ddot + a_u0;
        let a_n = a * theta_ddot + v * theta_dot;
        // e⊥·a_H = −sin φ·A_u + cos φ·A_n + b·ψ̈.
        i_h * psi_ddot + bm * (-sin_phi * a_u + cos_phi * a_n + b * psi_ddot)
    }
}
