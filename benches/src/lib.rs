//! Shared set-up of landfish's criterion benches (issue 6): the benchmark
//! scenario, and each physics engine's own stepping loop ("raw") over the
//! same model and control as its harness engine, written directly against
//! rapier2d and mujoco-rs, so that the benches measure what the harness
//! (`models::Engine` / `Simulation`) adds to a step.
//!
//! - [`scenario`]: one simulated second of the built-in `sine` at a given dt.
//! - [`RawRapier`]: the `rapier` engine's multibody (free tail root, the
//!   root angle seeded, joint damping zeroed, lateral-lock wheel joint
//!   re-anchored every step, hinge velocity motor) built and stepped with
//!   rapier alone.
//! - [`RawMujoco`]: the exported MJCF loaded and stepped with mujoco-rs
//!   alone, the two servos' ctrl set every step.
//! - [`check_raw_matches_harness`]: the raw loops reproduce their harness
//!   engines bit for bit; the benches call it before timing anything.
//!
//! The bench targets: `engines` (the six ids of issue 6, plus the target
//! ratios from paired runs), `scaling` (cost per simulated second against
//! dt; one against two cores) and `profile` (a fixed amount of work for
//! callgrind or perf). `scripts/ratios.py` summarises a run from criterion's
//! JSON, `scripts/mujoco_rollout.py` times MuJoCo's own C loop
//! (`mujoco.rollout`) on the exported model.
//!
//! Both raw loops drive the hinge with the harness's own command
//! integrator, [`models::HingeCommand`], evaluated each step on the
//! engine's own heading, as the harness engines do.

use models::{Engine, HingeCommand, Scenario, Simulation, State};
use mujoco_rs::mujoco_c::_mjtObjBase;
use mujoco_rs::prelude::{MjData, MjModel};
use rapier2d_f64::prelude::*;

/// The step of the `engines` bench (s).
pub const BENCH_DT: f64 = 1e-3;

/// The dts of the scaling bench (s).
pub const SCALING_DTS: [f64; 5] = [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4];

/// One simulated second of the built-in `sine` scenario at step `dt` (s),
/// sampled only at its end.
pub fn scenario(dt: f64) -> Scenario {
    let mut s = models::builtin("sine").expect("`sine` is built in");
    s.duration = 1.0;
    s.dt = dt;
    s.sample = 1.0;
    s.validate()
        .expect("one second of `sine` is a valid scenario");
    s
}

/// Starts `engine` on `scenario`, panicking with the engine's message.
pub fn start(engine: &dyn Engine, scenario: &Scenario) -> Box<dyn Simulation> {
    engine
        .start(scenario)
        .unwrap_or_else(|e| panic!("{} does not start: {e}", engine.name()))
}

/// The whole run through the harness: [`Engine::start`], then every step
/// in one `advance`.
pub fn run_harness(engine: &dyn Engine, scenario: &Scenario) -> State {
    let mut sim = start(engine, scenario);
    sim.advance(scenario.steps()).expect("the run completes");
    sim.state()
}

use rapier_model::hinge::{motor_target, HINGE_MOTOR_DAMPING};

/// The `rapier` engine's model, built and stepped by rapier alone.
pub struct RawRapier {
    world: PhysicsWorld,
    tail: RigidBodyHandle,
    hinge: MultibodyJointHandle,
    tail_link: usize,
    wheel: ImpulseJointHandle,
    a: f64,
    dt: f64,
    steps_done: u64,
    command: HingeCommand,
}

