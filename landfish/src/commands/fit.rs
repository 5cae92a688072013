//! `landfish fit`: which landfish a run is. The reduced model's parameters
//! that best explain an engine's run (at dt, dt/2 and dt/4, extrapolated to
//! dt → 0) or a trajectory made elsewhere, with what the run can and cannot
//! identify.

use std::path::PathBuf;

use clap::Args;
use compare::extrapolation::Levels;
use compare::fit::{self, Fit, Options, Refined};
use compare::mutant::Param;
use compare::EngineUnderTest;
use models::Scenario;
use serde_json::json;

use super::scenario_args::ScenarioArgs;
use crate::error::CliError;
use crate::table::render;
use crate::{engines, trajectory};

#[derive(Debug, Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The engine whose landfish to fit (settings and mutants allowed:
    /// 'rapier+m_h*1.02'), run at dt, dt/2 and dt/4.
    #[arg(
        long,
        required_unless_present = "trajectory",
        conflicts_with = "trajectory"
    )]
    pub engine: Option<String>,
    /// A CSV of a run of the scenario made elsewhere (the columns `compare
    /// --trajectory` reads).
    #[arg(long, value_name = "FILE")]
    pub trajectory: Option<PathBuf>,
    /// The trajectory's name in the output (default: the file's stem).
    #[arg(long, requires = "trajectory")]
    pub name: Option<String>,
    /// Comma-separated parameters to fit (m_t, m_h, i_t, i_h, a, b), or
    /// `all`; the others stay at the scenario's values.
    #[arg(long, default_value = "all")]
    pub params: String,
    /// Window (s): each window restarts the model from the run's own state;
    /// a whole number of samples.
    #[arg(long, default_value_t = compare::shadow::DEFAULT_WINDOW)]
    pub window: f64,
    /// Leave the hinge torque out of the residual (what a run without a
    /// torque sensor identifies).
    #[arg(long)]
    pub no_torque: bool,
    /// The most Levenberg–Marquardt iterations of each solve; a fit that
    /// needs more is an error naming its last step and residual (exit 1).
    #[arg(long, value_name = "N", default_value_t = compare::fit::DEFAULT_MAX_ITERATIONS as u32,
          value_parser = clap::value_parser!(u32).range(1..))]
    pub max_iterations: u32,
    /// Fit the engine's run at dt only (no extrapolation to dt → 0).
    #[arg(long, requires = "engine")]
    pub no_refine: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write the output here instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

pub fn run(args: &FitArgs) -> Result<(), CliError> {
    let scenario = args.scenario.load()?;
    // Open the output first, so an unwritable path fails before the fit.
    let out_file = args
        .out
        .as_deref()
        .map(crate::output::AtomicFile::create)
        .transpose()?;
    if out_file.is_none() {
        crate::output::check_stdout()?;
    }
    let options = Options {
        params: params("--params", &args.params)?,
        window: args.window,
        torque: !args.no_torque,
        max_iterations: args.max_iterations as usize,
    };
    let (subject, result) = match (&args.engine, &args.trajectory) {
        (Some(name), _) => {
            let engine = engines::under_test("--engine", name)?;
            let subject = engine.engine.name().to_string();
            (
                subject,
                of_engine(&engine, &scenario, &options, !args.no_refine)?,
            )
        }
        (None, Some(path)) => {
            let name = args.name.clone().unwrap_or_else(|| {
                path.file_stem().map_or("trajectory".to_string(), |s| {
                    s.to_string_lossy().into_owned()
                })
            });
            trajectory::check_name("--name", &name)?;
            let run = trajectory::read(path, &name, &scenario)?;
            (
                name,
                Outcome::Single(Box::new(fit::fit(&scenario, &run, &options)?)),
            )
        }
        (None, None) => unreachable!("clap requires --engine or --trajectory"),
    };
    let out = if args.json {
        result.json(&subject)
    } else {
        text(&scenario, &subject, &result)
    };
    match out_file {
        Some(file) => file.commit(out.as_bytes()),
        None => crate::output::to_stdout(out.as_bytes()),
    }
}

