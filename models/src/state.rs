//! The landfish's state: configuration (x, y, θ, φ), the hinge rate α = φ̇,
//! and the generalized velocities (ẋ, ẏ, θ̇).
//!
//! Frame: x, y are the world coordinates (m) of the tail's centre of mass T;
//! θ (rad) is the tail's heading from the world x axis, counter-clockwise;
//! φ (rad) is the head's angle relative to the tail, so that the head's
//! centre H is at T + b(cos(θ+φ), sin(θ+φ)). Angles are not wrapped.

use serde::{Deserialize, Serialize};

use crate::params::Params;

/// A full state sample at time `t` (s). Velocities in m/s and rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct State {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub phi: f64,
    /// Hinge rate α = φ̇ (rad/s).
    pub alpha: f64,
    pub x_dot: f64,
    pub y_dot: f64,
    pub theta_dot: f64,
}

impl State {
    /// The state's named scalar fields, in CSV column order; used to find and
    /// name the first non-finite value when a run diverges.
    pub fn named(&self) -> [(&'static str, f64); 9] {
        [
            ("t", self.t),
            ("x", self.x),
            ("y", self.y),
            ("theta", self.theta),
            ("phi", self.phi),
            ("alpha", self.alpha),
            ("x_dot", self.x_dot),
            ("y_dot", self.y_dot),
            ("theta_dot", self.theta_dot),
        ]
    }

    /// The first field that is NaN or infinite, if any.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        self.named().into_iter().find(|(_, v)| !v.is_finite())
    }

    /// Forward speed of T along the tail's axis, ẋ cos θ + ẏ sin θ (m/s).
    pub fn forward_speed(&self) -> f64 {
        self.x_dot * self.theta.cos() + self.y_dot * self.theta.sin()
    }

    /// Lateral velocity of the wheel's contact point, a distance `a` behind T:
    /// −sin θ·ẋ + cos θ·ẏ − a·θ̇ (m/s). Zero on the constraint surface (eq. 2).
    pub fn lateral_slip(&self, params: &Params) -> f64 {
        -self.theta.sin() * self.x_dot + self.theta.cos() * self.y_dot - params.a * self.theta_dot
    }

    /// Kinetic energy of both links from the Lagrangian (1) (J).
    pub fn kinetic_energy(&self, params: &Params) -> f64 {
        let psi = self.theta + self.phi;
        let psi_dot = self.theta_dot + self.alpha;
        let xh_dot = self.x_dot - params.b * psi.sin() * psi_dot;
        let yh_dot = self.y_dot + params.b * psi.cos() * psi_dot;
        0.5 * (params.m_t * (self.x_dot.powi(2) + self.y_dot.powi(2))
            + params.m_h * (xh_dot.powi(2) + yh_dot.powi(2))
            + params.i_t * self.theta_dot.powi(2)
            + params.i_h * psi_dot.powi(2))
    }

    /// World position of the head's centre H (m).
    pub fn head_position(&self, params: &Params) -> (f64, f64) {
        let psi = self.theta + self.phi;
        (self.x + params.b * psi.cos(), self.y + params.b * psi.sin())
    }

    /// World position of the wheel's ground contact point, `a` behind T (m).
    pub fn wheel_position(&self, params: &Params) -> (f64, f64) {
        (
            self.x - params.a * self.theta.cos(),
            self.y - params.a * self.theta.sin(),
        )
    }
}
