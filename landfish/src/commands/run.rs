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
    // Open the output before running, so an unwritable path (or a closed
    // standard output) fails at once.
    let mut out = args.out.as_deref().map(AtomicFile::create).transpose()?;
    if out.is_none() {
        output::check_stdout()?;
    }
    // Rows go out in chunks as the run makes them: memory stays the same
    // whatever the run's length.
    const CHUNK: usize = 1 << 16;
    let mut buffer = String::with_capacity(2 * CHUNK);
    buffer.push_str(csv::HEADER);
    buffer.push('\n');
    let mut flush = |buffer: &mut String| -> Result<(), CliError> {
        match &mut out {
            Some(file) => file.write(buffer.as_bytes())?,
            None => output::to_stdout(buffer.as_bytes())?,
        }
        buffer.clear();
        Ok(())
    };
    let switches = models::run_each(engine.as_ref(), &scenario, |sample| {
        if buffer.len() >= CHUNK {
            flush(&mut buffer)?;
        }
        csv::write_row(&mut buffer, sample);
        Ok::<(), CliError>(())
    })?;
    flush(&mut buffer)?;
    if let Some(file) = out {
        file.finish()?;
    }
    // Where a stage ended when settled, say where: the rows do not.
    if !scenario.control.ends_when_settled() {
        return Ok(());
    }
    let decimals = (-scenario.dt.log10()).ceil().max(0.0) as usize;
    for (i, s) in switches.iter().enumerate() {
        let cause = s.cause.describe();
        eprintln!(
            "{}: stage {i} ended at t = {:.decimals$} s ({cause})",
            engine.name(),
            s.time(scenario.dt)
        );
    }
    Ok(())
}
