//! Diagnostics of both rapier variants on every built-in at dt = 1e-3:
//! lateral slip of the wheel and hinge tracking error, each judged by the
//! gate `compare::gates` builds
//! from the variant's stated accuracy (`rapier_model::accuracy`), which
//! these tests re-measure; and how far the impulse hinge comes apart.

use compare::gates::Quantity;
use models::Simulation;
use rapier_model::RapierImpulseEngine;

use crate::common::{builtin_judgements, builtins};

/// Asserts `quantity`'s gate on every built-in and variant where it
/// applies, printing each value; returns how many runs it applied to.
fn assert_gate(quantity: Quantity) -> usize {
    let mut applied = 0;
    for judgement in builtin_judgements() {
        for run in &judgement.runs {
            let Some(gate) = run.gate(quantity) else {
                continue;
            };
            applied += 1;
            println!(
                "{} {}: {} {:.3e} (limit {:e})",
                judgement.scenario.name,
                run.engine,
                quantity.label(),
                gate.value(),
                gate.limit()
            );
            assert!(
                !gate.exceeded(),
                "{} on {}: {} {:.3e} beyond {:e} ({})",
                judgement.scenario.name,
                run.engine,
                quantity.label(),
                gate.value(),
                gate.limit(),
                gate.basis()
            );
        }
    }
    applied
}

/// The slip over dt·max_t |v|(|θ̇| + |α|) (v the forward speed of T),
/// against both variants' `slip_relative` (0.55).
///
/// The wheel is a velocity constraint, met after each substep's velocity
/// solve; the substep's position update then turns the lateral axis by
/// θ̇·dt/n, and the anchor lags the contact point by v·(k−1)·dt/n in
/// substep k (see `rapier_model::SolverSettings`). For n = 4 the two leave
/// θ̇·v·dt·(n−2)/n at the end of the step: a coefficient of 1/2 with the
/// head locked, measured 0.500 on locked and locked-c1-negative
/// (rapier-impulse) and 0.484, 0.371 (rapier). A moving head adds its own
/// rate α to the scale; the measured coefficient is then 0.11–0.16 (sine,
/// heading, two-step). The limit allows 10 % over 1/2 because the maxima
/// of slip and scale need not coincide.
#[test]
fn lateral_slip_is_the_first_order_defect_of_the_velocity_constraint() {
    assert_eq!(assert_gate(Quantity::LateralSlipRelative), 14);
}

/// The hinge's tracking error against each variant's `hinge_error`.
///
/// The multibody's hinge is a generalized coordinate driven by a rigid
/// velocity row on its own velocity, aimed each step at the commanded
/// angle, so only rounding is left: measured at most 2.8e-14 (two-step,
/// 60 s), against 1e-12. `rapier-impulse`'s motor row is solved together
/// with the hinge's and the wheel's rows by one PGS sweep per substep, and
/// what the sweep leaves is corrected in the next step's target, so the
/// error stays at one step's residual: measured at most 5.75e-6 (two-step-20s;
/// 5.46e-6 on two-step),
/// 3.3e-6 (heading-k10), 1.4e-7 (sine), 4e-9 (locked), against 1.2e-5.
#[test]
fn hinge_tracks_the_command() {
    assert_eq!(assert_gate(Quantity::HingeError), 14);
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
        let mut sim = RapierImpulseEngine::default().simulation(&scenario);
        let mut separation: f64 = 0.0;
        let every = scenario.steps_per_sample();
        for _ in 0..scenario.steps() / every {
            sim.advance(every).expect("runs");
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
