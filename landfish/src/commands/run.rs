//! `landfish run`: one scenario on one engine, as CSV.

use std::path::PathBuf;

use clap::Args;

use super::scenario_args::ScenarioArgs;
use crate::error::CliError;
use crate::output::{self, AtomicFile};
use crate::{csv, engines};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Engine to run (`analytic` is RK4 at dt; `analytic-adaptive` is the DOP853 reference).
    #[arg(long, default_value = "analytic")]
    pub engine: String,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Write the CSV here instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let engine = engines::by_name("--engine", &args.engine)?.engine;
    let scenario = args.scenario.load()?;
    // Open the output before running, so an unwritable path fails at once.
    let out = args.out.as_deref().map(AtomicFile::create).transpose()?;
    let trajectory = models::run(engine.as_ref(), &scenario)?;
    let text = csv::to_csv(&trajectory);
    match out {
        Some(file) => file.commit(text.as_bytes()),
        None => output::to_stdout(text.as_bytes()),
    }
}
