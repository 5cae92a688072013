//! The commanded hinge: the controller's α̇ integrated by the harness, and
//! the velocity target that makes rapier's hinge land on it.
//!
//! Each step n, from t_n to t_n + dt, the controller's law in force at t_n
//! is evaluated once on rapier's own state at the start of the step, at
//! mid-step: at time t_n + dt/2 with the heading extrapolated there from
//! rapier's θ_n and θ̇_n,
//!
//! ```text
//! α̇_n = α̇(t_n + dt/2, θ_n + θ̇_n·dt/2),
//! α_cmd(n+1) = α_cmd(n) + dt·α̇_n,                       (midpoint rule)
//! φ_cmd(n+1) = φ_cmd(n) + dt·(α_cmd(n) + α_cmd(n+1))/2.  (trapezoid rule)
//! ```
//!
//! Both rules are second order, so the command itself is not where the
//! engine's first-order error comes from. That matters: with the plain
//! rule α̇(t_n, θ_n) and φ_cmd(n+1) = φ_cmd(n) + dt·α_cmd(n+1), the command
//! drifts from the exact φ(t) by about −dt/2·α̇(0)·t, a secular error that
//! put a random sine gait (seed 3, scenario 1) 1.6e-2 off in J_RW at
//! dt = 1e-3; with these rules it is 9e-4.
//!
//! The hinge is driven by a velocity motor without position gain and with
//! an effectively infinite damping gain, i.e. a rigid velocity constraint
//! on the hinge rate, solved by rapier together with the wheel (and, in
//! `rapier-impulse`, the hinge's own joint rows), so the reaction of the
//! head's acceleration on the tail is rapier's, not ours. Its target is the
//! constant rate that carries rapier's hinge from where it is, φ_n, onto the
//! commanded angle at the end of the step:
//!
//! ```text
//! target = (φ_cmd(n+1) − φ_n)/dt,
//! ```
//!
//! the step's mean commanded rate (α_cmd(n) + α_cmd(n+1))/2 plus a
//! correction of whatever the solver left unresolved in the previous step.
//! The tracking error φ − φ_cmd is that residual, reported by
//! `hinge_error()`. rapier's hinge rate read back at t_n+1 is this mean
//! rate, which lags the commanded α_cmd(n+1) by dt/2·α̇: a first-order
//! lag of the kind every velocity of a semi-implicit Euler step has.

use models::Control;

/// Damping gain of the hinge's velocity motor (rapier's acceleration-based
/// motor model, 1/s). rapier's motor row has compliance 1/(dt·damping)
/// relative to its effective mass; at a substep of 2.5e-4 s this gain makes
/// that 4e-9, a rigid constraint for every purpose here, while staying
/// finite (an infinite gain gives 0·∞ in rapier's coefficients).
pub(crate) const HINGE_MOTOR_DAMPING: f64 = 1e12;

/// The harness side of the hinge: the controller and its integrated command.
#[derive(Debug, Clone)]
pub(crate) struct HingeCommand {
    control: Control,
    dt: f64,
    /// Commanded hinge angle φ_cmd (rad) at the current step.
    pub(crate) phi: f64,
    /// Commanded hinge rate α_cmd (rad/s) at the current step.
    pub(crate) alpha: f64,
}

impl HingeCommand {
    pub(crate) fn new(control: Control, dt: f64, phi0: f64, alpha0: f64) -> Self {
        HingeCommand {
            control,
            dt,
            phi: phi0,
            alpha: alpha0,
        }
    }

    /// Advances the command over the step starting at `t` (s) from rapier's
    /// heading `theta` (rad), turning rate `theta_dot` (rad/s) and hinge
    /// angle `phi` (rad); returns the hinge rate target (rad/s) of the step.
    pub(crate) fn advance(&mut self, t: f64, theta: f64, theta_dot: f64, phi: f64) -> f64 {
        let half_step = 0.5 * self.dt;
        // The law in force over the step is the one from its start
        // (`Control::law_at`): a two-step switch inside the step takes
        // effect at the next step, never half-way.
        let alpha_dot = self
            .control
            .law_at(t)
            .alpha_dot(t + half_step, theta + half_step * theta_dot);
        let alpha_start = self.alpha;
        self.alpha += self.dt * alpha_dot;
        self.phi += half_step * (alpha_start + self.alpha);
        (self.phi - phi) / self.dt
    }
}
