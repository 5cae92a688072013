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
//! Two trees give these coordinates ([`MultibodyRoot`]): the tail as the
//! root on rapier's free joint (`FreeTail`, the default), or a chain from a
//! fixed ground body through two massless sliders and a revolute joint
//! (`GroundChain`, MuJoCo's tree), which never uses the free joint and
//! reproduces `FreeTail`'s runs bit for bit.
//!
//! A plain build of rapier 0.36.1's multibody gets two things wrong, and
//! [`MultibodyFixes`] sets both right: the free root's angle coordinate
//! starts at 0 whatever the body's rotation, so the first substep turns
//! the tail back to θ ≈ 0 (we seed the coordinate with θ0), and every
//! angular degree of freedom gets a default joint damping of 0.1 N·m·s/rad,
//! a viscous torque the landfish does not have (we zero it). How each
//! defect arises in rapier, what the naive build measures and the
//! reproductions are in `docs/rapier-model.md`.
//!
//! [`RapierEngine::build`] builds the world once for both the engine and
//! the benches' raw rapier loop, so the two step the same model.

use models::{Engine, EngineError, HingeCommand, Params, Scenario, Simulation, State};
use rapier2d_f64::prelude::*;

use crate::hinge::{self, HINGE_MOTOR_DAMPING};
use crate::model::{self, SolverSettings};
use crate::torque::{self, HeadMotion};
use crate::wheel::Wheel;

/// Index of θ̇ among the multibody's generalized velocities (ẋ, ẏ, θ̇, α),
/// the same in both trees: after the free root's two linear degrees of
/// freedom, or after the two sliders of the chain (whose fixed root has
/// none).
pub const THETA_DOF: usize = 2;
/// Index of the hinge rate α among the generalized velocities.
pub const PHI_DOF: usize = 3;
/// Index of the angle within a joint's spatial coordinates (2D: x, y,
/// angle): `coords()[ANGLE_COORD]` of the tail's link is θ, of the head's
/// link φ.
pub const ANGLE_COORD: usize = 2;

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

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError> {
        let sim = MultibodySimulation {
            model: self.build(scenario)?,
            dt: scenario.dt,
            command: HingeCommand::new(scenario),
            steps_done: 0,
            params: scenario.params,
            tau: None,
        };
        Ok(Box::new(sim))
    }
}

/// The `rapier` engine's model of a scenario, built at its initial state
/// and not yet stepped: the world, and the handles a stepping loop needs.
///
/// One step of the engine, which any other loop over this world must
/// repeat to step the same model: read θ, φ (`coords()[ANGLE_COORD]` of
/// `tail_link` and of the hinge's link) and θ̇ (`generalized_velocity()
/// [THETA_DOF]`), advance the [`HingeCommand`], set the hinge link's
/// `JointAxis::AngX` motor to [`hinge::motor_target`] with damping
/// [`HINGE_MOTOR_DAMPING`], [`Wheel::reanchor`], then `world.step()`.
pub struct MultibodyWorld {
    pub world: PhysicsWorld,
    /// The tail's body; T is its origin.
    pub tail: RigidBodyHandle,
    /// The head's body; H is its origin.
    pub head: RigidBodyHandle,
    /// The hinge's multibody joint; also the handle of the multibody
    /// (`world.multibody_joints.get(hinge)` gives it with the hinge's link).
    pub hinge: MultibodyJointHandle,
    /// The tail's link in the multibody (its joint's angle coordinate is θ).
    pub tail_link: usize,
    /// The no-slip wheel, to be re-anchored before every step.
    pub wheel: Wheel,
}

