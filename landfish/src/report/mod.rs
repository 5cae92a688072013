//! `landfish report`: every built-in scenario on every engine, the paper's
//! claims on every engine, convergence and speed–accuracy studies, written
//! as a self-contained `index.html` with SVG plots, `metrics.json`, and the
//! CSV of every comparison run.
//!
//! Stages: [`collect`] runs everything (in parallel, with a progress bar),
//! [`write()`] lays the results out on disk; `plots` draws, `html` composes.

mod animation;
pub mod fits;
mod html;
mod markup;
mod plots;
pub mod settings;
pub mod sweeps;
pub mod target;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use compare::claims::{self, Verdict};
use compare::comparison::Context;
use compare::convergence::{self, Study};
use compare::mutant::Param;
use compare::power::Power;
use compare::{comparison, Comparison, EngineUnderTest};
use indicatif::{ProgressBar, ProgressStyle};
use models::{Engine, Scenario, Trajectory};
use rayon::prelude::*;
use serde_json::json;

use crate::engine_name::file_stem;
use crate::error::CliError;
use crate::output::write_atomic;
use crate::{csv, json};

/// The scenarios whose convergence the report studies: one of each regime
/// (locked head, open-loop gait, closed loop).
pub const CONVERGENCE_SCENARIOS: [&str; 3] = ["locked", "sine", "heading-k5"];

