//! `rapier`: the two links as one rapier multibody (reduced coordinates),
//! with the wheel joint of [`crate::wheel`] on the tail and a velocity motor
//! on the hinge's generalized coordinate.
//!
//! The generalized coordinates are exactly the landfish's: q = (x, y, θ, φ)
//! with velocities (ẋ, ẏ, θ̇, α) — world-frame velocity of T (the tail's
//! origin and centre of mass), the tail's turning rate, the hinge rate
//! α = φ̇. The hinge cannot come apart: it is a coordinate, not a
//! constraint.
//!
//! Two trees give these coordinates ([`MultibodyRoot`]):
//! - `FreeTail` (the default): the tail is the root, a dynamic body, so
//!   rapier gives it a free joint (x, y, θ); the head hangs from it by a
//!   revolute multibody joint at T;
//! - `GroundChain`: a fixed ground body is the root, as in MuJoCo's tree:
//!   two massless sliders (world x, then world y), the tail on a revolute
//!   joint (θ), the head on the hinge (φ). It never uses rapier's free
//!   joint, costs two more links (about twice the time per step), and
//!   reproduces `FreeTail`'s runs bit for bit (`tests/multibody_designs.rs`).
//!
//! Two things must be set up that a plain build gets wrong (both measured;
//! see `tests/rapier_defects.rs`):
//! - rapier 0.36.1 (2D) forgets a free root's orientation. The free joint
//!   keeps the root's angle twice: as a rotation, which it takes from the
//!   root body at the start of every step, and as an angle coordinate, from
//!   which its integrator rebuilds the rotation (`joint_rot =
//!   rotation_from_angle(coords[2])`). Only the rotation is ever taken from
//!   the body; the angle coordinate starts at 0. So the first substep turns
//!   the tail from θ0 to θ̇·dt/4, keeping its world-frame velocity: the
//!   landfish is rotated by about −θ0 with its velocities left behind. We
//!   seed the angle coordinate with θ0 through
//!   [`Multibody::apply_displacements`], after which rotation and
//!   coordinate agree for good. (The chain needs its coordinates set the
//!   same way, there being nothing else to pose a chain by.)
//! - rapier gives every free angular degree of freedom of a multibody a
//!   default joint damping of 0.1 (N·m·s/rad; `default_damping`), here the
//!   tail's θ̇ and the hinge's α. That is a viscous torque on the heading,
//!   which the landfish does not have. We zero the damping vector.

use models::{Engine, EngineError, HingeCommand, Scenario, Simulation, State};
use rapier2d_f64::prelude::*;

use crate::hinge::{self, HINGE_MOTOR_DAMPING};
use crate::model::{self, SolverSettings};
use crate::wheel::Wheel;

/// Index of θ̇ among the multibody's generalized velocities (ẋ, ẏ, θ̇, α),
/// the same in both trees: after the free root's two linear degrees of
/// freedom, or after the two sliders of the chain (whose fixed root has
/// none).
const THETA_DOF: usize = 2;
/// Index of the hinge rate α among the generalized velocities.
const PHI_DOF: usize = 3;
/// Index of the angle within a joint's spatial coordinates (2D: x, y, angle).
const ANGLE_COORD: usize = 2;

/// The two set-ups a plain multibody build gets wrong; both on by default.
/// They exist so that the failure of the naive build can be reproduced and
/// tested, not as tuning knobs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MultibodyFixes {
    /// Seed the free root's angle coordinate with θ0.
    pub seed_root_angle: bool,
    /// Zero rapier's default joint damping.
    pub zero_joint_damping: bool,
}

impl Default for MultibodyFixes {
    fn default() -> Self {
        MultibodyFixes {
            seed_root_angle: true,
            zero_joint_damping: true,
        }
    }
}

/// What the multibody tree hangs from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MultibodyRoot {
    /// The tail is the root, on rapier's free joint.
    #[default]
    FreeTail,
    /// A fixed ground body is the root; prismatic x, prismatic y and
    /// revolute θ joints carry the tail.
    GroundChain,
}

/// `--engine rapier`: the landfish as a rapier multibody.
#[derive(Debug, Clone, Copy, Default)]
pub struct RapierEngine {
    pub settings: SolverSettings,
    pub fixes: MultibodyFixes,
    pub root: MultibodyRoot,
}

impl Engine for RapierEngine {
    fn name(&self) -> &'static str {
        "rapier"
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation>, EngineError> {
        MultibodySimulation::new(scenario, self).map(|sim| Box::new(sim) as Box<dyn Simulation>)
    }
}

struct MultibodySimulation {
    world: PhysicsWorld,
    dt: f64,
    tail: RigidBodyHandle,
    /// The hinge's multibody joint; also the handle of the multibody.
    hinge: MultibodyJointHandle,
    /// The tail's link in the multibody (its joint's angle coordinate is θ).
    tail_link: usize,
    wheel: Wheel,
    command: HingeCommand,
    steps_done: u64,
}

