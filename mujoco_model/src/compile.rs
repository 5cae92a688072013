//! The generated text compiled by MuJoCo (through mujoco-rs): loading, the
//! wheel's loaded equilibrium depth for the keyframe, and the joint
//! addresses the engine reads its state from.

use mujoco_rs::mujoco_c::_mjtObjBase;
use mujoco_rs::prelude::{MjData, MjModel};

use models::Scenario;

use crate::error::MjcfError;
use crate::layout::{Layout, Settings};
use crate::mjcf::{self, names, Keyframe};
use crate::target::Target;

/// A generated model: its text and the compiled model.
pub struct Built {
    pub mjcf: String,
    pub model: MjModel,
    pub layout: Layout,
    pub keyframe: Keyframe,
}

/// Generates and compiles the scenario's model. The wheel's depth in the
/// keyframe is the loaded equilibrium, found on a first compilation: a
/// wheel started at zero depth falls for a step and lands with an impact
/// whose friction impulse kicks the whole system (`docs/mujoco-model.md`,
/// *Wheel mass, load and start*). The second text is the one returned.
pub fn build(scenario: &Scenario, settings: &Settings) -> Result<Built, MjcfError> {
    let layout = Layout::new(&scenario.params, scenario.dt, settings)?;
    let probe_key = mjcf::keyframe(scenario, &layout, 0.0);
    let probe = load(&mjcf::generate(scenario, settings, &layout, &probe_key))?;
    let depth = equilibrium_depth(&probe, &probe_key, layout.wheel_radius)?;
    let keyframe = mjcf::keyframe(scenario, &layout, depth);
    let text = mjcf::generate(scenario, settings, &layout, &keyframe);
    let model = load(&text)?;
    Ok(Built {
        mjcf: text,
        model,
        layout,
        keyframe,
    })
}

/// The scenario's MJCF with the default [`Settings`]: what
/// `landfish export-mjcf` writes. Needs the MuJoCo library, which finds the
/// wheel's loaded equilibrium depth for the keyframe.
pub fn export_mjcf(scenario: &Scenario) -> Result<String, MjcfError> {
    export_mjcf_for(scenario, Target::Mujoco)
}

/// The scenario's MJCF for `target` (see [`Target`]).
pub fn export_mjcf_for(scenario: &Scenario, target: Target) -> Result<String, MjcfError> {
    export_mjcf_with(scenario, &target.settings())
}

/// The scenario's MJCF under `settings` (`landfish export-mjcf --engine
/// 'mujoco[…]'`); its bytes depend on the scenario and the settings alone.
pub fn export_mjcf_with(scenario: &Scenario, settings: &Settings) -> Result<String, MjcfError> {
    build(scenario, settings).map(|built| built.mjcf)
}

fn load(text: &str) -> Result<MjModel, MjcfError> {
    MjModel::from_xml_string(text).map_err(|e| MjcfError::Load(one_line(&e.to_string())))
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The wheel_z (m, < 0) at which the contact's normal force balances the
/// preload at rest: qacc of wheel_z is −load/m_w out of contact and grows
/// monotonically with depth, so bisection on [−r/2, 0] finds its zero.
/// A fixed number of halvings (to ~1e-19·r) keeps the result, and so the
/// exported bytes, deterministic.
fn equilibrium_depth(model: &MjModel, key: &Keyframe, radius: f64) -> Result<f64, MjcfError> {
    let mut data = MjData::new(model);
    let z_adr = joint_qpos(model, names::WHEEL_Z)?;
    let z_dof = joint_dof(model, names::WHEEL_Z)?;
    let mut qacc_at = |z: f64| {
        data.qpos_mut().copy_from_slice(&key.qpos);
        data.qpos_mut()[z_adr] = z;
        data.qvel_mut().copy_from_slice(&key.qvel);
        data.qvel_mut()[z_dof] = 0.0;
        data.ctrl_mut().copy_from_slice(&key.ctrl);
        data.forward();
        data.qacc()[z_dof]
    };
    let (mut shallow, mut deep) = (0.0, -0.5 * radius);
    if qacc_at(deep) <= 0.0 {
        return Err(MjcfError::Contact(format!(
            "its contact does not carry the preload within half its radius ({radius} m)"
        )));
    }
    for _ in 0..64 {
        let mid = 0.5 * (shallow + deep);
        if qacc_at(mid) > 0.0 {
            deep = mid;
        } else {
            shallow = mid;
        }
    }
    Ok(deep)
}

fn joint_id(model: &MjModel, name: &str) -> Result<usize, MjcfError> {
    model
        .name_to_id(_mjtObjBase::mjOBJ_JOINT, name)
        .ok_or_else(|| MjcfError::Load(format!("the model has no joint `{name}`")))
}

/// The qpos address of joint `name`.
pub fn joint_qpos(model: &MjModel, name: &str) -> Result<usize, MjcfError> {
    Ok(model.jnt_qposadr()[joint_id(model, name)?] as usize)
}

/// The qvel (DOF) address of joint `name`.
pub fn joint_dof(model: &MjModel, name: &str) -> Result<usize, MjcfError> {
    Ok(model.jnt_dofadr()[joint_id(model, name)?] as usize)
}

/// The version of the MuJoCo library this process loaded (`mj_versionString`),
/// which names what actually ran, whatever mujoco-rs was built against.
pub fn library_version() -> String {
    // SAFETY: mj_versionString returns a pointer to a static NUL-terminated
    // string owned by the library.
    unsafe { std::ffi::CStr::from_ptr(mujoco_rs::mujoco_c::mj_versionString()) }
        .to_string_lossy()
        .into_owned()
}
