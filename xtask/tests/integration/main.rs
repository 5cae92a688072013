//! xtask's integration tests, in one binary: the workspace's architecture
//! rules (ARCHITECTURE.md), checked from its sources and `cargo metadata`
//! without compiling any engine.

mod compare_flags;
mod crate_dependencies;
mod module_cycles;
mod results;
mod rust_source;
mod stated_limits;
mod workspace;
