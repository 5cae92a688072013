//! Counts heap allocations per step of each rapier variant (a counting
//! global allocator around the system one), and of a bare rapier world with
//! the impulse variant's joints, stepped with and without the per-step
//! `ImpulseJointSet::get_mut` the engines use to set the motor target and
//! re-anchor the wheel. This crate's stepping code allocates nothing
//! itself; what is counted is rapier's per-step work (multibody
//! factorizations, solver buffers, the bookkeeping of modified joints).
//!
//! ```text
//! cargo run --release -p rapier_model --example allocations [scenario]
//! ```

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use models::{Engine, Scenario};
use rapier_model::{RapierEngine, RapierImpulseEngine};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The same bodies and joints as `rapier-impulse`, stepped by rapier alone
/// (no re-anchoring, no motor update): rapier's own allocations per step.
fn bare_impulse_world_allocations(touch_joints: bool) -> f64 {
    use rapier2d_f64::prelude::*;
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    let body = |x: f64| {
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(x, 0.0))
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 1.0))
            .linvel(Vector::new(1.0, 0.0))
            .can_sleep(false)
            .build()
    };
    let tail = world.bodies.insert(body(0.0));
    let head = world.bodies.insert(body(1.0));
    let ground = world.bodies.insert(RigidBodyBuilder::fixed().build());
    let hinge = RevoluteJointBuilder::new()
        .local_anchor2(Vector::new(-1.0, 0.0))
        .motor_velocity(0.5, 1e12)
        .build();
    let hinge = world.impulse_joints.insert(tail, head, hinge, true);
    let wheel = GenericJointBuilder::new(JointAxesMask::LIN_Y)
        .local_anchor1(Vector::new(-1.0, 0.0))
        .local_anchor2(Vector::new(-1.0, 0.0))
        .softness(SpringCoefficients::new(0.0, 1.0))
        .build();
    let wheel = world.impulse_joints.insert(tail, ground, wheel, true);
    world.integration_parameters.dt = 1e-3;
    for _ in 0..100 {
        world.step();
    }
    let steps = 10_000;
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..steps {
        if touch_joints {
            // What the engine does each step: a mutable borrow of each joint
            // (rapier records it as modified), with no change.
            for joint in [hinge, wheel] {
                world.impulse_joints.get_mut(joint, false);
            }
        }
        world.step();
    }
    (ALLOCATIONS.load(Ordering::Relaxed) - before) as f64 / steps as f64
}

fn main() {
    for touch_joints in [false, true] {
        println!(
            "bare rapier world with the impulse variant's joints, get_mut on both joints \
             each step {touch_joints}: {:.1} allocations per step",
            bare_impulse_world_allocations(touch_joints)
        );
    }
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "heading-k5".to_string());
    let scenario = Scenario::resolve(&name).expect("a scenario");
    let engines: [&dyn Engine; 2] = [&RapierEngine::default(), &RapierImpulseEngine::default()];
    for engine in engines {
        let mut sim = engine.start(&scenario).expect("starts");
        // Warm up: rapier sizes its buffers on the first steps.
        sim.advance(100).expect("runs");
        let steps = 10_000;
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        sim.advance(steps).expect("runs");
        let after = ALLOCATIONS.load(Ordering::Relaxed);
        println!(
            "{name} {}: {:.1} allocations per step",
            engine.name(),
            (after - before) as f64 / steps as f64
        );
    }
}
