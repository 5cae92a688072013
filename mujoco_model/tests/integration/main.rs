//! The MuJoCo model's integration tests, in one binary to cut link time.
//! Every measurement uses the comparison's own definitions (`compare`): the
//! differences from the reference, the closed-loop amplification A and the
//! gates built from [`mujoco_model::ACCURACY`].

mod agreement;
mod common;
mod diagnostics;
mod errors;
mod export;
mod known_misses;
mod settings;
