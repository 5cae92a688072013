//! The landfish binary's integration tests, in one binary to cut link time:
//! each runs the real `landfish` executable.

mod build_watch;
mod calibration;
mod cli;
mod commands;
mod common;
mod determinism;
mod edges;
mod engine_settings;
mod fit;
mod limits;
mod memory;
mod mujoco_closed_loop;
mod outputs;
mod position;
mod refinement;
mod settled_switch;
mod sweep;
mod symmetry;
mod torque;
mod trajectory;
