//! `landfish report`: the main job.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use compare::Verdict;

use crate::error::CliError;
use crate::{engines, report, trajectory};

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Directory to write into (default: target/landfish-report).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Comma-separated engines (default: every engine but the reference).
    #[arg(long)]
    pub engines: Option<String>,
    /// Exit 3 when an engine disagrees or a run fails, 4 when none does but
    /// some run could not be judged (by default the report is written and
    /// both are findings in it).
    #[arg(long)]
    pub strict: bool,
    /// Also find each engine's detection power on every built-in: the
    /// smallest parameter error that fails a gate (minutes, not seconds).
    #[arg(long)]
    pub power: bool,
    /// A trajectory made elsewhere, as SCENARIO:NAME=FILE (a built-in's
    /// name, the name it is shown under, its CSV as `compare --trajectory`
    /// reads it); repeatable. It appears in the scenario's tables and plots
    /// beside the engines.
    #[arg(long, value_name = "SCENARIO:NAME=FILE")]
    pub trajectory: Vec<String>,
    /// Judge the trajectories by what this engine reaches on their
    /// scenarios at twice the step (as `compare --like`).
    #[arg(long, value_name = "ENGINE", conflicts_with = "tolerance")]
    pub like: Option<String>,
    /// Judge the trajectories by one limit on max |ΔJ_LT|, |ΔJ_RW|, |Δθ|.
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    pub tolerance: Option<f64>,
    /// Where the stored calibration study is read from (its
    /// `calibration/` and `validation/`, as `cargo xtask calibrate` writes
    /// them); the report shows it, it does not run it.
    #[arg(
        long,
        value_name = "DIR",
        default_value = "target/landfish-calibration"
    )]
    pub calibration: PathBuf,
    /// Where the stored fits are read from (`landfish fit --json` outputs,
    /// as `cargo xtask fit` writes them); the report shows them, it does
    /// not run them.
    #[arg(long, value_name = "DIR", default_value = "target/landfish-fits")]
    pub fits: PathBuf,
    /// Where the stored settings maps are read from (DIR/mujoco-settings/
    /// and DIR/rapier-settings/, as `landfish sweep --out` writes them);
    /// the report shows them, it does not run them.
    #[arg(long, value_name = "DIR", default_value = "target/landfish-settings")]
    pub settings: PathBuf,
}

/// One `--trajectory SCENARIO:NAME=FILE`, read and ready to be judged.
struct External {
    scenario: String,
    run: models::Trajectory,
    /// Its file, for the columns it has.
    path: std::path::PathBuf,
    judge: trajectory::Judge,
}

/// Reads every `--trajectory` before anything runs, so a bad one costs
/// nothing.
fn externals(args: &ReportArgs) -> Result<Vec<External>, CliError> {
    if args.trajectory.is_empty() {
        if args.like.is_some() || args.tolerance.is_some() {
            return Err(CliError::Input(
                "--like and --tolerance judge --trajectory, which was not given".to_string(),
            ));
        }
        return Ok(Vec::new());
    }
    let judge = trajectory::Judge::new(args.like.as_deref(), args.tolerance)?;
    let mut names: Vec<(String, String)> = Vec::new();
    args.trajectory
        .iter()
        .map(|spec| {
            let bad = |why: &str| {
                CliError::Input(format!(
                    "--trajectory: `{spec}`: {why} (expected SCENARIO:NAME=FILE)"
                ))
            };
            let (scenario, rest) = spec.split_once(':').ok_or_else(|| bad("no `:`"))?;
            let (name, file) = rest.split_once('=').ok_or_else(|| bad("no `=`"))?;
            let s = models::builtin(scenario).ok_or_else(|| {
                bad(&format!(
                    "`{scenario}` is not a built-in scenario (known: {})",
                    models::builtin_names().join(", ")
                ))
            })?;
            trajectory::check_name("--trajectory", name)?;
            if names.contains(&(scenario.to_string(), name.to_string())) {
                return Err(bad("a second trajectory of that name for that scenario"));
            }
            names.push((scenario.to_string(), name.to_string()));
            let path = std::path::Path::new(file);
            Ok(External {
                scenario: scenario.to_string(),
                run: trajectory::read(path, name, &s)?,
                path: path.to_path_buf(),
                judge: judge.clone(),
            })
        })
        .collect()
}

pub fn run(args: &ReportArgs) -> Result<(), CliError> {
    let compared = engines::selected(args.engines.as_deref())?;
    let externals = externals(args)?;
    let dir = report::out_dir(args.out.as_deref());
    let target = report::target::Target::prepare(&dir)?;
    let start = Instant::now();
    let bar = report::progress_bar("runs");
    let power_names: Option<Vec<String>> = args.power.then(|| {
        compared
            .iter()
            .map(|e| e.engine.name().to_string())
            .collect()
    });
    let calibration = report::stored_studies(&args.calibration)?;
    let fits = report::fits::stored_fits(&args.fits)?;
    let settings = report::settings::stored_maps(&args.settings)?;
    let mut results = report::collect(&compared, power_names.as_deref(), &bar)?;
    results.calibration = calibration;
    results.fits = fits;
    results.settings = settings;
    bar.finish_and_clear();
    for e in externals {
        let c = results
            .comparisons
            .iter_mut()
            .find(|c| c.scenario.name == e.scenario)
            .expect("every built-in is in the report");
        let context = compare::comparison::Context::from_comparison(c);
        // Where the engine it is judged like is among the report's, its run
        // at dt is that one.
        let at_dt = c
            .engines
            .iter()
            .find(|o| Some(o.engine.as_str()) == e.judge.like());
        let accuracy = e.judge.accuracy(&e.path, &context, at_dt)?;
        let name = e.run.engine.clone();
        let judged = context.judge_trajectory(
            &name,
            e.run,
            &accuracy,
            &compare::Settings::default(),
            e.judge.policy(),
        )?;
        c.engines.push(judged);
    }
    report::write(target.staging(), &results)?;
    target.commit()?;
    let count = |wanted: &[Verdict]| {
        results
            .comparisons
            .iter()
            .flat_map(|c| &c.engines)
            .filter(|e| wanted.contains(&e.verdict()))
            .count()
    };
    let against = count(&[Verdict::Disagrees, Verdict::RunFailed]);
    let inconclusive = count(&[Verdict::Inconclusive]);
    let not_holding: usize = results
        .claims
        .iter()
        .map(|(_, v)| v.iter().filter(|c| !c.holds).count())
        .sum();
    eprintln!(
        "report written to {} in {:.1} s: {against} engine runs disagree or did not finish, {inconclusive} inconclusive; {not_holding} claim verdicts do not hold (see index.html)",
        dir.join("index.html").display(),
        start.elapsed().as_secs_f64()
    );
    let stages: Vec<String> = results
        .stages
        .iter()
        .map(|(name, time)| format!("{name} {:.1} s", time.as_secs_f64()))
        .collect();
    eprintln!(
        "stages, side by side on {} threads: {}",
        rayon::current_num_threads(),
        stages.join(", ")
    );
    if args.strict && against > 0 {
        return Err(CliError::GateFailed(format!(
            "{against} engine runs disagree or did not finish"
        )));
    }
    if args.strict && inconclusive > 0 {
        return Err(CliError::Inconclusive(format!(
            "{inconclusive} engine runs could not be judged: no check that could fail was made"
        )));
    }
    Ok(())
}
