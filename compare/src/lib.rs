//! Cross-validation of the landfish engines, and the `landfish` CLI.
//!
//! The binary's commands live in [`commands`]; [`engines`] names every
//! engine the harness can run; [`csv`] and [`output`] write results.

pub mod claims;
pub mod cli;
pub mod commands;
pub mod comparison;
pub mod convergence;
pub mod csv;
pub mod engines;
pub mod error;
pub mod gates;
pub mod json;
pub mod metrics;
pub mod output;
pub mod report;
pub mod sensitivity;
pub mod series;
pub mod table;

pub use error::CliError;
