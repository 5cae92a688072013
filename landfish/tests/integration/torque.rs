//! The hinge torque checks on every engine: on random scenarios of every
//! control kind, each engine's τ agrees with the torque the reduced model
//! needs at its own state and its work–energy balance holds, within the
//! limits its accuracy states; and on the reference the balance holds to
//! the quadrature's accuracy, so τ and T are each other's check. A 2 %
//! wrong parameter fails the torque check at once with the head locked.

use compare::mutant::{Mutant, Param};
use compare::torque::{torque_check, work_energy};
use landfish::engines::{Role, ENGINES};
use models::Scenario;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::common::random_scenario;

/// The torque and work–energy limits every engine of the registry states.
fn limits(accuracy: &models::Accuracy) -> (f64, f64) {
    let stated = |m: Option<models::Measured>| m.expect("every engine states it").limit;
    (stated(accuracy.torque), stated(accuracy.work_energy))
}

fn random_scenarios() -> Vec<Scenario> {
    let mut rng = ChaCha8Rng::seed_from_u64(1616);
    (0..6)
        .flat_map(|_| (0..4).collect::<Vec<_>>())
        .map(|kind| random_scenario(&mut rng, kind))
        .collect()
}

#[test]
fn every_engine_meets_its_torque_and_work_limits_on_random_scenarios() {
    let mut beyond = Vec::new();
    for (i, mut s) in random_scenarios().into_iter().enumerate() {
        s.name = format!("{}-{i}", s.name);
        for entry in ENGINES {
            let Role::Compared(accuracy) = entry.role else {
                continue;
            };
            let (torque_limit, work_limit) = limits(&accuracy);
            let engine = (entry.build)();
            let run = models::run(engine.as_ref(), &s)
                .unwrap_or_else(|e| panic!("{} on {}: {e}", entry.name, s.name));
            let torque = torque_check(&s, &run).expect("every engine reports τ");
            let work = work_energy(&s, &run).expect("every engine reports τ");
            let (t, w) = (torque.per_step_change(s.dt), work.per_step(s.dt));
            println!(
                "{} {}: torque {t:.3e} at {:.2} s (limit {}), work–energy {w:.3e} (limit {})",
                s.name, entry.name, torque.t_max, torque_limit, work_limit
            );
            if t > torque_limit {
                beyond.push(format!("{} {}: torque {t}", s.name, entry.name));
            }
            if w > work_limit {
                beyond.push(format!("{} {}: work–energy {w}", s.name, entry.name));
            }
        }
    }
    assert!(beyond.is_empty(), "beyond the stated limits: {beyond:#?}");
}

/// The reference's τ and its kinetic energy, each computed from the state
/// by its own formula, close the balance T(t) − T(0) = ∫τ·α dt to the
/// quadrature's error: measured ≤ 4.8e-13 of max T with smooth laws (1 ms
/// samples), where a τ with any term wrong by 1 % leaves 1e-3 or more; on
/// two-step runs, whose torque jumps at the switch, ≤ 9.2e-11.
#[test]
fn the_reference_closes_the_work_energy_balance() {
    let reference = (landfish::engines::reference().build)();
    let (mut smooth, mut switching) = (0.0f64, 0.0f64);
    for (i, mut s) in random_scenarios().into_iter().enumerate() {
        s.sample = s.dt;
        let run = models::run(reference.as_ref(), &s).expect("the reference runs");
        let w = work_energy(&s, &run).expect("the reference reports τ");
        println!("{} {i}: residual {:.2e} of max T", s.name, w.relative());
        if matches!(s.control, models::Control::TwoStep { .. }) {
            switching = switching.max(w.relative());
        } else {
            smooth = smooth.max(w.relative());
        }
    }
    assert!(smooth <= 1e-11, "smooth laws: {smooth:e}");
    assert!(switching <= 1e-9, "two-step: {switching:e}");
}

#[test]
fn a_two_percent_wrong_parameter_fails_the_torque_check_with_the_head_locked() {
    let s = models::builtin("locked").expect("built-in");
    let mut undetected = Vec::new();
    for entry in ENGINES {
        let Role::Compared(accuracy) = entry.role else {
            continue;
        };
        let (torque_limit, _) = limits(&accuracy);
        for param in Param::ALL {
            for factor in [0.98, 1.02] {
                let mutant = Mutant::new((entry.build)(), vec![(param, factor)], None);
                let run = models::run(&mutant, &s).expect("the mutant runs");
                let t = torque_check(&s, &run)
                    .expect("every engine reports τ")
                    .per_step_change(s.dt);
                let name = format!("{}+{}*{factor}", entry.name, param.name());
                println!("{name}: torque {t:.2} (limit {torque_limit})");
                if t <= torque_limit {
                    undetected.push(name);
                }
            }
        }
    }
    assert!(undetected.is_empty(), "not caught: {undetected:?}");
}