impl MultibodySimulation {
    fn new(scenario: &Scenario, engine: &RapierEngine) -> Result<Self, EngineError> {
        let params = scenario.params;
        let initial = scenario.initial.state(&params);
        let mut world = model::world(scenario.dt, engine.settings);
        let tail = world.bodies.insert(model::tail_body(&params, &initial));
        let head = world.bodies.insert(model::head_body(&params, &initial));
        let refused = |what: &str| EngineError::Failed {
            engine: "rapier".to_string(),
            reason: format!("rapier refused the {what} multibody joint"),
        };
        // Generalized coordinates (x, y, θ, φ), velocities (ẋ, ẏ, θ̇, α) in
        // either tree. A free root takes x, y and its rotation from the tail
        // body, its angle coordinate starts at 0 and is displaced to θ0 (see
        // the module docs); the chain's coordinates all start at 0.
        let displacement = match engine.root {
            MultibodyRoot::FreeTail => {
                let root_angle = if engine.fixes.seed_root_angle {
                    initial.theta
                } else {
                    0.0
                };
                [0.0, 0.0, root_angle, initial.phi]
            }
            MultibodyRoot::GroundChain => {
                let ground = world.bodies.insert(RigidBodyBuilder::fixed().build());
                // Massless links: the sliders only carry coordinates.
                let slider = || RigidBodyBuilder::dynamic().can_sleep(false).build();
                let slider_x = world.bodies.insert(slider());
                let slider_y = world.bodies.insert(slider());
                let joints = &mut world.multibody_joints;
                joints
                    .insert(
                        ground,
                        slider_x,
                        PrismaticJointBuilder::new(Vector::X),
                        true,
                    )
                    .ok_or_else(|| refused("x slider"))?;
                joints
                    .insert(
                        slider_x,
                        slider_y,
                        PrismaticJointBuilder::new(Vector::Y),
                        true,
                    )
                    .ok_or_else(|| refused("y slider"))?;
                joints
                    .insert(slider_y, tail, RevoluteJointBuilder::new(), true)
                    .ok_or_else(|| refused("heading"))?;
                [initial.x, initial.y, initial.theta, initial.phi]
            }
        };
        let (on_tail, on_head) = model::hinge_anchors(&params);
        let hinge_joint = RevoluteJointBuilder::new()
            .local_anchor1(on_tail)
            .local_anchor2(on_head)
            .contacts_enabled(false)
            .build();
        let hinge = world
            .multibody_joints
            .insert(tail, head, hinge_joint, true)
            .ok_or_else(|| refused("hinge"))?;
        let tail_link = world
            .multibody_joints
            .rigid_body_link(tail)
            .expect("the tail is a link")
            .id;
        {
            let PhysicsWorld {
                bodies,
                multibody_joints,
                ..
            } = &mut world;
            let (multibody, _) = multibody_joints
                .get_mut(hinge)
                .expect("the hinge was just inserted");
            // A new multibody's root starts as a free joint; the first
            // forward kinematics makes the chain's fixed ground root
            // degree-of-freedom-less, so the four coordinates below exist.
            multibody.forward_kinematics(bodies, true);
            if engine.fixes.zero_joint_damping {
                multibody.damping_mut().fill(0.0);
            }
            multibody.apply_displacements(&displacement);
            multibody.forward_kinematics(bodies, true);
            multibody.update_rigid_bodies(bodies, true);
            multibody.generalized_velocity_mut().copy_from_slice(&[
                initial.x_dot,
                initial.y_dot,
                initial.theta_dot,
                initial.alpha,
            ]);
        }
        let wheel = Wheel::attach(&mut world, &params, tail);
        Ok(MultibodySimulation {
            world,
            dt: scenario.dt,
            tail,
            hinge,
            tail_link,
            wheel,
            command: HingeCommand::new(scenario),
            steps_done: 0,
        })
    }

    fn multibody(&self) -> &Multibody {
        self.world
            .multibody_joints
            .get(self.hinge)
            .expect("the hinge multibody is never removed")
            .0
    }

    /// Generalized coordinates (θ, φ), unwrapped (rad).
    fn angles(&self) -> (f64, f64) {
        let multibody = self.multibody();
        let angle = |link: usize| {
            multibody
                .link(link)
                .expect("a link of the landfish")
                .joint()
                .coords()[ANGLE_COORD]
        };
        let head_link = self
            .world
            .multibody_joints
            .get(self.hinge)
            .expect("the hinge multibody is never removed")
            .1;
        (angle(self.tail_link), angle(head_link))
    }

    fn step(&mut self) {
        let (theta, phi) = self.angles();
        let theta_dot = self.multibody().generalized_velocity()[THETA_DOF];
        let command = self.command.advance(theta, theta_dot);
        let target = hinge::motor_target(&command, phi, self.dt);
        let (multibody, head_link) = self
            .world
            .multibody_joints
            .get_mut(self.hinge)
            .expect("the hinge multibody is never removed");
        multibody
            .link_mut(head_link)
            .expect("the hinge's link")
            .joint
            .data
            .set_motor(JointAxis::AngX, 0.0, target, 0.0, HINGE_MOTOR_DAMPING);
        self.wheel.reanchor(&mut self.world, self.tail);
        self.world.step();
        self.steps_done += 1;
    }
}

impl Simulation for MultibodySimulation {
    fn advance(&mut self, steps: u64) -> Result<(), EngineError> {
        for _ in 0..steps {
            self.step();
        }
        model::check_finite("rapier", &self.state())
    }

    fn state(&self) -> State {
        let v = self.multibody().generalized_velocity();
        // T is the tail's origin, placed by rapier's forward kinematics.
        let t_pos = self.world.bodies[self.tail].translation();
        let (theta, phi) = self.angles();
        State {
            t: model::time_at(self.steps_done, self.dt),
            x: t_pos.x,
            y: t_pos.y,
            theta,
            phi,
            alpha: v[PHI_DOF],
            x_dot: v[0],
            y_dot: v[1],
            theta_dot: v[THETA_DOF],
        }
    }

    fn hinge_error(&self) -> f64 {
        self.angles().1 - self.command.phi()
    }
}
