//! The landfish as an MJCF model run in MuJoCo through mujoco-rs (issue: MuJoCo engine). Not built yet.
