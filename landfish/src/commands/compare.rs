//! `landfish compare`: one scenario on every engine, measured against the
//! reference; exit 0 when every engine agrees, 3 when one does not (or its
//! run failed), 4 when none disagrees but some engine could not be judged
//! (no check that could fail was made).

use std::path::PathBuf;

use clap::Args;
use compare::gates::Family;
use compare::{comparison, Comparison, Policy, Settings, Verdict};
use models::Trajectory;

use super::scenario_args::ScenarioArgs;
use crate::error::CliError;
use crate::table::{render, sci};
use crate::{engines, json, output, trajectory};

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
    /// error from its step error (faster; those checks are then not judged,
    /// and an engine left without any check that could fail is
    /// inconclusive).
    #[arg(long)]
    pub no_refine: bool,
    /// The runs the refinement makes beside the run at dt: `windows` (dt/2
    /// and dt/4 in open loop; in closed loop dt, dt/2 and dt/4 over windows
    /// of --window seconds restarted at the reference's state, which the
    /// loop's amplification cannot part, seven runs' cost), `halving` (dt/2
    /// and dt/4 over the whole run, six runs' cost) or `coarse` (two
    /// coarser multiples of dt on the sample grid, 5·dt and 2·dt on the
    /// built-ins', under one run's cost, in open loop, falling back to
    /// halving where they are not in the asymptotic range, and saying so).
    #[arg(long, value_enum, default_value_t = RefinementArg::Windows)]
    pub refinement: RefinementArg,
    /// Hold each engine to the accuracy it states at this dt (agreement,
    /// position, slip, hinge, torque, work–energy, measured on the
    /// built-ins): exceeding it fails the comparison. Without it those are
    /// reported as figures, and only the correctness checks decide.
    #[arg(long)]
    pub hold_accuracy: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub trajectory: TrajectoryArgs,
}

/// `--refinement`: which steps the refinement runs beside dt.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RefinementArg {
    Windows,
    Halving,
    Coarse,
}

impl RefinementArg {
    pub fn steps(self) -> compare::Steps {
        match self {
            RefinementArg::Windows => compare::Steps::Windows,
            RefinementArg::Halving => compare::Steps::Halving,
            RefinementArg::Coarse => compare::Steps::Coarse,
        }
    }
}

/// A trajectory made elsewhere, judged like an engine's run.
#[derive(Debug, Clone, Args)]
pub struct TrajectoryArgs {
    /// A CSV of a run of the scenario made elsewhere (columns t, x, y,
    /// theta, phi, alpha, x_dot, y_dot, theta_dot; tau and hinge_error
    /// where there are), judged instead of the engines (beside them with
    /// --engines).
    #[arg(long, value_name = "FILE")]
    pub trajectory: Option<PathBuf>,
    /// The trajectory's name in the output (default: the file's stem).
    #[arg(long, requires = "trajectory")]
    pub name: Option<String>,
    /// Judge the trajectory by what this engine reaches on the scenario at
    /// twice the step (run here, and compared beside the trajectory with
    /// its refinement).
    #[arg(
        long,
        value_name = "ENGINE",
        requires = "trajectory",
        conflicts_with = "tolerance"
    )]
    pub like: Option<String>,
    /// Judge the trajectory by one limit on max |ΔJ_LT|, |ΔJ_RW|, |Δθ|
    /// (closed loop: × the scenario's amplification) and the settling gate.
    #[arg(
        long,
        value_name = "X",
        requires = "trajectory",
        allow_hyphen_values = true
    )]
    pub tolerance: Option<f64>,
}

/// A trajectory read for judging, with what judges it.
pub struct External {
    pub run: Trajectory,
    /// Its file, for the columns it has.
    pub path: PathBuf,
    pub judge: trajectory::Judge,
}

impl TrajectoryArgs {
    /// The trajectory named and read, with what judges it; `None` without
    /// --trajectory.
    pub fn load(&self, scenario: &models::Scenario) -> Result<Option<External>, CliError> {
        let Some(path) = &self.trajectory else {
            return Ok(None);
        };
        let judge = trajectory::Judge::new(self.like.as_deref(), self.tolerance)?;
        let name = match &self.name {
            Some(name) => name.clone(),
            None => path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "trajectory".to_string()),
        };
        trajectory::check_name("--name", &name)?;
        let run = trajectory::read(path, &name, scenario)?;
        Ok(Some(External {
            run,
            path: path.clone(),
            judge,
        }))
    }
}

