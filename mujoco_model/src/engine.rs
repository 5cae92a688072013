//! `--engine mujoco`: the generated model stepped by MuJoCo, with the
//! scenario's controller closed on MuJoCo's own state.
//!
//! Each step the harness evaluates α̇ from the controller on MuJoCo's
//! current θ, integrates it into the commanded hinge angle and rate
//! (φ_c, α_c), and writes them to the two servos' ctrl. Nothing else is
//! touched: no applied forces, no writes to qpos/qvel after the keyframe,
//! so the same MJCF in any MuJoCo behaves the same given the same ctrl.

use mujoco_rs::mujoco_c::{_mjtObjBase, mjtWarning};
use mujoco_rs::prelude::{MjData, MjModel};

use models::{Engine, EngineError, HingeCommand, Params, Scenario, Simulation, State};

use crate::compile::{build, joint_dof, joint_qpos};
use crate::layout::{Settings, SubstepCommand};
use crate::mjcf::names;

const ENGINE: &str = "mujoco";

/// `--engine mujoco`. The [`Settings`] default to the measured best.
#[derive(Debug, Clone, Copy, Default)]
pub struct MujocoEngine {
    pub settings: Settings,
}

impl Engine for MujocoEngine {
    fn name(&self) -> &'static str {
        ENGINE
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError> {
        let built = build(scenario, &self.settings).map_err(failed)?;
        Ok(Box::new(MujocoSimulation::new(
            scenario,
            built.model,
            &self.settings,
        )?))
    }
}

fn failed(e: impl std::fmt::Display) -> EngineError {
    EngineError::Failed {
        engine: ENGINE.to_string(),
        reason: e.to_string(),
    }
}

/// A run in progress.
pub struct MujocoSimulation {
    data: MjData<Box<MjModel>>,
    params: Params,
    dt: f64,
    steps_done: u64,
    /// The commanded hinge angle and rate, written to the servos' ctrl.
    command: HingeCommand,
    /// qpos and qvel addresses of x, y, θ, φ.
    qpos: [usize; 4],
    dof: [usize; 4],
    /// MuJoCo steps per harness step, and how the command is written over
    /// them.
    substeps: u32,
    command_over_substeps: SubstepCommand,
    /// The servos' mean force on the hinge over the last harness step
    /// (N·m); none before the first.
    tau: Option<f64>,
    /// Every MuJoCo step's ctrl, when recording (see [`ctrl_trace`]).
    recorded: Option<Vec<[f64; 2]>>,
}

impl MujocoSimulation {
    /// Starts from the model's keyframe `initial`; `settings` are those
    /// the model was built with (its substeps and how the command is
    /// written over them).
    pub fn new(
        scenario: &Scenario,
        model: MjModel,
        settings: &Settings,
    ) -> Result<MujocoSimulation, EngineError> {
        let mut qpos = [0; 4];
        let mut dof = [0; 4];
        for (i, name) in names::JOINTS.iter().enumerate() {
            qpos[i] = joint_qpos(&model, name).map_err(failed)?;
            dof[i] = joint_dof(&model, name).map_err(failed)?;
        }
        let key = model
            .name_to_id(_mjtObjBase::mjOBJ_KEY, names::KEYFRAME)
            .ok_or_else(|| failed(format!("the model has no keyframe `{}`", names::KEYFRAME)))?;
        let mut data = MjData::new(Box::new(model));
        data.reset_keyframe(key).map_err(failed)?;
        Ok(MujocoSimulation {
            data,
            params: scenario.params,
            dt: scenario.dt,
            steps_done: 0,
            command: HingeCommand::new(scenario),
            qpos,
            dof,
            substeps: settings.substeps.max(1),
            command_over_substeps: settings.command,
            tau: None,
            recorded: None,
        })
    }

    /// The underlying MuJoCo data (for diagnostics such as contact forces).
    pub fn data(&self) -> &MjData<Box<MjModel>> {
        &self.data
    }

    fn step(&mut self) {
        let theta = self.data.qpos()[self.qpos[2]];
        let theta_dot = self.data.qvel()[self.dof[2]];
        // The servos hold the command of the step's start; the command's
        // second-order rules (see `models::hinge`) keep φ_c on the exact
        // φ(t) where the plain rule would drift ~1e-2 rad over 20 s.
        let command = self.command.advance(theta, theta_dot);
        let n = f64::from(self.substeps);
        let mut torque = 0.0;
        for k in 0..self.substeps {
            let (phi, alpha) = match self.command_over_substeps {
                SubstepCommand::Hold => (command.phi_start, command.alpha_start),
                SubstepCommand::Interpolate => command.at(f64::from(k) / n, self.dt),
            };
            let ctrl = self.data.ctrl_mut();
            ctrl[0] = phi;
            ctrl[1] = alpha;
            if let Some(trace) = &mut self.recorded {
                trace.push([phi, alpha]);
            }
            self.data.step();
            torque += self.data.qfrc_actuator()[self.dof[3]];
        }
        self.tau = Some(torque / n);
        self.steps_done += 1;
    }
}

impl Simulation for MujocoSimulation {
    fn advance(&mut self, steps: u64) -> Result<(), EngineError> {
        for _ in 0..steps {
            self.step();
            // MuJoCo resets the data by itself when qacc turns bad, which
            // would silently restart the run: stop and report it instead.
            let bad = &self.data.ffi().warning[mjtWarning::mjWARN_BADQACC as usize];
            if bad.number > 0 {
                return Err(EngineError::Diverged {
                    engine: ENGINE.to_string(),
                    t: self.steps_done as f64 * self.dt,
                    quantity: format!("qacc at DOF {} (MuJoCo reset the simulation)", bad.lastinfo),
                    value: f64::NAN,
                });
            }
        }
        Ok(())
    }

    fn switches(&self) -> Vec<models::Switch> {
        self.command.switches()
    }

    fn state(&self) -> State {
        let q = self.data.qpos();
        let v = self.data.qvel();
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

    fn hinge_error(&self) -> f64 {
        self.data.qpos()[self.qpos[3]] - self.command.phi()
    }

    /// The servos' force on the hinge over the last harness step: MuJoCo's
    /// Euler step computes it once, at each MuJoCo step's start, and holds
    /// it over that step; the mean over the substeps.
    fn hinge_torque(&self) -> Option<f64> {
        self.tau
    }
}

/// The servos' ctrl of every MuJoCo step of `scenario` run by this engine
/// with `settings`, in order: what a replay of the exported file in another
/// simulator writes before each of its steps, so that the command is
/// computed once, here. In closed loop it is the command MuJoCo's own
/// states gave.
pub fn ctrl_trace(scenario: &Scenario, settings: &Settings) -> Result<Vec<[f64; 2]>, EngineError> {
    let built = build(scenario, settings).map_err(failed)?;
    let mut sim = MujocoSimulation::new(scenario, built.model, settings)?;
    sim.recorded = Some(Vec::with_capacity(
        (scenario.steps() * u64::from(settings.substeps)) as usize,
    ));
    sim.advance(scenario.steps())?;
    Ok(sim.recorded.take().unwrap_or_default())
}

impl MujocoSimulation {
    /// The parameters the run was built from.
    pub fn params(&self) -> &Params {
        &self.params
    }
}
