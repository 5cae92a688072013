//! `landfish report`: the main job.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use crate::error::CliError;
use crate::{engines, report};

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
    /// Also find each engine's detection power on every built-in: the
    /// smallest parameter error that fails a gate (minutes, not seconds).
    #[arg(long)]
    pub power: bool,
}

pub fn run(args: &ReportArgs) -> Result<(), CliError> {
    let dir = report::out_dir(args.out.as_deref());
    let target = report::target::Target::prepare(&dir)?;
    let compared = engines::selected(args.engines.as_deref())?;
    let start = Instant::now();
    let bar = report::progress_bar();
    let power_names: Option<Vec<String>> = args.power.then(|| {
        compared
            .iter()
            .map(|e| e.engine.name().to_string())
            .collect()
    });
    let results = report::collect(&compared, power_names.as_deref(), &bar)?;
    bar.finish_and_clear();
    report::write(target.staging(), &results)?;
    target.commit()?;
    let failed_gates = results
        .comparisons
        .iter()
        .flat_map(|c| &c.engines)
        .filter(|e| !e.gates_passed && (e.failure.is_some() || !e.gates.is_empty()))
        .count();
    let not_holding: usize = results
        .claims
        .iter()
        .map(|(_, v)| v.iter().filter(|c| !c.holds).count())
        .sum();
    eprintln!(
        "report written to {} in {:.1} s: {failed_gates} engine runs failed a gate or did not finish; {not_holding} claim verdicts do not hold (see index.html)",
        dir.join("index.html").display(),
        start.elapsed().as_secs_f64()
    );
    if args.strict && failed_gates > 0 {
        return Err(CliError::GateFailed(format!(
            "{failed_gates} engine runs failed a gate"
        )));
    }
    Ok(())
}
