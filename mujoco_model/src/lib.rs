//! The landfish as a MuJoCo model: MJCF generated from a scenario, run in
//! MuJoCo 3.17.0 through mujoco-rs, behind the common [`models::Engine`]
//! interface (issue 4).
//!
//! - [`mjcf`]: the model a MuJoCo user would write: planar joints `x`, `y`,
//!   `theta` on the tail, the hinge `phi` to the head, and a wheel that is a
//!   real frictional contact with the ground, so that MuJoCo's own
//!   constraint solver supplies the no-slip condition. The file is
//!   self-contained (keyframe `initial`, actuators) and byte-deterministic;
//!   [`export_mjcf`] is what `landfish export-mjcf` writes. The settings that
//!   decide fidelity, and why, are written down there.
//! - [`engine`]: [`MujocoEngine`] (`--engine mujoco`), which steps that model
//!   with the scenario's controller evaluated on MuJoCo's own state.
//!
//! The library itself is found as `cargo xtask setup` arranges
//! (MUJOCO_DYNAMIC_LINK_DIR, rpath); see `xtask/src/mujoco_runtime.rs`.

pub mod accuracy;
pub mod engine;
pub mod mjcf;

pub use accuracy::ACCURACY;
pub use engine::{MujocoEngine, MujocoSimulation};
pub use mjcf::{export_mjcf, MjcfError, Settings};
