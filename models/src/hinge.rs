//! The commanded hinge: the controller's α̇ integrated into a commanded
//! angle φ_c and rate α_c, for the engines that take a hinge command
//! (rapier's velocity motor, MuJoCo's servos, the benches' raw loops). The
//! analytic engines carry α in their own state and need none of this.
//!
//! Each step n, from t_n to t_{n+1} = t_n + dt, the law in force over the
//! step ([`Schedule::law_at`]) is evaluated once, at mid-step: at time
//! t_n + dt/2 with the engine's heading extrapolated there from its own θ_n
//! and θ̇_n,
//!
//! ```text
//! α̇_n = α̇(t_n + dt/2, θ_n + θ̇_n·dt/2),
//! α_c(n+1) = α_c(n) + dt·α̇_n,                      (midpoint rule)
//! φ_c(n+1) = φ_c(n) + dt·(α_c(n) + α_c(n+1))/2.     (trapezoid rule)
//! ```
//!
//! Both rules are second order, so the command is not where an engine's
//! first-order error comes from. With the plain rule α̇(t_n, θ_n) and
//! φ_c(n+1) = φ_c(n) + dt·α_c(n+1), the command drifts from the exact φ(t)
//! by about −dt/2·α̇(0)·t: a random sine gait drifted 1.6e-2 in J_RW at
//! dt = 1e-3 on rapier, 9e-4 with these rules.

use crate::control::Law;
use crate::scenario::Scenario;
use crate::schedule::{Schedule, Switch};

/// The command over one step: where it starts and where it ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandStep {
    /// φ_c (rad) and α_c (rad/s) at the step's start.
    pub phi_start: f64,
    pub alpha_start: f64,
    /// φ_c (rad) and α_c (rad/s) at the step's end.
    pub phi_end: f64,
    pub alpha_end: f64,
}

impl CommandStep {
    /// The command a fraction `s` (0 to 1) into the step of `dt` (s): α_c
    /// linear between the step's ends and φ_c its integral, which meets
    /// `phi_end` at s = 1 (the trapezoid rule above is exact for it). For
    /// engines that take several physics steps per step.
    pub fn at(&self, s: f64, dt: f64) -> (f64, f64) {
        let tau = s * dt;
        let slope = (self.alpha_end - self.alpha_start) / dt;
        (
            self.phi_start + self.alpha_start * tau + 0.5 * slope * tau * tau,
            self.alpha_start + slope * tau,
        )
    }
}

/// The integrated hinge command of one run.
#[derive(Debug, Clone)]
pub struct HingeCommand {
    schedule: Schedule,
    dt: f64,
    steps_done: u64,
    phi: f64,
    alpha: f64,
}

impl HingeCommand {
    /// The command of `scenario`, starting at its initial φ and α.
    pub fn new(scenario: &Scenario) -> HingeCommand {
        HingeCommand {
            schedule: scenario.schedule(),
            dt: scenario.dt,
            steps_done: 0,
            phi: scenario.initial.phi,
            alpha: scenario.initial.alpha,
        }
    }

    /// Commanded hinge angle φ_c (rad) now.
    pub fn phi(&self) -> f64 {
        self.phi
    }

    /// Commanded hinge rate α_c (rad/s) now.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The switches the run has taken so far.
    pub fn switches(&self) -> Vec<Switch> {
        self.schedule.switches().to_vec()
    }

    /// The law in force over the next step.
    pub fn law(&self) -> Law {
        self.schedule.law_at(self.steps_done)
    }

    /// Advances the command over the next step from the engine's heading
    /// θ (rad) and turning rate θ̇ (rad/s) at the step's start.
    pub fn advance(&mut self, theta: f64, theta_dot: f64) -> CommandStep {
        // A stage that ends when settled ends on the engine's own heading.
        self.schedule.observe(self.steps_done, theta, theta_dot);
        let half = 0.5 * self.dt;
        let t = self.steps_done as f64 * self.dt;
        let alpha_dot = self.law().alpha_dot(t + half, theta + half * theta_dot);
        let (phi_start, alpha_start) = (self.phi, self.alpha);
        self.alpha += self.dt * alpha_dot;
        self.phi += half * (alpha_start + self.alpha);
        self.steps_done += 1;
        CommandStep {
            phi_start,
            alpha_start,
            phi_end: self.phi,
            alpha_end: self.alpha,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_a_step_the_command_runs_from_its_start_to_its_end() {
        let step = CommandStep {
            phi_start: 0.3,
            alpha_start: -1.0,
            phi_end: 0.3 + 0.01 * (-1.0 + 2.0) / 2.0,
            alpha_end: 2.0,
        };
        assert_eq!(step.at(0.0, 0.01), (0.3, -1.0));
        let (phi, alpha) = step.at(1.0, 0.01);
        assert!((phi - step.phi_end).abs() < 1e-16 && (alpha - 2.0).abs() < 1e-15);
        let (_, alpha) = step.at(0.25, 0.01);
        assert!((alpha + 0.25).abs() < 1e-15);
    }

    /// A sine gait in open loop: the command's φ_c must follow the exact
    /// φ(t) of α̇ = −A·sin(ωt) at second order in dt.
    #[test]
    fn the_command_is_second_order() {
        let mut s = crate::builtin("sine").expect("built-in");
        s.duration = 2.0;
        let Law::Sine {
            amplitude,
            omega,
            phase,
        } = s.schedule().law_at(0)
        else {
            panic!("sine is a sine law");
        };
        let exact = |t: f64| {
            // φ = φ0 + α0·t + A/ω²·(sin(ωt + p) − sin p) − A/ω·cos p·t
            s.initial.phi
                + s.initial.alpha * t
                + amplitude / (omega * omega) * ((omega * t + phase).sin() - phase.sin())
                - amplitude / omega * phase.cos() * t
        };
        let error = |dt: f64| {
            let mut run = s.clone();
            run.dt = dt;
            let mut command = HingeCommand::new(&run);
            let steps = (run.duration / dt).round() as u64;
            for _ in 0..steps {
                command.advance(0.0, 0.0);
            }
            (command.phi() - exact(run.duration)).abs()
        };
        let ratio = error(2e-3) / error(1e-3);
        assert!((3.8..4.2).contains(&ratio), "error ratio {ratio}");
    }
}
