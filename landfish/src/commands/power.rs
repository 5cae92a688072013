//! `landfish power`: per engine and parameter, the smallest relative error
//! that makes some binding check fail; undefined where the unmutated
//! engine does not agree.

use clap::Args;
use compare::comparison::Context;
use compare::power::{self, Power};
use compare::Settings;

use super::scenario_args::ScenarioArgs;
use crate::engines;
use crate::error::CliError;
use crate::table::render;

#[derive(Debug, Args)]
pub struct PowerArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Comma-separated engines (default: every engine but the reference).
    #[arg(long)]
    pub engines: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &PowerArgs) -> Result<(), CliError> {
    let scenario = args.scenario.load()?;
    // Every name checked (and the reference refused) before any work.
    let selected = engines::selected(args.engines.as_deref())?;
    // Each engine is built again for every mutant the search makes, by its
    // canonical name.
    let names: Vec<String> = selected
        .iter()
        .map(|e| e.engine.name().to_string())
        .collect();
    let context = Context::new(&scenario, compare::Storage::Auto)?;
    // A search per engine, parameter and sign, minutes in all: the bar
    // counts the parameters searched.
    let bar = crate::report::progress_bar("parameters");
    bar.set_length((selected.len() * compare::mutant::Param::ALL.len()) as u64);
    let mut results = Vec::new();
    for (name, under_test) in names.iter().zip(&selected) {
        let build = || {
            engines::by_name("--engines", name)
                .expect("the name was accepted above")
                .engine
        };
        results.push(power::power(
            &context,
            &build,
            &under_test.accuracy,
            &Settings::default(),
            &|| bar.inc(1),
        )?);
    }
    bar.finish_and_clear();
    let out = if args.json {
        crate::json::pretty(crate::json::stamped_list(
            "power",
            serde_json::to_value(&results).expect("power results serialize"),
        ))
    } else {
        text(&scenario.name, &results)
    };
    crate::output::to_stdout(out.as_bytes())?;
    Ok(())
}

/// The thresholds as a table, one row per engine and parameter.
pub fn text(scenario: &str, results: &[Power]) -> String {
    let header = [
        "engine",
        "param",
        "threshold",
        "+δ fails / passes",
        "−δ fails / passes",
        "gate",
        "note",
    ];
    let pct = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.3} %", 100.0 * v));
    let rows: Vec<Vec<String>> = results
        .iter()
        .flat_map(|r| {
            r.params.iter().map(move |p| {
                let side = |s: &Option<power::Search>| {
                    s.as_ref().map_or("-".to_string(), |s| {
                        format!("{} / {}", pct(s.fails_at), pct(s.passes_at))
                    })
                };
                let gate = [p.up, p.down]
                    .iter()
                    .flatten()
                    .filter_map(|s| s.gate.map(|g| g.label()))
                    .next()
                    .unwrap_or("-");
                let note = if p.undetectable {
                    "undetectable: the scenario has no sensitivity to it".to_string()
                } else if let Some(other) = p.not_separable_from {
                    format!("not separable from {other}")
                } else if p.threshold.is_none() {
                    format!("no error up to {} % fails", 100.0 * power::LARGEST)
                } else if p.threshold == Some(power::SMALLEST) {
                    "at the search floor: nothing was seen to pass below it".to_string()
                } else {
                    String::new()
                };
                vec![
                    r.engine.clone(),
                    p.param.to_string(),
                    pct(p.threshold),
                    side(&p.up),
                    side(&p.down),
                    gate.to_string(),
                    note,
                ]
            })
        })
        .collect();
    let mut out = format!(
        "{scenario}: the smallest relative parameter error that fails a check (the worse sign)\n"
    );
    out.push_str(&render(&header, &rows));
    for r in results {
        if let Some(reason) = &r.undefined {
            out.push_str(&format!("{}: undefined: {reason}\n", r.engine));
        }
    }
    out
}