pub fn run(args: &CompareArgs) -> Result<(), CliError> {
    let scenario = args.scenario.load()?;
    let external = args.trajectory.load(&scenario)?;
    // A trajectory is judged alone, or beside the engine it is judged like,
    // unless engines are asked for too.
    let mut engines = match (&external, &args.engines) {
        (Some(_), None) => Vec::new(),
        _ => engines::selected(args.engines.as_deref())?,
    };
    if let Some(like) = external.as_ref().and_then(|e| e.judge.like()) {
        if !engines.iter().any(|e| e.engine.name() == like) {
            engines.push(engines::under_test("--like", like)?);
        }
    }
    let settings = Settings {
        window: args.window,
        refine: !args.no_refine,
        steps: args.refinement.steps(),
        storage: compare::Storage::Auto,
        policy: Policy {
            hold_accuracy: args.hold_accuracy,
        },
        ..Settings::default()
    };
    let mut result = comparison::run(&scenario, &engines, &settings)?;
    if let Some(external) = external {
        let context = comparison::Context::from_comparison(&result);
        // The engine it is judged like is in the comparison: its run at dt
        // is that one.
        let at_dt = result
            .engines
            .iter()
            .find(|e| Some(e.engine.as_str()) == external.judge.like());
        let accuracy = external.judge.accuracy(&external.path, &context, at_dt)?;
        let name = external.run.engine.clone();
        let policy = Policy {
            hold_accuracy: external.judge.policy().hold_accuracy || args.hold_accuracy,
        };
        result.engines.push(context.judge_trajectory(
            &name,
            external.run,
            &accuracy,
            &settings,
            policy,
        )?);
    }
    if args.json {
        output::to_stdout(json::comparison(&result).as_bytes())?;
    } else {
        output::to_stdout(text(&result).as_bytes())?;
    }
    exit_for(&result)
}

/// 0 when every engine agrees; 3 when one disagrees or its run failed; 4
/// when none does but some engine could not be judged.
pub fn exit_for(c: &Comparison) -> Result<(), CliError> {
    let names = |wanted: &[Verdict]| -> Vec<&str> {
        c.engines
            .iter()
            .filter(|e| wanted.contains(&e.verdict()))
            .map(|e| e.engine.as_str())
            .collect()
    };
    let against = names(&[Verdict::Disagrees, Verdict::RunFailed]);
    let inconclusive = names(&[Verdict::Inconclusive]);
    if !against.is_empty() {
        Err(CliError::GateFailed(format!(
            "{}: {} not the paper's landfish, or its run failed",
            c.scenario.name,
            against.join(", ")
        )))
    } else if !inconclusive.is_empty() {
        Err(CliError::Inconclusive(format!(
            "{}: {} could not be judged: no check that could fail was made",
            c.scenario.name,
            inconclusive.join(", ")
        )))
    } else {
        Ok(())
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
                    verdict(e.verdict()),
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
        if let Some(f) = &e.failed_at_dt {
            out.push_str(&format!(
                "{}: its comparison at dt = {:.3e} s could not be made ({}); its row and checks are its comparison at dt/4 = {:.3e} s\n",
                e.engine, f.dt, f.failure, f.judged_at
            ));
        }
        for g in &e.gates {
            let family = match (g.family(), g.binding()) {
                (Family::Correctness, _) => "correctness",
                (Family::Accuracy, true) => "accuracy (held)",
                (Family::Accuracy, false) => "accuracy at this dt",
            };
            match (g.passed(), g.not_judged()) {
                (None, Some(reason)) => out.push_str(&format!(
                    "{}: [{family}] {}: not judged ({reason})\n",
                    e.engine,
                    g.quantity().label(),
                )),
                (passed, _) => {
                    let relation = match (passed, g.binding()) {
                        (Some(true), _) => "<=",
                        (_, true) => "EXCEEDS",
                        (_, false) => "exceeds",
                    };
                    out.push_str(&format!(
                        "{}: [{family}] {} = {:.3e} {relation} {:.1e} ({})\n",
                        e.engine,
                        g.quantity().label(),
                        g.value(),
                        g.limit(),
                        g.basis()
                    ));
                }
            }
        }
    }
    out.push_str("verdicts:\n");
    for e in &c.engines {
        out.push_str(&compare::verdict::line(e, &c.scenario.name));
        out.push('\n');
    }
    out
}

fn verdict(v: Verdict) -> String {
    match v {
        Verdict::Agrees => "agrees",
        Verdict::Disagrees => "DISAGREES",
        Verdict::Inconclusive => "inconclusive",
        Verdict::RunFailed => "FAILED",
    }
    .to_string()
}