/// The fit of `engine`'s landfish on `scenario`: at dt, dt/2 and dt/4,
/// extrapolated, where `refine` and the engine states its order of
/// convergence; else at dt alone (an engine that states none, the analytic
/// RK4 path, is converged to rounding: no step error to extrapolate).
pub fn of_engine(
    engine: &EngineUnderTest,
    scenario: &Scenario,
    options: &Options,
    refine: bool,
) -> Result<Outcome, CliError> {
    let order = engine
        .accuracy
        .convergence
        .map(|c| c.order)
        .filter(|_| refine);
    let Some(order) = order else {
        let run = models::run(engine.engine.as_ref(), scenario)?;
        return Ok(Outcome::Single(Box::new(fit::fit(
            scenario, &run, options,
        )?)));
    };
    let levels = Levels::HALVING;
    let mut fits = Vec::with_capacity(3);
    for s in &levels.scenarios(scenario)? {
        let run = models::run(engine.engine.as_ref(), s)?;
        fits.push(fit::fit(s, &run, options)?);
    }
    let fits: [Fit; 3] = fits.try_into().expect("three levels");
    Ok(Outcome::Refined(Box::new(fit::refine(levels, fits, order))))
}

/// A fit at one step, or three extrapolated.
pub enum Outcome {
    Single(Box<Fit>),
    Refined(Box<Refined>),
}

impl Outcome {
    /// What `fit --json` prints (and the Python package's `fit` returns):
    /// `subject` (the engine's name or the trajectory's) and the fit, under
    /// `fit` at one step or `refined` at three, with the provenance.
    pub fn json(&self, subject: &str) -> String {
        let value = match self {
            Outcome::Single(f) => json!({ "subject": subject, "fit": f }),
            Outcome::Refined(r) => json!({ "subject": subject, "refined": r }),
        };
        crate::json::pretty(crate::json::stamped(value))
    }

    /// The fit whose identification is reported: the finest.
    pub fn finest(&self) -> &Fit {
        match self {
            Outcome::Single(f) => f,
            Outcome::Refined(r) => &r.fits[2],
        }
    }
}

/// The parameters given to `flag` (`--params`, or the Python package's
/// `params`): names from [`Param::ALL`] or `all`.
pub fn params(flag: &str, list: &str) -> Result<Vec<Param>, CliError> {
    if list.trim() == "all" {
        return Ok(Param::ALL.to_vec());
    }
    list.split(',')
        .map(|name| {
            Param::from_name(name.trim()).ok_or_else(|| {
                CliError::Input(format!(
                    "{flag}: `{}` is not a parameter (m_t, m_h, i_t, i_h, a, b or all)",
                    name.trim()
                ))
            })
        })
        .collect()
}

fn interval(i: Option<[f64; 2]>) -> String {
    i.map_or("-".to_string(), |[lo, hi]| format!("[{lo:.6}, {hi:.6}]"))
}

