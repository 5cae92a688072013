//! Minimal reproductions of the two rapier 0.36.1 behaviours that broke the
//! naive multibody landfish (its momenta and heading off by about 2 on
//! `locked`), and the check that `RapierEngine`'s workarounds are what
//! fixes it.
//!
//! These tests assert rapier's behaviour as it is. If one fails after a
//! rapier upgrade, rapier has changed: re-measure, and drop the matching
//! workaround in `rapier_model::multibody` if it is no longer needed.

use compare::difference::Differences;
use models::run;
use rapier2d_f64::prelude::*;
use rapier_model::{MultibodyFixes, RapierEngine};

use crate::common::{builtin, reference};

/// Two unit bodies, gravity off, at rest, the root turned by `root_angle`,
/// joined by a revolute multibody joint; returns the world and the root.
fn two_link_multibody(root_angle: f64) -> (PhysicsWorld, RigidBodyHandle, MultibodyJointHandle) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    let body = |pose: Pose| {
        RigidBodyBuilder::dynamic()
            .pose(pose)
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 1.0))
            .build()
    };
    let root = world
        .bodies
        .insert(body(Pose::new(Vector::ZERO, root_angle)));
    let (s, c) = root_angle.sin_cos();
    let child = world
        .bodies
        .insert(body(Pose::new(Vector::new(c, s), root_angle)));
    let joint = RevoluteJointBuilder::new()
        .local_anchor1(Vector::ZERO)
        .local_anchor2(Vector::new(-1.0, 0.0))
        .build();
    let handle = world
        .multibody_joints
        .insert(root, child, joint, true)
        .expect("a valid joint");
    (world, root, handle)
}

/// A 2D multibody whose dynamic root starts turned by 0.5 rad, at rest and
/// with no force, is turned back to 0 by its first step: the free root
/// joint takes the body's rotation but not its angle coordinate, which
/// stays 0, and the integrator rebuilds the rotation from that coordinate.
#[test]
fn a_free_multibody_root_loses_its_initial_rotation() {
    let (mut world, root, _) = two_link_multibody(0.5);
    world.step();
    let angle = world.bodies[root].rotation().angle();
    println!("root angle after one step from 0.5 rad at rest: {angle}");
    assert!(angle.abs() < 1e-12, "rapier kept the rotation: {angle}");
}

/// The workaround: displacing the root's angle coordinate by the initial
/// angle makes coordinate and rotation agree, and the rotation is kept.
#[test]
fn seeding_the_root_angle_coordinate_keeps_the_rotation() {
    let (mut world, root, handle) = two_link_multibody(0.5);
    let (multibody, _) = world.multibody_joints.get_mut(handle).expect("inserted");
    multibody.apply_displacements(&[0.0, 0.0, 0.5, 0.0]);
    world.step();
    let angle = world.bodies[root].rotation().angle();
    assert!((angle - 0.5).abs() < 1e-12, "rotation {angle}");
}

/// Every free angular degree of freedom of a multibody gets a joint damping
/// of 0.1 by default (the root's rotation and the revolute joint here), so
/// a multibody spinning freely with no force slows down.
#[test]
fn multibody_angular_dofs_are_damped_by_default() {
    let (mut world, root, handle) = two_link_multibody(0.0);
    let (multibody, _) = world.multibody_joints.get_mut(handle).expect("inserted");
    let damping: Vec<f64> = multibody.damping().iter().copied().collect();
    assert_eq!(damping, vec![0.0, 0.0, 0.1, 0.1], "(x, y, θ, φ) damping");
    // Spin the pair rigidly at 1 rad/s about the root's origin.
    multibody
        .generalized_velocity_mut()
        .copy_from_slice(&[0.0, 0.0, 1.0, 0.0]);
    world.integration_parameters.dt = 1e-3;
    for _ in 0..1000 {
        world.step();
    }
    let spin = world.bodies[root].angvel();
    println!("spin after 1 s from 1 rad/s with no force: {spin}");
    assert!(spin < 0.99, "not damped: {spin}");
}

/// The landfish built as a plain multibody (neither workaround) fails on
/// `locked`. Measured max |ΔJ_LT|, |ΔJ_RW|, |Δθ| and slip:
/// - neither: 1.97, 2.19, 4.97, slip 3.5e-2 m/s. The tail starts at θ0 = π
///   and the first substep turns it to 0 with its velocity kept, so the
///   first step's no-slip solve was for a contact point now at the other
///   end of the tail (slip 2a·θ̇0), and the run continues from a wrong state;
/// - zero damping only: the same (1.97, 2.19, 4.97);
/// - seeded root angle only: 0.19, 0.14, 0.16, slip 1.2e-5 (the viscous
///   torque 0.1·θ̇ on the heading);
/// - both: 3.3e-5, 2.1e-5, 1.1e-5, slip 1.2e-5.
#[test]
fn the_naive_multibody_fails_and_both_fixes_are_needed() {
    let scenario = builtin("locked", 1e-3);
    let reference = reference(&scenario);
    let deviation = |seed_root_angle, zero_joint_damping| {
        let engine = RapierEngine {
            fixes: MultibodyFixes {
                seed_root_angle,
                zero_joint_damping,
            },
            ..RapierEngine::default()
        };
        let traj = run(&engine, &scenario).expect("runs");
        let d = Differences::of(&traj, &reference);
        let slip = traj
            .samples
            .iter()
            .map(|s| s.lateral_slip.abs())
            .fold(0.0, f64::max);
        println!(
            "seed root angle {seed_root_angle}, zero damping {zero_joint_damping}: {:?}, \
             max slip {slip:.2e} m/s",
            d.summary().max
        );
        d.momentum_heading()
    };
    assert!(deviation(false, false) > 0.5);
    assert!(deviation(true, false) > 1e-2);
    assert!(deviation(false, true) > 0.5);
    assert!(deviation(true, true) < 1e-3);
}