impl RawRapier {
    pub fn new(scenario: &Scenario) -> RawRapier {
        let p = scenario.params;
        let s = scenario.initial.state(&p);
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = scenario.dt;
        let psi = s.theta + s.phi;
        let psi_dot = s.theta_dot + s.alpha;
        let (head_x, head_y) = s.head_position(&p);
        let body = |x: f64, y: f64, angle: f64, m: f64, i: f64, vx: f64, vy: f64, w: f64| {
            RigidBodyBuilder::dynamic()
                .pose(Pose::new(Vector::new(x, y), angle))
                .additional_mass_properties(MassProperties::new(Vector::ZERO, m, i))
                .linvel(Vector::new(vx, vy))
                .angvel(w)
                .can_sleep(false)
                .allow_fast_rotation(true)
                .build()
        };
        let tail = world.bodies.insert(body(
            s.x,
            s.y,
            s.theta,
            p.m_t,
            p.i_t,
            s.x_dot,
            s.y_dot,
            s.theta_dot,
        ));
        let head = world.bodies.insert(body(
            head_x,
            head_y,
            psi,
            p.m_h,
            p.i_h,
            s.x_dot - p.b * psi.sin() * psi_dot,
            s.y_dot + p.b * psi.cos() * psi_dot,
            psi_dot,
        ));
        let hinge_joint = RevoluteJointBuilder::new()
            .local_anchor1(Vector::ZERO)
            .local_anchor2(Vector::new(-p.b, 0.0))
            .contacts_enabled(false)
            .build();
        let hinge = world
            .multibody_joints
            .insert(tail, head, hinge_joint, true)
            .expect("rapier takes the hinge");
        let tail_link = world
            .multibody_joints
            .rigid_body_link(tail)
            .expect("the tail is a link")
            .id;
        {
            let (multibody, _) = world.multibody_joints.get_mut(hinge).expect("inserted");
            multibody.forward_kinematics(&world.bodies, true);
            multibody.damping_mut().fill(0.0);
            multibody.apply_displacements(&[0.0, 0.0, s.theta, s.phi]);
            multibody.forward_kinematics(&world.bodies, true);
            multibody.update_rigid_bodies(&mut world.bodies, true);
            multibody.generalized_velocity_mut().copy_from_slice(&[
                s.x_dot,
                s.y_dot,
                s.theta_dot,
                s.alpha,
            ]);
        }
        let ground = world.bodies.insert(RigidBodyBuilder::fixed().build());
        let mut wheel = GenericJointBuilder::new(JointAxesMask::LIN_Y)
            .local_frame1(Pose::from_translation(Vector::new(-p.a, 0.0)))
            .softness(SpringCoefficients::new(0.0, 1.0))
            .build();
        wheel.set_local_frame2(contact_frame(world.bodies[tail].position(), p.a));
        let wheel = world.impulse_joints.insert(tail, ground, wheel, true);
        RawRapier {
            world,
            tail,
            hinge,
            tail_link,
            wheel,
            a: p.a,
            dt: scenario.dt,
            steps_done: 0,
            command: HingeCommand::new(scenario),
        }
    }

    /// Takes `steps` steps.
    pub fn run(&mut self, steps: u64) {
        for _ in 0..steps {
            let (multibody, head_link) = self
                .world
                .multibody_joints
                .get_mut(self.hinge)
                .expect("the hinge multibody");
            let theta = multibody
                .link(self.tail_link)
                .expect("tail")
                .joint()
                .coords()[2];
            let theta_dot = multibody.generalized_velocity()[2];
            let head = multibody.link_mut(head_link).expect("head");
            let phi = head.joint().coords()[2];
            let command = self.command.advance(theta, theta_dot);
            let target = motor_target(&command, phi, self.dt);
            head.joint
                .data
                .set_motor(JointAxis::AngX, 0.0, target, 0.0, HINGE_MOTOR_DAMPING);
            let frame = contact_frame(self.world.bodies[self.tail].position(), self.a);
            self.world
                .impulse_joints
                .get_mut(self.wheel, false)
                .expect("the wheel joint")
                .data
                .set_local_frame2(frame);
            self.world.step();
            self.steps_done += 1;
        }
    }

    /// The state in the common frame.
    pub fn state(&self) -> State {
        let (multibody, head_link) = self
            .world
            .multibody_joints
            .get(self.hinge)
            .expect("the hinge multibody");
        let angle = |link: usize| multibody.link(link).expect("a link").joint().coords()[2];
        let v = multibody.generalized_velocity();
        let t_pos = self.world.bodies[self.tail].translation();
        State {
            t: self.steps_done as f64 * self.dt,
            x: t_pos.x,
            y: t_pos.y,
            theta: angle(self.tail_link),
            phi: angle(head_link),
            alpha: v[3],
            x_dot: v[0],
            y_dot: v[1],
            theta_dot: v[2],
        }
    }
}

