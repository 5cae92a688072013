//! The landfish as a MuJoCo model: MJCF generated from a scenario, run in
//! MuJoCo 3.17.0 through mujoco-rs, behind the common [`models::Engine`]
//! interface.
//!
//! The model is the one a MuJoCo user would write: planar joints `x`, `y`,
//! `theta` on the tail, the hinge `phi` to the head, and a wheel that is a
//! real frictional contact with the ground, so that MuJoCo's own constraint
//! solver supplies the no-slip condition. What it is, each setting and the
//! measurements behind it: `docs/mujoco-model.md`.
//!
//! One job per module, each depending only on those above it:
//! - [`layout`]: the modelling [`Settings`] and the numbers derived from
//!   them, the parameters and dt (plain arithmetic);
//! - [`mjcf`]: the MJCF text: names, keyframe, generation (no MuJoCo);
//! - [`compile`]: the text compiled by MuJoCo, the wheel's equilibrium
//!   depth, [`export_mjcf`] (what `landfish export-mjcf` writes; the file
//!   is self-contained and byte-deterministic);
//! - [`engine`]: [`MujocoEngine`] (`--engine mujoco`), which steps that
//!   model with the scenario's controller evaluated on MuJoCo's own state;
//! - [`accuracy`]: what the model states of its own measured accuracy,
//!   [`ACCURACY`].
//!
//! The library itself is found as `cargo xtask setup` arranges
//! (MUJOCO_DYNAMIC_LINK_DIR, rpath); see `xtask/src/mujoco_runtime.rs`.

pub mod accuracy;
pub mod compile;
pub mod engine;
mod error;
pub mod layout;
pub mod mjcf;
pub mod target;

pub use accuracy::ACCURACY;
pub use compile::{export_mjcf, export_mjcf_for, export_mjcf_with, library_version};
pub use engine::{ctrl_trace, MujocoEngine, MujocoSimulation};
pub use error::MjcfError;
pub use layout::{Cone, Settings, SubstepCommand, TimeConstant, INTEGRATORS};
pub use target::Target;
