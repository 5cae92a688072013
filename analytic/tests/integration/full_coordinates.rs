//! An independent formulation: the full coordinates (x, y, θ, φ) with a
//! Lagrange multiplier λ for the wheel constraint, derived from the
//! Lagrangian (1) and the constraint (2) alone, never from eq. (8). With φ̈
//! prescribed by the controller, the equations for (ẍ, ÿ, θ̈, λ) are
//!
//! ```text
//!   M ẍ            − m_h b sinψ θ̈ + sinθ λ = m_h b sinψ u + m_h b cosψ ψ̇²
//!          M ÿ     + m_h b cosψ θ̈ − cosθ λ = −m_h b cosψ u + m_h b sinψ ψ̇²
//!  −m_h b sinψ ẍ + m_h b cosψ ÿ + I₃₃ θ̈ + a λ = −I₃₄ u
//!  −sinθ ẍ + cosθ ÿ − a θ̈                    = θ̇ (cosθ ẋ + sinθ ẏ)
//! ```
//!
//! with ψ = θ + φ, u = φ̈ = α̇, I₃₃ = m_h b² + I_t + I_h, I₃₄ = m_h b² + I_h;
//! the last row is the time derivative of the constraint. The reduced model
//! must agree with it to 1e-9 on random parameters and every control kind.

use crate::common;

use analytic::AdaptiveEngine;
use models::{Law, Params, Scenario, State};
use nalgebra::{Matrix4, SVector, Vector4};
use ode_solvers::dop853::Dop853;
use ode_solvers::dop_shared::OutputType;
use ode_solvers::System;

/// [x, y, θ, φ, ẋ, ẏ, θ̇, α, t]: time is a state variable because
/// ode_solvers 0.6.2's DOP853 mis-times its twelfth stage (see
/// `analytic::adaptive`), which only an autonomous system escapes.
type Full = SVector<f64, 9>;

/// Tolerance of both integrations in this test: two orders below the
/// agreement asked for, so that the comparison measures the formulations
/// and not the integrators (the closed loops amplify a 1e-12 error to about
/// 1e-9 over tens of seconds, see the rapier and MuJoCo sensitivity notes).
const TIGHT: f64 = 1e-13;
/// The agreement the reduced model must show with the full one.
const AGREEMENT: f64 = 1e-9;

struct FullSystem {
    params: Params,
    law: Law,
}

impl FullSystem {
    fn accelerations(&self, z: &Full) -> (Vector4<f64>, f64) {
        let p = &self.params;
        let t = z[8];
        let (theta, phi) = (z[2], z[3]);
        let (x_dot, y_dot, theta_dot, alpha) = (z[4], z[5], z[6], z[7]);
        let u = self.law.alpha_dot(t, theta);
        let psi = theta + phi;
        let psi_dot = theta_dot + alpha;
        let (s, c) = psi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let mb = p.m_h * p.b;
        let m = p.total_mass();
        let i33 = p.m_h * p.b * p.b + p.i_t + p.i_h;
        let i34 = p.m_h * p.b * p.b + p.i_h;
        #[rustfmt::skip]
        let lhs = Matrix4::new(
            m,        0.0,     -mb * s, st,
            0.0,      m,        mb * c, -ct,
            -mb * s,  mb * c,   i33,    p.a,
            -st,      ct,      -p.a,    0.0,
        );
        let rhs = Vector4::new(
            mb * s * u + mb * c * psi_dot * psi_dot,
            -mb * c * u + mb * s * psi_dot * psi_dot,
            -i34 * u,
            theta_dot * (ct * x_dot + st * y_dot),
        );
        let solution = lhs
            .lu()
            .solve(&rhs)
            .expect("the constrained mass matrix is invertible");
        (solution, u)
    }
}

impl System<f64, Full> for FullSystem {
    fn system(&self, _solver_time: f64, z: &Full, dz: &mut Full) {
        let (acc, u) = self.accelerations(z);
        *dz = Full::from([z[4], z[5], z[6], z[7], acc[0], acc[1], acc[2], u, 1.0]);
    }
}

