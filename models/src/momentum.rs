//! The nonholonomic momenta J_LT and J_RW (eq. 5) and the maps between them
//! and the generalized velocities.
//!
//! J_LT (kg·m/s) is the momentum along the wheel's rolling direction; J_RW
//! (kg·m²/s) is the angular momentum about the wheel's contact point.

use serde::{Deserialize, Serialize};

use crate::params::Params;
use crate::state::State;

/// The two nonholonomic momenta.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Momenta {
    pub j_lt: f64,
    pub j_rw: f64,
}

/// Generalized velocities (ẋ, ẏ, θ̇) of the tail (m/s, m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TailVelocity {
    pub x_dot: f64,
    pub y_dot: f64,
    pub theta_dot: f64,
}

impl Params {
    /// J_LT and J_RW from a state (eq. 5). Defined for any velocities; on
    /// the constraint surface it is inverted by [`Params::tail_velocity`].
    pub fn momenta(&self, s: &State) -> Momenta {
        let m = self.total_mass();
        let (a, b, m_h) = (self.a, self.b, self.m_h);
        let psi = s.theta + s.phi;
        let psi_dot = s.theta_dot + s.alpha;
        let j_lt = m * (s.x_dot * s.theta.cos() + s.y_dot * s.theta.sin())
            - b * m_h * s.phi.sin() * psi_dot;
        let j_rw = -(a * m * s.theta.sin() + b * m_h * psi.sin()) * s.x_dot
            + (a * m * s.theta.cos() + b * m_h * psi.cos()) * s.y_dot
            + self.total_inertia() * s.theta_dot
            + self.i_h * s.alpha
            + b * m_h * (b + a * s.phi.cos()) * psi_dot;
        Momenta { j_lt, j_rw }
    }

    /// θ̇ = N/D (eq. 8), the tail's turning rate on the constraint surface.
    pub fn theta_dot(&self, j: Momenta, phi: f64, alpha: f64) -> f64 {
        self.n(j.j_lt, j.j_rw, phi, alpha) / self.d(phi)
    }

    /// Forward speed v = ẋ cos θ + ẏ sin θ of T, from J_LT (eq. 5).
    pub fn forward_speed(&self, j_lt: f64, phi: f64, alpha: f64, theta_dot: f64) -> f64 {
        (j_lt + self.b * self.m_h * phi.sin() * (theta_dot + alpha)) / self.total_mass()
    }

    /// The inverse of eq. 5 on the constraint surface: the tail velocity
    /// that has momenta `j` at heading θ, hinge angle φ and hinge rate α.
    /// The lateral velocity of T is a·θ̇, so the wheel does not slip.
    pub fn tail_velocity(&self, j: Momenta, theta: f64, phi: f64, alpha: f64) -> TailVelocity {
        let theta_dot = self.theta_dot(j, phi, alpha);
        let v = self.forward_speed(j.j_lt, phi, alpha, theta_dot);
        let w = self.a * theta_dot;
        let (s, c) = theta.sin_cos();
        TailVelocity {
            x_dot: v * c - w * s,
            y_dot: v * s + w * c,
            theta_dot,
        }
    }

    /// The Lyapunov function V = (J_RW + c2/M·J_LT)² (eq. 11) for a head
    /// locked at φ0.
    pub fn lyapunov(&self, j: Momenta, phi0: f64) -> f64 {
        (j.j_rw + self.c2(phi0) / self.total_mass() * j.j_lt).powi(2)
    }
}
