//! One module per `landfish` command.

pub mod compare;
pub mod converge;
pub mod export;
pub mod measure;
pub mod power;
pub mod report;
pub mod run;
pub mod scenario_args;
pub mod scenarios;
