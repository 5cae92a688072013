//! The reduced equations of motion (8) with the reconstruction of x, y, θ.
//!
//! The state vector is [x, y, θ, φ, α, J_LT, J_RW] (units as in
//! [`models::state`] and [`models::momentum`]); the hinge acceleration α̇
//! comes from the control law of the current segment evaluated on this
//! state. Integrators set the law at the start of each segment between
//! switch times, so that a step ending exactly on a switch still uses the
//! law of the stage it belongs to (evaluating `Control` at the step's end
//! would apply the next stage's law there: an O(dt) error).

use models::{Law, Momenta, Params, State};
use nalgebra::SVector;
use ode_solvers::System;

/// The ODE state [x, y, θ, φ, α, J_LT, J_RW].
pub type Reduced = SVector<f64, 7>;

/// The right-hand side of eq. (8) for one parameter set and control law.
#[derive(Debug, Clone, Copy)]
pub struct ReducedSystem {
    pub params: Params,
    pub law: Law,
}

impl ReducedSystem {
    /// dy/dt at time `t` (s).
    pub fn derivative(&self, t: f64, y: &Reduced) -> Reduced {
        let p = &self.params;
        let (theta, phi, alpha) = (y[2], y[3], y[4]);
        let j = Momenta {
            j_lt: y[5],
            j_rw: y[6],
        };
        let theta_dot = p.theta_dot(j, phi, alpha);
        let psi_dot = theta_dot + alpha;
        let (sin_phi, cos_phi) = phi.sin_cos();
        let m = p.total_mass();
        // M·v, the forward momentum of the whole system: J_LT + b·m_h·sin φ·(θ̇ + α).
        let forward_momentum = j.j_lt + p.b * p.m_h * sin_phi * psi_dot;
        let v = forward_momentum / m;
        // aMθ̇ + b·m_h·cos φ·(θ̇ + α), the factor shared by J̇_LT and J̇_RW.
        let turning = p.a * m * theta_dot + p.b * p.m_h * cos_phi * psi_dot;
        let (sin_theta, cos_theta) = theta.sin_cos();
        let w = p.a * theta_dot;
        Reduced::from([
            v * cos_theta - w * sin_theta,
            v * sin_theta + w * cos_theta,
            theta_dot,
            alpha,
            self.law.alpha_dot(t, theta),
            theta_dot * turning,
            -turning * forward_momentum / m,
        ])
    }
}

impl System<f64, Reduced> for ReducedSystem {
    fn system(&self, t: f64, y: &Reduced, dy: &mut Reduced) {
        *dy = self.derivative(t, y);
    }
}

/// The ODE vector of a state on the constraint surface.
pub fn pack(params: &Params, s: &State) -> Reduced {
    let j = params.momenta(s);
    Reduced::from([s.x, s.y, s.theta, s.phi, s.alpha, j.j_lt, j.j_rw])
}

/// The full state at time `t` from the ODE vector.
pub fn unpack(params: &Params, t: f64, y: &Reduced) -> State {
    let j = Momenta {
        j_lt: y[5],
        j_rw: y[6],
    };
    let v = params.tail_velocity(j, y[2], y[3], y[4]);
    State {
        t,
        x: y[0],
        y: y[1],
        theta: y[2],
        phi: y[3],
        alpha: y[4],
        x_dot: v.x_dot,
        y_dot: v.y_dot,
        theta_dot: v.theta_dot,
    }
}
