//! Which simulator an exported file is for. MuJoCo reads every option the
//! file uses; MJX, the JAX reimplementation, reads the same MJCF but not
//! all of it, and what it does not implement it either refuses or ignores.
//!
//! Checked in mujoco-mjx 3.17.0 (`mujoco/mjx/_src/io.py`, `_put_option`,
//! and `types.py`): it accepts the Euler, RK4 and implicitfast integrators,
//! the pyramidal and elliptic cones, and the CG and Newton solvers, and the
//! file's sphere–plane `<pair>`, slide and hinge joints (with the preload
//! spring's stiffness), and position and velocity actuators load. The
//! noslip pass is not implemented anywhere in `mjx/_src`: MJX ignores
//! `noslip_iterations` silently. The `mjx` target therefore writes no
//! noslip pass, so that the file says what MJX does.

use crate::layout::Settings;

/// The simulator an exported file is written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// MuJoCo: the engine's own model.
    Mujoco,
    /// MJX: the same model without the noslip pass it would ignore.
    Mjx,
}

impl Target {
    /// The target called `name` (`mujoco` or `mjx`); the message otherwise.
    pub fn from_name(name: &str) -> Result<Target, String> {
        match name {
            "mujoco" => Ok(Target::Mujoco),
            "mjx" => Ok(Target::Mjx),
            other => Err(format!("`{other}` is not `mujoco` or `mjx`")),
        }
    }

    /// The settings of a file for this target, from the defaults.
    pub fn settings(self) -> Settings {
        self.settings_from(Settings::default())
    }

    /// `settings` as this target can use them.
    pub fn settings_from(self, settings: Settings) -> Settings {
        match self {
            Target::Mujoco => settings,
            Target::Mjx => Settings {
                noslip_iterations: 0,
                ..settings
            },
        }
    }
}
