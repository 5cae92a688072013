//! `landfish export-mjcf`: the scenario's standalone MJCF file.

use std::path::PathBuf;

use clap::Args;

use super::scenario_args::ScenarioArgs;
use crate::error::CliError;
use crate::output::AtomicFile;

#[derive(Debug, Args)]
pub struct ExportArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The MJCF file to write (.xml).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    let scenario = args.scenario.load()?;
    if args.out.extension().is_none_or(|e| e != "xml") {
        return Err(CliError::Input(format!(
            "--out: {} must end in .xml (MJCF is XML)",
            args.out.display()
        )));
    }
    let out = AtomicFile::create(&args.out)?;
    // The model is data of the scenario: a scenario MuJoCo cannot represent
    // (e.g. no mass left for the tail once the wheel's share is taken out) is
    // the user's input at fault.
    let mjcf = mujoco_model::export_mjcf(&scenario).map_err(|e| CliError::Input(e.to_string()))?;
    out.commit(mjcf.as_bytes())
}
