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
        let mut scenario = Scenario::resolve(&self.scenario)?;
        if let Some(dt) = self.dt {
            scenario.dt = dt;
        }
        if let Some(duration) = self.duration {
            scenario.duration = duration;
        }
        if let Some(sample) = self.sample {
            scenario.sample = sample;
        }
        scenario.validate()?;
        Ok(scenario)
    }
}
