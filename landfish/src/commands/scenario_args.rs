//! The arguments every command that runs a scenario shares.

use clap::Args;
use models::Scenario;

use crate::error::CliError;

/// Which scenario to run, with optional overrides of its timing.
#[derive(Debug, Clone, Args)]
pub struct ScenarioArgs {
    /// A built-in scenario's name (see `landfish scenarios`) or a TOML file.
    #[arg(long)]
    pub scenario: String,
    /// Engine step (s), overriding the scenario's `dt`.
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Simulated time (s), overriding the scenario's `duration`.
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// Output interval (s), overriding the scenario's `sample`.
    #[arg(long, allow_hyphen_values = true)]
    pub sample: Option<f64>,
}

impl ScenarioArgs {
    /// The scenario with the overrides applied, validated as a whole.
    pub fn load(&self) -> Result<Scenario, CliError> {
        let scenario = Scenario::resolve(&self.scenario)?;
        with_overrides(scenario, self.dt, self.duration, self.sample)
    }
}

/// `scenario` with its step, duration and output interval overridden where
/// given, validated as a whole: the CLI's `--dt`, `--duration`, `--sample`
/// and the Python package's `dt=`, `duration=`, `sample=`.
pub fn with_overrides(
    mut scenario: Scenario,
    dt: Option<f64>,
    duration: Option<f64>,
    sample: Option<f64>,
) -> Result<Scenario, CliError> {
    if let Some(dt) = dt {
        scenario.dt = dt;
    }
    if let Some(duration) = duration {
        scenario.duration = duration;
    }
    if let Some(sample) = sample {
        scenario.sample = sample;
    }
    scenario.validate()?;
    Ok(scenario)
}
