//! One module per `landfish` command.

pub mod compare;
pub mod run;
pub mod scenarios;