impl RapierEngine {
    /// This engine's world for `scenario`, at the scenario's initial state,
    /// with its settings, fixes and tree. [`Engine::start`] steps it; so do
    /// the benches' raw rapier loop.
    pub fn build(&self, scenario: &Scenario) -> Result<MultibodyWorld, EngineError> {
        let params = scenario.params;
        let initial = scenario.initial.state(&params);
        let mut world = model::world(scenario.dt, self.settings);
        let tail = world.bodies.insert(model::tail_body(&params, &initial));
        let head = world.bodies.insert(model::head_body(&params, &initial));
        let refused = |what: &str| EngineError::Failed {
            engine: self.name().to_string(),
            reason: format!("rapier refused the {what} multibody joint"),
        };
        // Generalized coordinates (x, y, θ, φ), velocities (ẋ, ẏ, θ̇, α) in
        // either tree. A free root takes x, y and its rotation from the tail
        // body, its angle coordinate starts at 0 and is displaced to θ0 (see
        // the module docs); the chain's coordinates all start at 0.
        let displacement = match self.root {
            MultibodyRoot::FreeTail => {
                let root_angle = if self.fixes.seed_root_angle {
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
            if self.fixes.zero_joint_damping {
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
        Ok(MultibodyWorld {
            world,
            tail,
            head,
            hinge,
            tail_link,
            wheel,
        })
    }
}

impl MultibodyWorld {
    fn multibody(&self) -> (&Multibody, usize) {
        self.world
            .multibody_joints
            .get(self.hinge)
            .expect("the hinge multibody is never removed")
    }

    /// Generalized coordinates (θ, φ), unwrapped (rad).
    pub fn angles(&self) -> (f64, f64) {
        let (multibody, head_link) = self.multibody();
        let angle = |link: usize| {
            multibody
                .link(link)
                .expect("a link of the landfish")
                .joint()
                .coords()[ANGLE_COORD]
        };
        (angle(self.tail_link), angle(head_link))
    }

    /// Generalized velocities (ẋ, ẏ, θ̇, α).
    pub fn velocities(&self) -> [f64; 4] {
        let v = self.multibody().0.generalized_velocity();
        [v[0], v[1], v[THETA_DOF], v[PHI_DOF]]
    }

    /// The state in the common frame at time `t` (s).
    pub fn state(&self, t: f64) -> State {
        let [x_dot, y_dot, theta_dot, alpha] = self.velocities();
        // T is the tail's origin, placed by rapier's forward kinematics.
        let t_pos = self.world.bodies[self.tail].translation();
        let (theta, phi) = self.angles();
        State {
            t,
            x: t_pos.x,
            y: t_pos.y,
            theta,
            phi,
            alpha,
            x_dot,
            y_dot,
            theta_dot,
        }
    }
}

/// A running `rapier` simulation: the built world and the hinge command.
struct MultibodySimulation {
    model: MultibodyWorld,
    dt: f64,
    command: HingeCommand,
    steps_done: u64,
    params: Params,
    /// The hinge torque of the last step (N·m); none before the first.
    tau: Option<f64>,
}

impl MultibodySimulation {
    fn step(&mut self) {
        let model = &mut self.model;
        let (theta, phi) = model.angles();
        let [_, _, theta_dot, _] = model.velocities();
        let command = self.command.advance(theta, theta_dot);
        let target = hinge::motor_target(&command, phi, self.dt);
        let (multibody, head_link) = model
            .world
            .multibody_joints
            .get_mut(model.hinge)
            .expect("the hinge multibody is never removed");
        multibody
            .link_mut(head_link)
            .expect("the hinge's link")
            .joint
            .data
            .set_motor(JointAxis::AngX, 0.0, target, 0.0, HINGE_MOTOR_DAMPING);
        model.wheel.reanchor(&mut model.world, model.tail);
        let before = HeadMotion::of(&model.world.bodies[model.head]);
        model.world.step();
        let after = HeadMotion::of(&model.world.bodies[model.head]);
        self.tau = Some(torque::hinge_torque(&self.params, before, after, self.dt));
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

    fn switches(&self) -> Vec<models::Switch> {
        self.command.switches()
    }

    fn state(&self) -> State {
        self.model.state(model::time_at(self.steps_done, self.dt))
    }

    fn hinge_error(&self) -> f64 {
        self.model.angles().1 - self.command.phi()
    }

    fn hinge_torque(&self) -> Option<f64> {
        self.tau
    }
}
