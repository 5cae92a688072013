//! `landfish export-mjcf`: the scenario's standalone MJCF file.

use std::path::PathBuf;

use std::fmt::Write as _;

use clap::Args;
use mujoco_model::Target;

use super::scenario_args::ScenarioArgs;
use crate::engines;
use crate::error::CliError;
use crate::output::AtomicFile;

#[derive(Debug, Args)]
pub struct ExportArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The MJCF file to write (.xml).
    #[arg(long)]
    pub out: PathBuf,
    /// The simulator the file is for: `mujoco` (the engine's own model) or
    /// `mjx` (without the noslip pass MJX does not implement).
    #[arg(long, default_value = "mujoco")]
    pub target: String,
    /// The MuJoCo engine whose model to write: `mujoco`, or `mujoco[KEY=VALUE,…]`
    /// with its settings (docs/mujoco-model.md).
    #[arg(long, default_value = "mujoco")]
    pub engine: String,
    /// Also write the servos' ctrl of every MuJoCo step of the run as CSV
    /// (`ctrl_phi,ctrl_alpha`), for a replay elsewhere.
    #[arg(long, value_name = "FILE")]
    pub ctrl_trace: Option<PathBuf>,
}

pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    let scenario = args.scenario.load()?;
    if args.out.extension().is_none_or(|e| e != "xml") {
        return Err(CliError::Input(format!(
            "--out: {} must end in .xml (MJCF is XML)",
            args.out.display()
        )));
    }
    let target = Target::from_name(&args.target)
        .map_err(|reason| CliError::Input(format!("--target: {reason}")))?;
    let settings = target.settings_from(engines::mujoco_settings("--engine", &args.engine)?);
    let out = AtomicFile::create(&args.out)?;
    let trace_out = args
        .ctrl_trace
        .as_deref()
        .map(AtomicFile::create)
        .transpose()?;
    // The model is data of the scenario: a scenario MuJoCo cannot represent
    // (e.g. no mass left for the tail once the wheel's share is taken out) is
    // the user's input at fault.
    let mjcf = mujoco_model::export_mjcf_with(&scenario, &settings)
        .map_err(|e| CliError::Input(e.to_string()))?;
    if let Some(trace_out) = trace_out {
        let trace = mujoco_model::ctrl_trace(&scenario, &settings)
            .map_err(|e| CliError::Run(e.to_string()))?;
        let mut text = String::with_capacity(16 + 50 * trace.len());
        text.push_str("ctrl_phi,ctrl_alpha\n");
        for [phi, alpha] in trace {
            let _ = writeln!(text, "{phi:.16e},{alpha:.16e}");
        }
        trace_out.commit(text.as_bytes())?;
    }
    out.commit(mjcf.as_bytes())
}
