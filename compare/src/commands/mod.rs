//! One module per `landfish` command.

pub mod run;
pub mod scenarios;
