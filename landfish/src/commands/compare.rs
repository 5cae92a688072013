//! `landfish compare`: one scenario on every engine, measured against the
//! reference; exit 0 when every gate passes, 3 when one fails.

use clap::Args;
use compare::{comparison, Comparison, Settings};

use super::scenario_args::ScenarioArgs;
use crate::error::CliError;
use crate::table::{render, sci};
use crate::{engines, json, output};

#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Comma-separated engines to compare (default: every engine but the reference).
    #[arg(long)]
    pub engines: Option<String>,
    /// Shadow window (s): the reference is restarted from each engine's own
    /// state every WINDOW seconds; a whole number of samples.
    #[arg(long, default_value_t = compare::shadow::DEFAULT_WINDOW)]
    pub window: f64,
    /// Skip the runs at dt/2 and dt/4 that separate each engine's model
    /// error from its step error (faster; those gates are then not applied).
    #[arg(long)]
    pub no_refine: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &CompareArgs) -> Result<(), CliError> {
    let scenario = args.scenario.load()?;
    let engines = engines::selected(args.engines.as_deref())?;
    let result = comparison::run(
        &scenario,
        &engines,
        &Settings {
            window: args.window,
            refine: !args.no_refine,
        },
    )?;
    if args.json {
        output::to_stdout(format!("{}\n", json::comparison(&result)).as_bytes())?;
    } else {
        output::to_stdout(text(&result).as_bytes())?;
    }
    if result.all_gates_passed() {
        Ok(())
    } else {
        Err(CliError::GateFailed(format!(
            "{}: a gate failed",
            scenario.name
        )))
    }
}

/// The comparison as a table, one row per engine, then the gates.
pub fn text(c: &Comparison) -> String {
    let header = [
        "engine", "|ΔJ_LT|", "|ΔJ_RW|", "|Δθ|", "|Δx|", "|Δy|", "|Δφ|", "shadow", "slip", "hinge",
        "ΔT/T0", "Δτ/τ", "work", "wall s", "steps/s", "gates",
    ];
    let rows: Vec<Vec<String>> = c
        .engines
        .iter()
        .map(|e| match &e.metrics {
            Some(m) => {
                let q = &m.max_abs_error;
                vec![
                    e.engine.clone(),
                    sci(Some(q.j_lt)),
                    sci(Some(q.j_rw)),
                    sci(Some(q.theta)),
                    sci(Some(q.x)),
                    sci(Some(q.y)),
                    sci(Some(q.phi)),
                    sci(m.shadow.map(|s| s.max)),
                    sci(Some(m.lateral_slip.max)),
                    sci(Some(m.hinge_error.max)),
                    sci(m.energy_drift),
                    sci(m.torque.map(|t| t.relative())),
                    sci(m.work_energy.map(|w| w.relative())),
                    format!("{:.3}", m.wall_time),
                    format!("{:.3e}", m.steps_per_second),
                    verdict(e.gates_passed, e.gates.is_empty()),
                ]
            }
            None => {
                let mut row = vec![e.engine.clone()];
                row.extend(std::iter::repeat_n("-".to_string(), 14));
                row.push("FAILED".to_string());
                row
            }
        })
        .collect();
    let mut out = format!(
        "{}: max abs error against {} over {} s, dt = {} s\n",
        c.scenario.name,
        compare::reference::name(),
        c.scenario.duration,
        c.scenario.dt
    );
    if let Some(a) = c.amplification {
        out.push_str(&format!(
            "closed loop: a change of θ0 grows {a:.3e}-fold (max |ΔJ|, |Δθ| per rad)\n"
        ));
    }
    if let Some(w) = c
        .engines
        .iter()
        .find_map(|e| e.metrics.as_ref().and_then(|m| m.shadow))
    {
        out.push_str(&format!(
            "shadow: the largest max |ΔJ|, |Δθ| inside a {} s window against the reference restarted from the engine's own state\n",
            w.window
        ));
    }
    out.push_str("Δτ/τ: max |τ − τ the reduced model needs at the engine's state| / max |τ|, outside the servos' settling; work: max |T − T0 − ∫τ·α dt| / max T\n");
    out.push_str(&render(&header, &rows));
    for e in &c.engines {
        if let Some(reason) = &e.failure {
            out.push_str(&format!("{}: run failed: {reason}\n", e.engine));
        }
        for g in &e.gates {
            let verdict = match (g.passed, g.can_fail) {
                (_, false) => "(cannot fail)",
                (true, true) => "<=",
                (false, true) => "EXCEEDS",
            };
            out.push_str(&format!(
                "{}: {} = {:.3e} {verdict} {:.1e} ({})\n",
                e.engine,
                g.quantity.label(),
                g.value,
                g.limit,
                g.basis
            ));
        }
    }
    out
}

fn verdict(passed: bool, none: bool) -> String {
    match (passed, none) {
        (_, true) => "none".to_string(),
        (true, false) => "pass".to_string(),
        (false, false) => "FAIL".to_string(),
    }
}