/// Integrates the full model and samples it at the scenario's sample times,
/// restarting at each two-step switch as the reduced model does.
fn full_states(scenario: &Scenario) -> Vec<State> {
    let s0 = scenario.initial.state(&scenario.params);
    let mut z = Full::from([
        s0.x,
        s0.y,
        s0.theta,
        s0.phi,
        s0.x_dot,
        s0.y_dot,
        s0.theta_dot,
        s0.alpha,
        0.0,
    ]);
    let mut t = 0.0;
    let mut at_step = 0;
    let mut out = vec![s0];
    let schedule = scenario.schedule();
    for step in scenario.sample_steps().into_iter().skip(1) {
        let mut stops: Vec<u64> = schedule
            .switch_steps()
            .filter(|&s| s > at_step && s < step)
            .collect();
        stops.push(step);
        for stop_step in stops {
            let stop = stop_step as f64 * scenario.dt;
            let system = FullSystem {
                params: scenario.params,
                law: schedule.law_at(at_step),
            };
            at_step = stop_step;
            let mut solver = Dop853::new(system, t, stop, 0.0, z, TIGHT, TIGHT);
            solver.set_output(OutputType::Sparse);
            solver
                .integrate()
                .expect("full-coordinate integration succeeds");
            z = *solver.y_out().last().unwrap();
            t = stop;
        }
        out.push(State {
            t,
            x: z[0],
            y: z[1],
            theta: z[2],
            phi: z[3],
            alpha: z[7],
            x_dot: z[4],
            y_dot: z[5],
            theta_dot: z[6],
        });
    }
    out
}

fn reduced_states(scenario: &Scenario) -> Vec<State> {
    let engine = AdaptiveEngine {
        rtol: TIGHT,
        atol: TIGHT,
    };
    let trajectory = models::run(&engine, scenario).expect("reduced run succeeds");
    trajectory.samples.iter().map(|s| s.state).collect()
}

fn check(scenario: &Scenario) {
    let full = full_states(scenario);
    let reduced = reduced_states(scenario);
    let p = &scenario.params;
    let mut worst: f64 = 0.0;
    let mut worst_slip: f64 = 0.0;
    for (f, r) in full.iter().zip(&reduced) {
        let (jf, jr) = (p.momenta(f), p.momenta(r));
        let diffs = [
            f.x - r.x,
            f.y - r.y,
            f.theta - r.theta,
            f.phi - r.phi,
            f.alpha - r.alpha,
            jf.j_lt - jr.j_lt,
            jf.j_rw - jr.j_rw,
        ];
        worst = diffs.iter().fold(worst, |w, d| w.max(d.abs()));
        worst_slip = worst_slip.max(f.lateral_slip(p).abs());
    }
    println!(
        "{} ({:?}): max |full − reduced| = {worst:.3e}, full-model slip ≤ {worst_slip:.3e}",
        scenario.name, scenario.params
    );
    assert!(
        worst <= AGREEMENT,
        "{}: full and reduced models differ by {worst:e} > {AGREEMENT:e}",
        scenario.name
    );
}

#[test]
fn reduced_equations_match_full_coordinates_on_builtins() {
    for name in models::builtin_names() {
        let mut scenario = models::builtin(name).unwrap();
        // 20 s of each: long enough for every regime of the figures to show.
        scenario.duration = scenario.duration.min(20.0);
        scenario.sample = 0.1;
        check(&scenario);
    }
}

#[test]
fn reduced_equations_match_full_coordinates_on_random_cases() {
    let mut rng = common::rng(2);
    for kind in ["locked", "sine", "heading", "two_step"] {
        for _ in 0..3 {
            let scenario = common::random_scenario(&mut rng, kind, 10.0);
            check(&scenario);
        }
    }
}

#[test]
fn full_model_keeps_the_wheel_from_slipping() {
    // Guards the test itself: if the full model did not enforce eq. (2) the
    // comparison above would be meaningless.
    let scenario = models::builtin("sine").unwrap();
    let full = full_states(&scenario);
    let worst = full
        .iter()
        .map(|s| s.lateral_slip(&scenario.params).abs())
        .fold(0.0, f64::max);
    // Drift of the index-reduced constraint is integration error, O(TIGHT·t).
    assert!(worst < 1e-10, "full model slips at {worst:e} m/s");
}