fn text(scenario: &Scenario, subject: &str, outcome: &Outcome) -> String {
    let f = outcome.finest();
    let id = &f.identification;
    let columns: Vec<&str> = f.columns.iter().map(|c| c.name()).collect();
    let mut out = format!(
        "fit of {subject} on {}: {} windows of {} s, columns {}{}\n",
        scenario.name,
        f.windows,
        f.window,
        columns.join(", "),
        match outcome {
            Outcome::Single(_) => String::new(),
            Outcome::Refined(r) => format!(
                "; at {}, extrapolated to dt → 0 (order {})",
                Levels { steps: r.steps }.names(),
                r.order
            ),
        }
    );
    for l in &f.left_out {
        out.push_str(&format!("column {} left out: {}\n", l.column.name(), l.why));
    }
    if id.estimates.is_empty() {
        out.push_str(&format!(
            "the run identifies none of {}: every direction of them is one it cannot see\n",
            f.params
                .iter()
                .map(|p| p.name())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    } else {
        match outcome {
            Outcome::Single(f) => {
                let rows: Vec<Vec<String>> = f
                    .identification
                    .estimates
                    .iter()
                    .map(|e| {
                        vec![
                            e.param.name().to_string(),
                            format!("{:.6}", e.factor),
                            interval(e.interval),
                            format!("{:.6}", e.value),
                        ]
                    })
                    .collect();
                out.push_str(&render(
                    &["parameter", "factor", "95 % interval", "value"],
                    &rows,
                ));
            }
            Outcome::Refined(r) => {
                let rows: Vec<Vec<String>> = r
                    .estimates
                    .iter()
                    .map(|e| {
                        vec![
                            e.param.name().to_string(),
                            format!("{:.6}", e.factor),
                            interval(e.interval),
                            e.factors
                                .iter()
                                .map(|x| format!("{x:.6}"))
                                .collect::<Vec<_>>()
                                .join(" "),
                            if e.extrapolated { "yes" } else { "no" }.to_string(),
                        ]
                    })
                    .collect();
                out.push_str(&render(
                    &[
                        "parameter",
                        "factor at dt → 0",
                        "95 % interval",
                        "factors at the three steps",
                        "extrapolated",
                    ],
                    &rows,
                ));
                if let Some(why) = &r.not_extrapolated {
                    out.push_str(&format!("not extrapolated: {why}\n"));
                }
            }
        }
    }
    if !id.held.is_empty() {
        out.push_str(&format!(
            "held at the scenario's values, one per unseen direction: {}\n",
            id.held
                .iter()
                .map(|p| p.name())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let rows: Vec<Vec<String>> = match outcome {
        Outcome::Single(_) => id
            .coefficients
            .iter()
            .map(|c| {
                vec![
                    c.name.to_string(),
                    format!("{:.6}", c.factor),
                    interval(c.interval),
                    format!("{:.6}", c.value),
                ]
            })
            .collect(),
        Outcome::Refined(r) => r
            .coefficients
            .iter()
            .map(|c| {
                vec![
                    c.name.to_string(),
                    format!("{:.6}", c.factor),
                    interval(c.interval),
                    if c.extrapolated { "yes" } else { "no" }.to_string(),
                ]
            })
            .collect(),
    };
    if !rows.is_empty() {
        out.push_str(
            "what the run identifies whatever is held (factors over the scenario's values):\n",
        );
        let last = match outcome {
            Outcome::Single(_) => "value",
            Outcome::Refined(_) => "extrapolated",
        };
        out.push_str(&render(
            &["combination", "factor", "95 % interval", last],
            &rows,
        ));
    }
    for u in &id.unseen {
        out.push_str(&format!(
            "unseen{}: {}\n",
            if u.derived {
                ""
            } else {
                " (not derived: a finding of this run)"
            },
            u.name
        ));
    }
    let r = &f.residual;
    if f.columns.is_empty() {
        return out;
    }
    out.push_str(&format!(
        "residual (each column over its range): rms {:.2e} from {:.2e} at the scenario's parameters; largest {:.2e} in {} at t = {} s\n",
        r.rms, r.initial_rms, r.max, r.column_max.map_or("-", |c| c.name()), r.t_max
    ));
    if let Outcome::Refined(refined) = outcome {
        let m = &refined.remaining;
        out.push_str(&if m.falls_like_step_error {
            format!(
                "the residual falls with dt as the step error does ({:.2e}, {:.2e}, {:.2e}): the parameters explain the run down to its step error (left at dt → 0: {:.2e} ± {:.2e})\n",
                m.rms[0], m.rms[1], m.rms[2], m.at_zero_step, m.uncertainty
            )
        } else {
            format!(
                "the residual does not fall with dt as the step error does ({:.2e}, {:.2e}, {:.2e}): {:.2e} is left that no fitted parameter explains\n",
                m.rms[0], m.rms[1], m.rms[2], m.at_zero_step
            )
        });
    }
    out.push_str(&format!(
        "intervals: {}\ntime: {:.2} s, {:.3} s per window ({} model integrations)\n",
        id.interval_basis, f.seconds, f.seconds_per_window, f.evaluations
    ));
    out
}