/// Everything a report shows.
pub struct Results {
    pub comparisons: Vec<Comparison>,
    /// Per engine, the verdict on every claim.
    pub claims: Vec<(String, Vec<Verdict>)>,
    /// Per convergence scenario, one study per engine.
    pub studies: Vec<(String, Vec<Study>)>,
    /// Per built-in and engine, the detection power; empty unless asked for.
    pub power: Vec<Power>,
    /// The gait map and the two-step design map, on small grids.
    pub sweeps: Vec<sweeps::SweepResult>,
    /// What produced the report, taken when its runs began.
    pub provenance: crate::provenance::Provenance,
    /// The stored calibration study, where there is one ([`stored_studies`]).
    pub calibration: Vec<StoredStudy>,
    /// The stored fits, where there are ([`fits::stored_fits`]).
    pub fits: Vec<fits::StoredFit>,
    /// The stored settings maps, where there are any
    /// ([`settings::stored_maps`]).
    pub settings: Vec<settings::StoredMap>,
    /// How long each stage took, in the order run; stages run side by side,
    /// so the times overlap.
    pub stages: Vec<(&'static str, Duration)>,
}

/// `f`'s result and how long it took.
fn timed<T>(f: impl FnOnce() -> T) -> (T, Duration) {
    let start = Instant::now();
    let out = f();
    (out, start.elapsed())
}

/// One seed set's stored calibration study: its table and what made it.
pub struct StoredStudy {
    pub set: String,
    pub table: String,
    pub provenance: String,
}

/// The calibration studies `landfish calibrate` left in `dir`'s
/// `calibration/` and `validation/` (as `cargo xtask calibrate` lays them
/// out), read, not run: the report's time does not grow with them. A
/// study that cannot be read is an error naming its file.
pub fn stored_studies(dir: &Path) -> Result<Vec<StoredStudy>, CliError> {
    let mut out = Vec::new();
    for set in ["calibration", "validation"] {
        let table = dir.join(set).join("calibration.md");
        let summary = dir.join(set).join("calibration.json");
        if !table.exists() {
            continue;
        }
        let read = |p: &Path| {
            std::fs::read_to_string(p)
                .map_err(|e| CliError::Run(format!("cannot read {}: {e}", p.display())))
        };
        let value: serde_json::Value = serde_json::from_str(&read(&summary)?).map_err(|e| {
            CliError::Input(format!(
                "{}: not a calibration summary: {e}",
                summary.display()
            ))
        })?;
        out.push(StoredStudy {
            set: set.to_string(),
            table: read(&table)?,
            provenance: provenance_line(&value["provenance"]),
        });
    }
    Ok(out)
}

/// A stored provenance record (`provenance.json`, a calibration summary's)
/// in one line.
pub fn provenance_line(p: &serde_json::Value) -> String {
    format!(
        "landfish {} (commit {}{}), run {} on {} ({} threads)",
        p["landfish"].as_str().unwrap_or("?"),
        p["git_commit"].as_str().unwrap_or("unknown"),
        if p["git_dirty"] == "true" {
            ", with uncommitted changes"
        } else {
            ""
        },
        p["time"].as_str().unwrap_or("?"),
        p["cpu"].as_str().unwrap_or("?"),
        p["threads"]
    )
}

/// Runs everything the report needs: `compared` are the engines measured
/// against the reference; the claims are judged on the reference too.
/// With `power`, also the detection power of the engines of those names
/// on every built-in.
pub fn collect(
    compared: &[EngineUnderTest],
    power: Option<&[String]>,
    progress: &ProgressBar,
) -> Result<Results, CliError> {
    let provenance = crate::provenance::Provenance::now();
    let scenarios: Vec<Scenario> = models::builtin_names()
        .into_iter()
        .map(|n| models::builtin(n).expect("listed built-ins exist"))
        .collect();
    let reference = compare::reference::engine();
    let mut judged: Vec<&dyn Engine> = vec![&reference];
    judged.extend(compared.iter().map(|e| e.engine.as_ref()));
    let total = scenarios.len() * (compared.len() + 2)
        + judged.len() * claims::claim_runs().len()
        + CONVERGENCE_SCENARIOS.len() * compared.len() * (convergence::DEFAULT_DTS.len() + 1)
        + power.map_or(0, |names| scenarios.len() * names.len() * Param::ALL.len())
        + sweeps::cell_count();
    progress.set_length(total as u64);
    let sweep_engines = crate::sweep::SweepEngines {
        reference: &reference,
        others: compared.iter().map(|e| e.engine.as_ref()).collect(),
        map: &[],
    };
    // A claim made on a built-in's own scenario is judged on that
    // scenario's comparison runs, and a convergence study takes the
    // comparisons' runs at dt, dt/2 and dt/4: those follow the comparisons
    // (and the other claim runs), beside the sweeps and power.
    let (shared_claims, own_claims): (Vec<_>, Vec<_>) = claims::claim_runs()
        .into_iter()
        .partition(|(_, s)| scenarios.contains(s));
    let power_asked = power.is_some();
    let runs_then_judged = || -> Result<_, CliError> {
        let ((comparisons, compared_time), (own_runs, own_time)) = rayon::join(
            || timed(|| run_comparisons(&scenarios, compared, progress)),
            || timed(|| run_claims(&judged, &own_claims, progress)),
        );
        let comparisons = comparisons?;
        let ((claims, judged_time), (studies, studies_time)) = rayon::join(
            || timed(|| judge_claims(&judged, own_runs, &shared_claims, &comparisons, progress)),
            || timed(|| run_studies(compared, &comparisons, progress)),
        );
        let stages = vec![
            ("comparisons", compared_time),
            ("claims", own_time + judged_time),
            ("convergence studies", studies_time),
        ];
        Ok((comparisons, claims, studies?, stages))
    };
    let ((judged_runs, (sweeps, sweeps_time)), (power, power_time)) = rayon::join(
        || {
            rayon::join(runs_then_judged, || {
                timed(|| sweeps::run(&sweep_engines, &|| progress.inc(1)))
            })
        },
        || {
            timed(|| match power {
                Some(names) => run_power(&scenarios, names, progress),
                None => Ok(Vec::new()),
            })
        },
    );
    let (comparisons, claims, studies, mut stages) = judged_runs?;
    stages.push(("sweeps", sweeps_time));
    if power_asked {
        stages.push(("power", power_time));
    }
    Ok(Results {
        comparisons,
        claims,
        studies,
        power: power?,
        sweeps: sweeps?,
        provenance,
        calibration: Vec::new(),
        fits: Vec::new(),
        settings: Vec::new(),
        stages,
    })
}

/// The detection power of every named engine on every scenario.
fn run_power(
    scenarios: &[Scenario],
    names: &[String],
    progress: &ProgressBar,
) -> Result<Vec<Power>, CliError> {
    let per_scenario = scenarios
        .par_iter()
        .map(|s| {
            let context = Context::new(s, compare::Storage::Auto)?;
            names
                .par_iter()
                .map(|name| {
                    let chosen = crate::engines::by_name("--engines", name)?;
                    let accuracy = match chosen.entry.role {
                        crate::engines::Role::Compared(a) => a,
                        crate::engines::Role::Reference => {
                            return Err(CliError::Input(format!(
                                "--engines: `{name}` is the reference"
                            )))
                        }
                    };
                    let build = || {
                        crate::engines::by_name("--engines", name)
                            .expect("the name was accepted above")
                            .engine
                    };
                    Ok(compare::power::power(
                        &context,
                        &build,
                        &accuracy,
                        &compare::Settings::default(),
                        &|| progress.inc(1),
                    )?)
                })
                .collect::<Result<Vec<_>, CliError>>()
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    Ok(per_scenario.into_iter().flatten().collect())
}

fn run_comparisons(
    scenarios: &[Scenario],
    engines: &[EngineUnderTest],
    progress: &ProgressBar,
) -> Result<Vec<Comparison>, CliError> {
    scenarios
        .par_iter()
        .map(|s| {
            // In memory: the report plots the runs and writes them out.
            let settings = compare::Settings {
                storage: compare::Storage::Memory,
                ..compare::Settings::default()
            };
            let c = comparison::run(s, engines, &settings);
            progress.inc((engines.len() + 2) as u64);
            Ok(c?)
        })
        .collect()
}

/// One engine's claim runs, by the claim's key.
type ClaimRuns = BTreeMap<String, (Scenario, Trajectory)>;

/// The claim runs of `scenarios` on every engine (a run that fails is
/// left out: the claims it serves do not hold).
fn run_claims(
    engines: &[&dyn Engine],
    scenarios: &[(&'static str, Scenario)],
    progress: &ProgressBar,
) -> Vec<ClaimRuns> {
    engines
        .par_iter()
        .map(|engine| {
            scenarios
                .par_iter()
                .filter_map(|(key, scenario)| {
                    let run = models::run(*engine, scenario);
                    progress.inc(1);
                    run.ok().map(|t| (key.to_string(), (scenario.clone(), t)))
                })
                .collect()
        })
        .collect()
}

/// Every engine's verdicts on the claims: its runs of `own` (in the order of
/// `engines`) with, for each claim of `shared`, the run of that built-in's
/// comparison (made again where the comparison has none).
fn judge_claims(
    engines: &[&dyn Engine],
    own: Vec<ClaimRuns>,
    shared: &[(&'static str, Scenario)],
    comparisons: &[Comparison],
    progress: &ProgressBar,
) -> Vec<(String, Vec<Verdict>)> {
    let reference = compare::reference::name();
    engines
        .par_iter()
        .zip(own)
        .map(|(engine, mut runs)| {
            for (key, scenario) in shared {
                let compared = comparisons.iter().find(|c| c.scenario == *scenario);
                let kept = compared.and_then(|c| {
                    if engine.name() == reference {
                        Some(reference_of(c).clone())
                    } else {
                        c.engines
                            .iter()
                            .find(|e| e.engine == engine.name())
                            .and_then(|e| e.trajectory.clone())
                    }
                });
                let run = kept.or_else(|| models::run(*engine, scenario).ok());
                progress.inc(1);
                if let Some(t) = run {
                    runs.insert(key.to_string(), (scenario.clone(), t));
                }
            }
            (engine.name().to_string(), claims::judge(&runs))
        })
        .collect()
}

/// The convergence studies, each taking its engine's runs at dt, dt/2 and
/// dt/4 from that scenario's comparison.
fn run_studies(
    engines: &[EngineUnderTest],
    comparisons: &[Comparison],
    progress: &ProgressBar,
) -> Result<Vec<(String, Vec<Study>)>, CliError> {
    CONVERGENCE_SCENARIOS
        .par_iter()
        .map(|name| {
            let scenario = models::builtin(name).expect("convergence scenarios are built-ins");
            let compared = comparisons.iter().find(|c| c.scenario == scenario);
            let studies = engines
                .par_iter()
                .map(|e| {
                    let known = compared.map_or_else(Vec::new, |c| known_runs(c, e));
                    let s = convergence::study_reusing(
                        e.engine.as_ref(),
                        &scenario,
                        &convergence::DEFAULT_DTS,
                        &known,
                    );
                    progress.inc((convergence::DEFAULT_DTS.len() + 1) as u64);
                    Ok(s?)
                })
                .collect::<Result<Vec<_>, CliError>>()?;
            Ok((name.to_string(), studies))
        })
        .collect()
}

/// A comparison's runs of one engine, at dt and finer, as a study takes them.
fn known_runs<'a>(c: &'a Comparison, e: &EngineUnderTest) -> Vec<convergence::Known<'a>> {
    let Some(outcome) = c.engines.iter().find(|o| o.engine == e.engine.name()) else {
        return Vec::new();
    };
    let base = outcome.trajectory.as_ref().zip(outcome.metrics.as_ref());
    base.map(|(t, m)| convergence::Known {
        scenario: &c.scenario,
        trajectory: t,
        wall_time: std::time::Duration::from_secs_f64(m.wall_time),
    })
    .into_iter()
    .chain(outcome.finer.iter().map(|f| convergence::Known {
        scenario: &f.scenario,
        trajectory: &f.trajectory,
        wall_time: f.wall_time,
    }))
    .collect()
}

/// The reference run of a report's comparison, which keeps its runs in
/// memory ([`compare::Storage::Memory`]).
pub(super) fn reference_of(c: &compare::Comparison) -> &models::Trajectory {
    c.reference
        .trajectory()
        .expect("the report's comparisons keep their runs in memory")
}

/// Writes the report into `dir`, a staging directory of [`target::Target`].
pub fn write(dir: &Path, results: &Results) -> Result<(), CliError> {
    for c in &results.comparisons {
        let runs_dir = dir.join("runs").join(&c.scenario.name);
        create_dir(&runs_dir)?;
        write_atomic(
            &runs_dir.join(format!("{}.csv", compare::reference::name())),
            csv::to_csv(reference_of(c)).as_bytes(),
        )?;
        for e in &c.engines {
            if let Some(t) = &e.trajectory {
                write_atomic(
                    &runs_dir.join(format!("{}.csv", file_stem(&e.engine))),
                    csv::to_csv(t).as_bytes(),
                )?;
            }
        }
    }
    for result in &results.sweeps {
        let sweep_dir = dir.join("sweeps").join(&result.sweep.name);
        create_dir(&sweep_dir)?;
        crate::sweep::write(&sweep_dir, &result.header, &result.rows)?;
    }
    let mut figures = html::figures(results)?;
    figures.extend(sweeps::figures(&results.sweeps)?);
    figures.extend(settings::figures(&results.settings)?);
    let plots_dir = dir.join("plots");
    create_dir(&plots_dir)?;
    // Sweep figures are named after engines, whose names may carry
    // brackets and operators.
    for (name, svg) in &figures {
        write_atomic(
            &plots_dir.join(format!("{}.svg", file_stem(name))),
            svg.as_bytes(),
        )?;
    }
    write_atomic(&dir.join("metrics.json"), metrics_json(results).as_bytes())?;
    write_atomic(
        &dir.join("index.html"),
        html::page(results, &figures).as_bytes(),
    )?;
    Ok(())
}

fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Input(format!("{}: cannot create directory: {e}", dir.display())))
}

/// `{"scenarios": [{"name", "engines": {"<engine>": {...}}}], "claims": …, "convergence": …}`.
pub fn metrics_json(results: &Results) -> String {
    let scenarios: Vec<_> = results
        .comparisons
        .iter()
        .map(json::scenario_value)
        .collect();
    let claims: BTreeMap<_, _> = results
        .claims
        .iter()
        .map(|(e, v)| (e.clone(), v.clone()))
        .collect();
    let convergence: BTreeMap<_, _> = results
        .studies
        .iter()
        .map(|(s, v)| (s.clone(), v.clone()))
        .collect();
    let mut value = json!({
        "schema_version": crate::provenance::SCHEMA_VERSION,
        "provenance": results.provenance.value(),
        "reference": compare::reference::name(),
        "scenarios": scenarios,
        "claims": claims,
        "convergence": convergence,
    });
    if !results.power.is_empty() {
        value["power"] = serde_json::to_value(&results.power).expect("power serializes");
    }
    serde_json::to_string_pretty(&value).expect("JSON values serialize")
}

/// The report's directory: `--out`, or `target/landfish-report/` in the
/// current directory.
pub fn out_dir(out: Option<&Path>) -> PathBuf {
    out.map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("target").join("landfish-report"))
}

/// A progress bar on stderr counting `unit`s (hidden when stderr is not a
/// terminal).
pub fn progress_bar(unit: &str) -> ProgressBar {
    let bar = ProgressBar::new(0);
    let template = format!(
        "{{spinner}} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} {unit} (eta {{eta}})"
    );
    bar.set_style(ProgressStyle::with_template(&template).expect("the template is valid"));
    bar
}
