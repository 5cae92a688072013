//! `landfish converge`: error against dt per engine.

use clap::Args;
use compare::convergence::{self, Study};

use super::scenario_args::ScenarioArgs;
use crate::engines;
use crate::error::CliError;
use crate::table::{render, sci};

#[derive(Debug, Args)]
pub struct ConvergeArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Comma-separated engines (default: every engine but the reference).
    #[arg(long)]
    pub engines: Option<String>,
    /// Comma-separated steps to try (s) [default: 5e-3,2e-3,1e-3,5e-4,2.5e-4,
    /// each dividing the built-ins' sample of 0.01 s].
    #[arg(long)]
    pub dts: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &ConvergeArgs) -> Result<(), CliError> {
    let scenario = args.scenario.load()?;
    let engines = engines::selected(args.engines.as_deref())?;
    let mut dts = match &args.dts {
        Some(list) => super::positive_list("--dts", list, " of seconds")?,
        None => convergence::DEFAULT_DTS.to_vec(),
    };
    dts.sort_by(|a, b| b.total_cmp(a));
    let studies = engines
        .iter()
        .map(|e| convergence::study(e.engine.as_ref(), &scenario, &dts))
        .collect::<Result<Vec<_>, _>>()?;
    let out = if args.json {
        crate::json::pretty(crate::json::stamped_list(
            "studies",
            serde_json::to_value(&studies).expect("studies serialize"),
        ))
    } else {
        text(&scenario.name, &studies)
    };
    crate::output::to_stdout(out.as_bytes())?;
    Ok(())
}

/// The studies as a table, then each engine's order and floor.
pub fn text(name: &str, studies: &[Study]) -> String {
    let header = [
        "engine",
        "dt",
        "max |ΔJ|,|Δθ|",
        "order",
        "shadow max",
        "shadow order",
        "wall s per sim s",
    ];
    let rows: Vec<Vec<String>> = studies
        .iter()
        .flat_map(|s| {
            s.points.iter().map(move |p| {
                vec![
                    s.engine.clone(),
                    format!("{:e}", p.dt),
                    p.failure
                        .as_ref()
                        .map_or(sci(p.error), |_| "FAILED".to_string()),
                    p.order.map_or("-".to_string(), |o| format!("{o:.2}")),
                    sci(p.shadow),
                    p.shadow_order
                        .map_or("-".to_string(), |o| format!("{o:.2}")),
                    sci(p.cost),
                ]
            })
        })
        .collect();
    let mut out = format!(
        "{name}: error against {} as dt falls\n",
        compare::reference::name()
    );
    out.push_str(&render(&header, &rows));
    for s in studies {
        out.push_str(&format!(
            "{}: fitted order {}; {}\n",
            s.engine,
            s.fitted_order
                .map_or("-".to_string(), |o| format!("{o:.2}")),
            match s.floor_dt {
                Some(dt) => format!(
                    "stops converging below dt = {dt:e} (error {})",
                    sci(s.floor_error)
                ),
                None => "converges over every dt tried".to_string(),
            }
        ));
        for p in s.points.iter().filter(|p| p.failure.is_some()) {
            out.push_str(&format!(
                "{} at dt = {}: {}\n",
                s.engine,
                p.dt,
                p.failure.as_deref().unwrap_or("")
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    #[test]
    fn the_help_states_the_default_dts() {
        let command = crate::cli::Cli::command();
        let converge = command
            .find_subcommand("converge")
            .expect("converge is a command");
        let help = converge
            .get_arguments()
            .find(|a| a.get_id() == "dts")
            .and_then(|a| a.get_help())
            .expect("--dts has help")
            .to_string();
        let listed: Vec<String> = compare::convergence::DEFAULT_DTS
            .iter()
            .map(|dt| format!("{dt:e}"))
            .collect();
        assert!(help.contains(&listed.join(",")), "{help}");
    }
}
