//! Argument parsing and dispatch for `landfish`.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::commands::{
    self, calibrate, compare, converge, export, fit, limits, power, report, run, sweep,
};

/// Cross-validation of the landfish's reduced model against rapier and MuJoCo.
#[derive(Debug, Parser)]
#[command(name = "landfish", version, about)]
pub(crate) struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run one scenario on one engine and write its time series as CSV.
    Run(run::RunArgs),
    /// List the built-in scenarios.
    Scenarios,
    /// Run one scenario on every engine and measure each against the
    /// reference; exit 0 when every engine agrees, 3 when one does not, 4
    /// when nothing that could fail was judged.
    Compare(compare::CompareArgs),
    /// Error against dt for each engine: observed order and the dt below
    /// which an engine stops converging.
    Converge(converge::ConvergeArgs),
    /// The main job: every built-in on every engine, the paper's claims,
    /// convergence and speed–accuracy, as an HTML report with metrics.json
    /// and CSVs.
    Report(report::ReportArgs),
    /// A grid of scenarios (a built-in sweep or a TOML spec) on the
    /// reference and the engines, in parallel, as cells.csv and cells.json;
    /// sharded for clusters, resumable, merged with `sweep merge`.
    Sweep(sweep::SweepArgs),
    /// Write the scenario's landfish as a standalone MJCF file, with its
    /// initial state as the keyframe `initial`.
    ExportMjcf(export::ExportArgs),
    /// Per engine and parameter, the smallest relative error that makes
    /// some gate fail: how wrong a landfish must be before it is caught.
    Power(power::PowerArgs),
    /// The calibration study: every engine at its defaults and as 2 %, 1 %
    /// and 0.5 % mutants on random scenarios of the paper's family, with
    /// false-alarm and detection rates; sharded and resumable.
    Calibrate(calibrate::CalibrateArgs),
    /// Which landfish a run is: the reduced model's parameters that best
    /// explain an engine's run (extrapolated to dt → 0) or a trajectory
    /// made elsewhere, with what the run can and cannot identify.
    Fit(fit::FitArgs),
    /// Every figure each engine states of its own accuracy and the
    /// constants of the policy that turns them into limits (Markdown; the
    /// page docs/limits.md).
    Limits,
}

/// Parses the command line, runs the command, and turns any failure into a
/// one-line message on stderr and an exit code: 2 for bad input, 1 for a run
/// that could not finish, 3 for an engine that disagrees, 4 for a
/// comparison with nothing judged that could fail.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(e),
    };
    let result = match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Scenarios => commands::scenarios::list(),
        Command::Limits => limits::print(),
        Command::Compare(args) => compare::run(&args),
        Command::Converge(args) => converge::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::ExportMjcf(args) => export::run(&args),
        Command::Power(args) => power::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::Fit(args) => fit::run(&args),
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
            match crate::output::to_stdout(e.to_string().as_bytes()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("landfish: {e}");
                    ExitCode::from(e.exit_code())
                }
            }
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
