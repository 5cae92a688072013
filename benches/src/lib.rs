//! Shared set-up of landfish's criterion benches: the benchmark scenario,
//! and each physics engine's own stepping loop ("raw") over the same model
//! and control as its harness engine, stepped directly with rapier2d and
//! mujoco-rs, so that the benches measure what the harness
//! (`models::Engine` / `Simulation`) adds to a step.
//!
//! - [`scenario`]: one simulated second of the built-in `sine` at a given dt.
//! - [`RawRapier`]: the `rapier` engine's multibody, built by the engine's
//!   own [`RapierEngine::build`] (so the set-up is written once) and stepped
//!   with rapier alone: the hinge motor's target, the wheel's re-anchoring,
//!   `PhysicsWorld::step`.
//! - [`RawMujoco`]: the exported MJCF loaded and stepped with mujoco-rs
//!   alone, the two servos' ctrl set every step.
//! - [`check_raw_matches_harness`]: the raw loops reproduce their harness
//!   engines bit for bit; `tests/raw_matches_harness.rs` checks it (so
//!   `cargo xtask test` sees drift), and the `engines` bench again before
//!   timing anything.
//!
//! The bench targets: `engines` (analytic/rk4, analytic/adaptive,
//! rapier/harness, rapier/raw, mujoco/harness, mujoco/raw, plus the
//! harness-to-raw ratios from paired runs), `scaling` (cost per simulated
//! second against dt; one against two cores) and `profile` (a fixed
//! amount of work for callgrind or perf). `scripts/ratios.py` summarises a
//! run from criterion's JSON, `scripts/mujoco_rollout.py` times MuJoCo's
//! own C loop (`mujoco.rollout`) on the exported model.
//!
//! Both raw loops drive the hinge with the harness's own command
//! integrator, [`models::HingeCommand`], evaluated each step on the
//! engine's own heading, as the harness engines do.

use models::{Engine, HingeCommand, Scenario, Simulation, State};
use mujoco_model::MujocoEngine;
use mujoco_rs::mujoco_c::_mjtObjBase;
use mujoco_rs::prelude::{MjData, MjModel};
use rapier2d_f64::prelude::JointAxis;
use rapier_model::hinge::{motor_target, HINGE_MOTOR_DAMPING};
use rapier_model::multibody::{ANGLE_COORD, THETA_DOF};
use rapier_model::{MultibodyWorld, RapierEngine};

/// The step of the `engines` bench (s).
pub const BENCH_DT: f64 = 1e-3;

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
pub fn start<'a>(engine: &'a dyn Engine, scenario: &Scenario) -> Box<dyn Simulation + 'a> {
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

/// The `rapier` engine's model, stepped by rapier alone: the world comes
/// from [`RapierEngine::build`], the one builder the engine uses too; the
/// loop is this crate's own.
pub struct RawRapier {
    model: MultibodyWorld,
    dt: f64,
    steps_done: u64,
    command: HingeCommand,
}

impl RawRapier {
    pub fn new(scenario: &Scenario) -> RawRapier {
        let model = RapierEngine::default()
            .build(scenario)
            .expect("rapier builds the landfish");
        RawRapier {
            model,
            dt: scenario.dt,
            steps_done: 0,
            command: HingeCommand::new(scenario),
        }
    }

    /// Takes `steps` steps.
    pub fn run(&mut self, steps: u64) {
        let model = &mut self.model;
        for _ in 0..steps {
            let (multibody, head_link) = model
                .world
                .multibody_joints
                .get_mut(model.hinge)
                .expect("the hinge multibody");
            let theta = multibody
                .link(model.tail_link)
                .expect("tail")
                .joint()
                .coords()[ANGLE_COORD];
            let theta_dot = multibody.generalized_velocity()[THETA_DOF];
            let head = multibody.link_mut(head_link).expect("head");
            let phi = head.joint().coords()[ANGLE_COORD];
            let command = self.command.advance(theta, theta_dot);
            let target = motor_target(&command, phi, self.dt);
            head.joint
                .data
                .set_motor(JointAxis::AngX, 0.0, target, 0.0, HINGE_MOTOR_DAMPING);
            model.wheel.reanchor(&mut model.world, model.tail);
            model.world.step();
            self.steps_done += 1;
        }
    }

    /// The state in the common frame.
    pub fn state(&self) -> State {
        self.model.state(self.steps_done as f64 * self.dt)
    }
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
    /// MuJoCo steps per harness step.
    substeps: u32,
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
            substeps: {
                let settings = mujoco_model::Settings::default();
                assert_eq!(
                    settings.command,
                    mujoco_model::SubstepCommand::Interpolate,
                    "the raw loop interpolates the command as the engine does by default"
                );
                settings.substeps
            },
        }
    }

    /// Takes `steps` steps.
    pub fn run(&mut self, steps: u64) {
        let (theta_adr, theta_dof) = (self.qpos[2], self.dof[2]);
        for _ in 0..steps {
            let theta = self.data.qpos()[theta_adr];
            let theta_dot = self.data.qvel()[theta_dof];
            let command = self.command.advance(theta, theta_dot);
            // The engine's substeps, the command interpolated over them
            // (`mujoco_model::Settings`).
            let n = f64::from(self.substeps);
            for k in 0..self.substeps {
                let (phi, alpha) = command.at(f64::from(k) / n, self.dt);
                let ctrl = self.data.ctrl_mut();
                ctrl[0] = phi;
                ctrl[1] = alpha;
                self.data.step();
            }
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
    let rapier = RapierEngine::default();
    let mut raw = RawRapier::new(scenario);
    raw.run(steps);
    let harness = run_harness(&rapier, scenario);
    assert_eq!(
        raw.state(),
        harness,
        "raw rapier differs from `{}` on {}",
        rapier.name(),
        scenario.name
    );
    let mujoco = MujocoEngine::default();
    let mut raw = RawMujoco::new(scenario, mujoco_model(scenario));
    raw.run(steps);
    let harness = run_harness(&mujoco, scenario);
    assert_eq!(
        raw.state(),
        harness,
        "raw MuJoCo differs from `{}` on {}",
        mujoco.name(),
        scenario.name
    );
}
