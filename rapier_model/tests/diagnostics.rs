//! Diagnostics of both rapier variants on every built-in at dt = 1e-3:
//! lateral slip of the wheel, hinge tracking error, and kinetic-energy
//! drift with the head locked. Each bound is stated with the measurement
//! it comes from.

mod common;

use common::engines;
use models::{builtin, builtin_names, run, Scenario, Trajectory};

fn builtins() -> Vec<Scenario> {
    builtin_names()
        .into_iter()
        .map(|name| builtin(name).expect("a built-in"))
        .collect()
}

fn max_over(traj: &Trajectory, f: impl Fn(&models::Sample) -> f64) -> f64 {
    traj.samples.iter().map(f).fold(0.0, f64::max)
}

/// Coefficient of the slip bound |slip| ≤ c·dt·max_t |v|(|θ̇| + |α|) (m/s),
/// v the forward speed of T.
///
/// The wheel is a velocity constraint, met after each substep's velocity
/// solve; the substep's position update then turns the lateral axis by
/// θ̇·dt/n, and the anchor lags the contact point by v·(k−1)·dt/n in
/// substep k (see `rapier_model::SolverSettings`). For n = 4 the two leave
/// θ̇·v·dt·(n−2)/n at the end of the step: c = 1/2 with the head locked, and
/// measured exactly so (0.500 on locked and locked-c1-negative,
/// rapier-impulse). A moving head adds its own rate α to the scale; the
/// measured coefficient is then 0.11–0.16 (sine, heading, two-step). The
/// bound allows 10 % over 1/2 because the two maxima need not coincide.
const SLIP_COEFFICIENT: f64 = 0.55;

#[test]
fn lateral_slip_is_the_first_order_defect_of_the_velocity_constraint() {
    for scenario in builtins() {
        for (name, engine) in engines() {
            let traj = run(engine.as_ref(), &scenario).expect("rapier runs");
            let slip = max_over(&traj, |s| s.lateral_slip.abs());
            let scale = scenario.dt
                * max_over(&traj, |s| {
                    s.state.forward_speed().abs() * (s.state.theta_dot.abs() + s.state.alpha.abs())
                });
            println!(
                "{} {name}: max |slip| {slip:.2e} m/s = {:.3} · dt·max|v|(|θ̇|+|α|)",
                scenario.name,
                slip / scale
            );
            assert!(
                slip <= SLIP_COEFFICIENT * scale,
                "{} on {name}: slip {slip:.3e} beyond {SLIP_COEFFICIENT}·{scale:.3e}",
                scenario.name
            );
        }
    }
}

/// Hinge tracking bound of the multibody (rad). The hinge is a generalized
/// coordinate driven by a rigid velocity row on its own velocity, aimed each
/// step at the commanded angle, so only rounding is left: measured at most
/// 2.8e-14 (two-step, 60 s).
const MULTIBODY_HINGE_ERROR: f64 = 1e-12;
/// Hinge tracking bound of `rapier-impulse` (rad). Its motor row is solved
/// together with the hinge's and the wheel's rows by one PGS sweep per
/// substep, and what the sweep leaves is corrected in the next step's
/// target, so the error stays at one step's residual: measured at most
/// 5.8e-6 (two-step), 3.3e-6 (heading-k10), 1.4e-7 (sine), 4e-9 (locked).
/// The bound allows 2× the largest.
const IMPULSE_HINGE_ERROR: f64 = 1.2e-5;

#[test]
fn hinge_tracks_the_command() {
    for scenario in builtins() {
        for (name, engine) in engines() {
            let traj = run(engine.as_ref(), &scenario).expect("rapier runs");
            let error = max_over(&traj, |s| s.hinge_error.abs());
            let bound = if name == "rapier" {
                MULTIBODY_HINGE_ERROR
            } else {
                IMPULSE_HINGE_ERROR
            };
            println!("{} {name}: max |φ − φ_cmd| {error:.2e} rad", scenario.name);
            assert!(
                error <= bound,
                "{} on {name}: hinge error {error:.3e} beyond {bound:e}",
                scenario.name
            );
        }
    }
}

/// Bound on the relative kinetic-energy drift max_t |KE(t) − KE(0)|/KE(0)
/// with the head locked, where the reference conserves KE exactly (the
/// wheel's constraint force does no work). Measured at dt = 1e-3: locked
/// (20 s) 1.7e-5 (rapier), 2.7e-5 (rapier-impulse); locked-c1-negative
/// (60 s) 3.2e-4, 1.2e-4. The drift is first order (it halves with dt; see
/// `convergence.rs`); the bound allows 3× the largest.
const LOCKED_KE_DRIFT: f64 = 1e-3;

#[test]
fn kinetic_energy_is_conserved_with_the_head_locked() {
    for scenario in builtins() {
        if !matches!(scenario.control, models::Control::Locked) {
            continue;
        }
        for (name, engine) in engines() {
            let traj = run(engine.as_ref(), &scenario).expect("rapier runs");
            let ke0 = traj.samples[0].kinetic_energy;
            let drift = max_over(&traj, |s| (s.kinetic_energy - ke0).abs()) / ke0;
            println!(
                "{} {name}: KE0 {ke0:.4} J, max relative drift {drift:.2e}",
                scenario.name
            );
            assert!(
                drift <= LOCKED_KE_DRIFT,
                "{} on {name}: KE drift {drift:.3e}",
                scenario.name
            );
        }
    }
}

/// Bound on how far the impulse hinge comes apart (m). rapier holds the two
/// anchors together with the joint's default position feedback (1e6 Hz,
/// critically damped: the whole error is corrected within each substep),
/// so what remains is one substep's residual of the one-sweep PGS.
/// Measured at most 1.6e-6 (two-step), 1.0e-6 (heading-k10), 2.9e-8
/// (sine), 2.8e-9 (locked); the bound allows 2× the largest.
const IMPULSE_HINGE_SEPARATION: f64 = 3e-6;

#[test]
fn impulse_hinge_stays_together() {
    for scenario in builtins() {
        let mut sim = rapier_model::RapierImpulseEngine::default().simulation(&scenario);
        let mut separation: f64 = 0.0;
        let every = scenario.steps_per_sample();
        for _ in 0..scenario.steps() / every {
            models::Simulation::advance(&mut sim, every).expect("runs");
            separation = separation.max(sim.hinge_separation());
        }
        println!("{}: max hinge separation {separation:.2e} m", scenario.name);
        assert!(
            separation <= IMPULSE_HINGE_SEPARATION,
            "{}: hinge separation {separation:.3e} m",
            scenario.name
        );
    }
}