/// The wheel's contact point, `a` behind the tail's origin, with the tail's
/// heading: the ground frame of the wheel joint.
fn contact_frame(tail: &Pose, a: f64) -> Pose {
    Pose::from_parts(tail.transform_point(Vector::new(-a, 0.0)), tail.rotation)
}

/// The scenario's exported MJCF (`landfish export-mjcf`), compiled.
pub fn mujoco_model(scenario: &Scenario) -> MjModel {
    let text = mujoco_model::export_mjcf(scenario).expect("the scenario exports");
    MjModel::from_xml_string(&text).expect("the exported MJCF loads")
}

/// The exported MJCF stepped by mujoco-rs alone, from its keyframe.
pub struct RawMujoco {
    data: MjData<Box<MjModel>>,
    dt: f64,
    steps_done: u64,
    command: HingeCommand,
    /// qpos and qvel addresses of x, y, θ, φ.
    qpos: [usize; 4],
    dof: [usize; 4],
}

impl RawMujoco {
    pub fn new(scenario: &Scenario, model: MjModel) -> RawMujoco {
        let mut qpos = [0; 4];
        let mut dof = [0; 4];
        for (i, name) in ["x", "y", "theta", "phi"].iter().enumerate() {
            let id = model
                .name_to_id(_mjtObjBase::mjOBJ_JOINT, name)
                .expect("the model's joints");
            qpos[i] = model.jnt_qposadr()[id] as usize;
            dof[i] = model.jnt_dofadr()[id] as usize;
        }
        let key = model
            .name_to_id(_mjtObjBase::mjOBJ_KEY, "initial")
            .expect("the keyframe");
        let mut data = MjData::new(Box::new(model));
        data.reset_keyframe(key).expect("the keyframe resets");
        RawMujoco {
            data,
            dt: scenario.dt,
            steps_done: 0,
            command: HingeCommand::new(scenario),
            qpos,
            dof,
        }
    }

    /// Takes `steps` steps.
    pub fn run(&mut self, steps: u64) {
        let (theta_adr, theta_dof) = (self.qpos[2], self.dof[2]);
        for _ in 0..steps {
            let theta = self.data.qpos()[theta_adr];
            let theta_dot = self.data.qvel()[theta_dof];
            let command = self.command.advance(theta, theta_dot);
            let ctrl = self.data.ctrl_mut();
            ctrl[0] = command.phi_start;
            ctrl[1] = command.alpha_start;
            self.data.step();
            self.steps_done += 1;
        }
    }

    /// The state in the common frame.
    pub fn state(&self) -> State {
        let (q, v) = (self.data.qpos(), self.data.qvel());
        State {
            t: self.steps_done as f64 * self.dt,
            x: q[self.qpos[0]],
            y: q[self.qpos[1]],
            theta: q[self.qpos[2]],
            phi: q[self.qpos[3]],
            alpha: v[self.dof[3]],
            x_dot: v[self.dof[0]],
            y_dot: v[self.dof[1]],
            theta_dot: v[self.dof[2]],
        }
    }
}

/// Panics unless each raw loop ends where its harness engine ends, to the
/// bit, after the whole of `scenario`: the raw and harness benches then
/// time the same computation.
pub fn check_raw_matches_harness(scenario: &Scenario) {
    let steps = scenario.steps();
    let mut rapier = RawRapier::new(scenario);
    rapier.run(steps);
    let harness = run_harness(&rapier_model::RapierEngine::default(), scenario);
    assert_eq!(rapier.state(), harness, "raw rapier differs from `rapier`");
    let mut mujoco = RawMujoco::new(scenario, mujoco_model(scenario));
    mujoco.run(steps);
    let harness = run_harness(&mujoco_model::MujocoEngine::default(), scenario);
    assert_eq!(mujoco.state(), harness, "raw MuJoCo differs from `mujoco`");
}
