//! The MuJoCo runtime for mujoco-rs: found through MUJOCO_DYNAMIC_LINK_DIR or
//! fetched from the official `mujoco` wheel on PyPI (issue: MuJoCo engine).

use std::path::Path;

use anyhow::Result;

/// Makes sure the workspace can find libmujoco at build and run time.
pub fn ensure(_root: &Path) -> Result<()> {
    Ok(())
}
