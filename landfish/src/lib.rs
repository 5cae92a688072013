//! The landfish harness as a program: the command line, the engine
//! registry, the report and the files it writes. The only crate that knows
//! flags, exit codes and output files; the binary `landfish` is a thin
//! shell over [`cli::main`], and a Python package can use the same
//! registry.
//!
//! - [`cli`] parses arguments, [`commands`] holds one module per command;
//! - [`engines`]: every engine, described once (name, builder, reference or
//!   accuracy, settings, plot colour); [`engine_name`]: the syntax of
//!   engine names (`mujoco[impratio=10]+m_h*1.02`) and of their lists;
//! - [`report`]: the HTML report with its plots, `metrics.json` and CSVs;
//! - [`sweep`]: grids of scenarios on several engines, sharded, resumed
//!   and merged, written as `cells.csv` and `cells.json`;
//! - [`csv`], [`json`], [`table`]: output formats; [`output`]: atomic
//!   file writes; [`provenance`]: what produced a result, in every JSON
//!   output and report; [`trajectory`]: a trajectory made elsewhere, read from
//!   CSV to be judged like an engine's run.

pub mod cleanup;
pub mod cli;
pub mod commands;
pub mod csv;
pub mod engine_name;
pub mod engines;
pub mod error;
pub mod json;
pub mod output;
pub mod provenance;
pub mod report;
pub mod sweep;
pub mod table;
pub mod trajectory;

pub use error::CliError;
