//! Argument parsing and dispatch for `landfish`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use models::Scenario;

use crate::commands;
use crate::error::CliError;

/// Cross-validation of the landfish's reduced model against rapier and MuJoCo.
#[derive(Debug, Parser)]
#[command(name = "landfish", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run one scenario on one engine and write its time series as CSV.
    Run(RunArgs),
    /// List the built-in scenarios.
    Scenarios,
    /// Run one scenario on every engine and measure each against the
    /// reference; exit 0 when every gate passes, 3 when one fails.
    Compare(CompareArgs),
    /// Error against dt for each engine: observed order and the dt below
    /// which an engine stops converging.
    Converge(ConvergeArgs),
    /// The main job: every built-in on every engine, the paper's claims,
    /// convergence and speed–accuracy, as an HTML report with metrics.json
    /// and CSVs.
    Report(ReportArgs),
    /// Write the scenario's landfish as a standalone MJCF file, with its
    /// initial state as the keyframe `initial`.
    ExportMjcf(ExportArgs),
}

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

#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Comma-separated engines to compare (default: every engine but the reference).
    #[arg(long)]
    pub engines: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ConvergeArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Comma-separated engines (default: every engine but the reference).
    #[arg(long)]
    pub engines: Option<String>,
    /// Comma-separated steps to try (s).
    #[arg(long, default_value = "4e-3,2e-3,1e-3,5e-4,2.5e-4")]
    pub dts: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Directory to write into (default: target/landfish-report).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Comma-separated engines (default: every engine but the reference).
    #[arg(long)]
    pub engines: Option<String>,
    /// Exit 3 when a gate fails (by default the report is written and the
    /// failures are findings in it).
    #[arg(long)]
    pub strict: bool,
}

#[derive(Debug, Args)]
pub struct ExportArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The MJCF file to write (.xml).
    #[arg(long)]
    pub out: PathBuf,
}

/// Parses the command line, runs the command, and turns any failure into a
/// one-line message on stderr and an exit code: 2 for bad input, 1 for a run
/// that could not finish, 3 for a failed gate.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(e),
    };
    let result = match cli.command {
        Command::Run(args) => commands::run::run(&args),
        Command::Scenarios => commands::scenarios::list(),
        Command::Compare(args) => commands::compare::run(&args),
        Command::Converge(args) => commands::converge::run(&args),
        Command::Report(args) => commands::report::run(&args),
        Command::ExportMjcf(args) => commands::export::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("landfish: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// Help and version go to stdout in full; a usage error is cut to its
/// message, on one line, which names the offending argument.
fn clap_exit(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            print!("{e}");
            ExitCode::SUCCESS
        }
        _ => {
            let text = e.to_string();
            // The message proper ends at the first blank line (before
            // "Usage:" and the tips); some messages continue on an indented
            // line, e.g. the list of missing arguments.
            let message = text.split("\n\n").next().unwrap_or("invalid arguments");
            let message: Vec<&str> = message.lines().map(str::trim).collect();
            let message = message.join(" ");
            let message = message.strip_prefix("error: ").unwrap_or(&message);
            eprintln!("landfish: {message}");
            ExitCode::from(2)
        }
    }
}
