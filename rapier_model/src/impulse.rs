//! `rapier-impulse`: the two links as separate rigid bodies joined by an
//! impulse revolute joint at T (maximal coordinates), with the wheel joint
//! of [`crate::wheel`] on the tail and a velocity motor on the hinge.
//!
//! rapier keeps the hinge together by solving the revolute joint's two
//! linear rows each step (with its default, very stiff position feedback);
//! the links drift apart only by the solver's residual.

use models::{Engine, EngineError, HingeCommand, Params, Scenario, Simulation, State};
use rapier2d_f64::prelude::*;

use crate::hinge::{self, HINGE_MOTOR_DAMPING};
use crate::model::{self, SolverSettings, Unwrapped};
use crate::torque::{self, HeadMotion};
use crate::wheel::Wheel;

/// `--engine rapier-impulse`: links joined by an impulse revolute joint.
#[derive(Debug, Clone, Copy, Default)]
pub struct RapierImpulseEngine {
    pub settings: SolverSettings,
}

impl Engine for RapierImpulseEngine {
    fn name(&self) -> &'static str {
        "rapier-impulse"
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError> {
        Ok(Box::new(self.simulation(scenario)))
    }
}

impl RapierImpulseEngine {
    /// The running simulation itself, for diagnostics the [`Simulation`]
    /// interface does not carry ([`ImpulseSimulation::hinge_separation`]).
    pub fn simulation(&self, scenario: &Scenario) -> ImpulseSimulation {
        ImpulseSimulation::new(scenario, self.settings)
    }
}

/// A running `rapier-impulse` simulation.
pub struct ImpulseSimulation {
    world: PhysicsWorld,
    dt: f64,
    tail: RigidBodyHandle,
    head: RigidBodyHandle,
    hinge: ImpulseJointHandle,
    /// The hinge's anchors on the tail and on the head (local, m).
    hinge_anchors: (Vector, Vector),
    wheel: Wheel,
    command: HingeCommand,
    steps_done: u64,
    /// Tail heading θ, unwrapped (rad).
    theta: Unwrapped,
    /// Head angle relative to the tail φ, unwrapped (rad).
    phi: Unwrapped,
    params: Params,
    /// The hinge torque of the last step (N·m); none before the first.
    tau: Option<f64>,
}

impl ImpulseSimulation {
    fn new(scenario: &Scenario, settings: SolverSettings) -> Self {
        let params = scenario.params;
        let initial = scenario.initial.state(&params);
        let mut world = model::world(scenario.dt, settings);
        let tail = world.bodies.insert(model::tail_body(&params, &initial));
        let head = world.bodies.insert(model::head_body(&params, &initial));
        let (on_tail, on_head) = model::hinge_anchors(&params);
        let hinge_joint = RevoluteJointBuilder::new()
            .local_anchor1(on_tail)
            .local_anchor2(on_head)
            .contacts_enabled(false)
            .build();
        let hinge = world.impulse_joints.insert(tail, head, hinge_joint, true);
        let wheel = Wheel::attach(&mut world, &params, tail);
        ImpulseSimulation {
            world,
            dt: scenario.dt,
            tail,
            head,
            hinge,
            hinge_anchors: (on_tail, on_head),
            wheel,
            command: HingeCommand::new(scenario),
            steps_done: 0,
            theta: Unwrapped::new(initial.theta),
            phi: Unwrapped::new(initial.phi),
            params,
            tau: None,
        }
    }

    /// How far apart the hinge's two anchors are (m): the head's anchor at
    /// local (−b, 0) from the tail's origin T. Zero for an exact hinge; the
    /// impulse joint holds it by its position feedback, so it measures the
    /// joint solver's residual.
    pub fn hinge_separation(&self) -> f64 {
        let (on_tail, on_head) = self.hinge_anchors;
        let tail = self.world.bodies[self.tail]
            .position()
            .transform_point(on_tail);
        let head = self.world.bodies[self.head]
            .position()
            .transform_point(on_head);
        (tail - head).length()
    }

    fn step(&mut self) {
        let theta_dot = self.world.bodies[self.tail].angvel();
        let command = self.command.advance(self.theta.get(), theta_dot);
        let target = hinge::motor_target(&command, self.phi.get(), self.dt);
        self.world
            .impulse_joints
            .get_mut(self.hinge, false)
            .expect("the hinge joint is never removed")
            .data
            .set_motor(JointAxis::AngX, 0.0, target, 0.0, HINGE_MOTOR_DAMPING);
        self.wheel.reanchor(&mut self.world, self.tail);
        let before = HeadMotion::of(&self.world.bodies[self.head]);
        self.world.step();
        let after = HeadMotion::of(&self.world.bodies[self.head]);
        self.tau = Some(torque::hinge_torque(&self.params, before, after, self.dt));
        self.steps_done += 1;
        let tail = &self.world.bodies[self.tail];
        let head = &self.world.bodies[self.head];
        let tail_angle = tail.rotation().angle();
        self.theta.update(tail_angle);
        self.phi
            .update((tail.rotation().inverse() * *head.rotation()).angle());
    }
}

impl Simulation for ImpulseSimulation {
    fn advance(&mut self, steps: u64) -> Result<(), EngineError> {
        for _ in 0..steps {
            self.step();
        }
        model::check_finite("rapier-impulse", &self.state())
    }

    fn switches(&self) -> Vec<models::Switch> {
        self.command.switches()
    }

    fn state(&self) -> State {
        let tail = &self.world.bodies[self.tail];
        let head = &self.world.bodies[self.head];
        let t_pos = tail.translation();
        let v = tail.linvel();
        State {
            t: model::time_at(self.steps_done, self.dt),
            x: t_pos.x,
            y: t_pos.y,
            theta: self.theta.get(),
            phi: self.phi.get(),
            alpha: head.angvel() - tail.angvel(),
            x_dot: v.x,
            y_dot: v.y,
            theta_dot: tail.angvel(),
        }
    }

    fn hinge_error(&self) -> f64 {
        self.phi.get() - self.command.phi()
    }

    fn hinge_torque(&self) -> Option<f64> {
        self.tau
    }
}
