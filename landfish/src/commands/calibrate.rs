//! `landfish calibrate`: the calibration study ([`compare::calibration`])
//! on seeds of one set of the paper's random family
//! ([`models::family`]), sharded and resumable: each shard appends one JSON
//! line per finished scenario to `records-I-of-N.jsonl` in the output
//! directory and skips the seeds already there; the summary pools every
//! shard's records found in the directory, and is written as
//! `calibration.json` and `calibration.md` beside them.

use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use clap::{Args, ValueEnum};
use compare::calibration::{self, Plan, Record, Subject, Summary};
use models::family::SeedSet;
use rayon::prelude::*;

use crate::commands::compare::RefinementArg;
use crate::engines::{self, Role};
use crate::error::CliError;
use crate::sweep::Shard;

/// The engines the study judges by default: every physics engine.
const DEFAULT_ENGINES: &str = "rapier,rapier-impulse,mujoco";

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SetArg {
    /// Seeds 0, 1, …: where a constant may be measured.
    Calibration,
    /// Seeds from 1 000 000 on: never used to choose a number.
    Validation,
}

impl SetArg {
    pub fn set(self) -> SeedSet {
        match self {
            SetArg::Calibration => SeedSet::Calibration,
            SetArg::Validation => SeedSet::Validation,
        }
    }
}

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// The seed set.
    #[arg(long, value_enum)]
    pub set: SetArg,
    /// How many scenarios: the set's first COUNT seeds (their control kinds
    /// in turn: locked with c1 > 0 and c1 < 0, sine, heading, two-step with
    /// a fixed and with a settled switch).
    #[arg(long, default_value_t = 360)]
    pub count: u64,
    /// Leave out the set's first SKIP seeds, so that COUNT seeds after them
    /// run: a study extended with seeds no earlier run has seen.
    #[arg(long, default_value_t = 0)]
    pub skip: u64,
    /// Comma-separated engines (default: rapier, rapier-impulse, mujoco).
    #[arg(long)]
    pub engines: Option<String>,
    /// Judge the engines at their defaults only, without mutants.
    #[arg(long)]
    pub no_mutants: bool,
    /// The steps every comparison refines with, as `compare --refinement`;
    /// one per directory.
    #[arg(long, value_enum, default_value_t = RefinementArg::Windows)]
    pub refinement: RefinementArg,
    /// Run only the seeds whose index ≡ I (mod N), for a cluster's array
    /// job; the summary pools whatever shards the directory holds.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Directory of the records and summary (default:
    /// target/landfish-calibration).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Summarise the records already in the directory; run nothing.
    #[arg(long)]
    pub summarize: bool,
    /// Exit 3 when any engine raised a false alarm.
    #[arg(long)]
    pub strict: bool,
    /// Print the summary as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &CalibrateArgs) -> Result<(), CliError> {
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("target/landfish-calibration"));
    if args.count == 0 {
        return Err(CliError::Input("--count: must be at least 1".to_string()));
    }
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    if !args.summarize {
        let names = engines::split(
            "--engines",
            args.engines.as_deref().unwrap_or(DEFAULT_ENGINES),
        )?;
        // Every name checked (and the reference refused) before any work;
        // each kept in its canonical spelling.
        let (names, accuracies): (Vec<String>, Vec<models::Accuracy>) = names
            .iter()
            .map(|n| {
                let chosen = engines::by_name("--engines", n)?;
                match chosen.entry.role {
                    Role::Compared(a) => Ok((chosen.engine.name().to_string(), a)),
                    Role::Reference => Err(CliError::Input(format!(
                        "--engines: `{n}` is the reference, which is not judged"
                    ))),
                }
            })
            .collect::<Result<Vec<_>, CliError>>()?
            .into_iter()
            .unzip();
        fs::create_dir_all(&dir)
            .map_err(|e| CliError::Run(format!("--out: cannot create {}: {e}", dir.display())))?;
        let steps = args.refinement.steps();
        if let Some(other) = all_records(&dir)?.iter().find(|r| r.steps != steps) {
            return Err(CliError::Input(format!(
                "--refinement: {} holds records refined with {:?} steps (seed {}), not {steps:?}; keep one --refinement per directory",
                dir.display(),
                other.steps,
                other.seed
            )));
        }
        let shard = shard.unwrap_or(Shard { index: 0, count: 1 });
        let journal = dir.join(format!("records-{}-of-{}.jsonl", shard.index, shard.count));
        let done: Vec<u64> = read_records(&journal)?.iter().map(|r| r.seed).collect();
        let set = args.set.set();
        let pending: Vec<u64> = (args.skip..args.skip.saturating_add(args.count))
            .filter(|i| shard.runs(*i as usize))
            .map(|i| set.seed(i))
            .filter(|s| !done.contains(s))
            .collect();
        let builds: Vec<Box<dyn Fn() -> Box<dyn models::Engine> + Sync>> = names
            .iter()
            .map(|n| {
                let n = n.clone();
                Box::new(move || {
                    engines::by_name("--engines", &n)
                        .expect("the name was accepted above")
                        .engine
                }) as Box<dyn Fn() -> Box<dyn models::Engine> + Sync>
            })
            .collect();
        let subjects: Vec<Subject> = names
            .iter()
            .zip(&builds)
            .zip(&accuracies)
            .map(|((name, build), accuracy)| Subject {
                name: name.clone(),
                build: build.as_ref(),
                accuracy: *accuracy,
            })
            .collect();
        let plan = Plan {
            mutants: !args.no_mutants,
            steps: args.refinement.steps(),
        };
        let bar = crate::report::progress_bar("scenarios");
        bar.set_length(pending.len() as u64);
        let file = Mutex::new(
            OpenOptions::new()
                .create(true)
                .append(true)
                .open(&journal)
                .map_err(|e| CliError::Run(format!("cannot open {}: {e}", journal.display())))?,
        );
        let start = Instant::now();
        pending
            .par_iter()
            .map(|&seed| {
                let record = calibration::study(seed, &subjects, plan)
                    .map_err(|e| CliError::Run(format!("seed {seed}: {e}")))?;
                let line = serde_json::to_string(&record).expect("records serialize") + "\n";
                let mut f = file.lock().expect("the journal's lock is not poisoned");
                f.write_all(line.as_bytes())
                    .and_then(|()| f.flush())
                    .map_err(|e| {
                        CliError::Run(format!("cannot write {}: {e}", journal.display()))
                    })?;
                bar.inc(1);
                Ok(())
            })
            .collect::<Result<Vec<()>, CliError>>()?;
        bar.finish_and_clear();
        eprintln!(
            "calibrate: {} scenarios in {:.1} s ({} were already in {})",
            pending.len(),
            start.elapsed().as_secs_f64(),
            done.len(),
            journal.display()
        );
    }
    let records = all_records(&dir)?;
    if let Some(other) = records.iter().find(|r| r.steps != records[0].steps) {
        return Err(CliError::Input(format!(
            "--out: {} holds records refined with {:?} and with {:?} steps (seed {}); keep one --refinement per directory",
            dir.display(),
            records[0].steps,
            other.steps,
            other.seed
        )));
    }
    if records.is_empty() {
        return Err(CliError::Input(format!(
            "--out: {} holds no calibration records",
            dir.display()
        )));
    }
    let summary = Summary::of(&records);
    let json = crate::json::pretty(crate::json::stamped(serde_json::json!({
        "calibration": summary,
    })));
    let table = text(&summary);
    crate::output::write_atomic(&dir.join("calibration.json"), json.as_bytes())?;
    crate::output::write_atomic(&dir.join("calibration.md"), table.as_bytes())?;
    let out = if args.json { json } else { table };
    crate::output::to_stdout(out.as_bytes())?;
    if args.strict && summary.false_alarms() > 0 {
        return Err(CliError::GateFailed(format!(
            "calibrate: {} false alarms (a correct engine disagreed where the failed checks fell like a step error at a finer step)",
            summary.false_alarms()
        )));
    }
    Ok(())
}

/// The records of one journal; a missing journal has none. A line that
/// does not parse (a shard killed mid-write) is an error naming it.
fn read_records(path: &Path) -> Result<Vec<Record>, CliError> {
    let text = match fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => {
            return Err(CliError::Run(format!(
                "cannot read {}: {e}",
                path.display()
            )))
        }
    };
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| {
                CliError::Input(format!(
                    "{}:{}: not a calibration record ({e}); remove the line to run that seed again",
                    path.display(),
                    i + 1
                ))
            })
        })
        .collect()
}

/// Every shard's records in `dir`, one per seed, in seed order.
fn all_records(dir: &Path) -> Result<Vec<Record>, CliError> {
    let entries = fs::read_dir(dir)
        .map_err(|e| CliError::Input(format!("--out: cannot read {}: {e}", dir.display())))?;
    let mut records: Vec<Record> = Vec::new();
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("records-") && n.ends_with(".jsonl"))
        })
        .collect();
    paths.sort();
    for p in paths {
        for r in read_records(&p)? {
            if !records.iter().any(|k| k.seed == r.seed) {
                records.push(r);
            }
        }
    }
    records.sort_by_key(|r| r.seed);
    Ok(records)
}

/// The summary as Markdown tables.
pub fn text(s: &Summary) -> String {
    let pct = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.1} %", 100.0 * v));
    let num = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}"));
    let mut out = format!(
        "calibration study: {} scenarios ({}); {} the reference could not integrate\n\n",
        s.scenarios,
        s.per_family
            .iter()
            .map(|(f, n)| format!("{} {n}", f.name()))
            .collect::<Vec<_>>()
            .join(", "),
        s.reference_failures.len()
    );
    out.push_str("| engine | judged | agrees | false alarms | rate (95 % upper) | findings | undecided | inconclusive | run failed | margin q50 / q90 / q99 / max |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for e in &s.engines {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} ({}) | {} | {} | {} | {} | {} / {} / {} / {} |\n",
            e.engine,
            e.scenarios,
            e.agrees,
            e.false_alarms.count,
            pct(e.false_alarms.rate),
            pct(e.false_alarms.upper),
            e.findings,
            e.undecided,
            e.inconclusive,
            e.run_failures,
            num(e.margins[0]),
            num(e.margins[1]),
            num(e.margins[2]),
            num(e.margins[3]),
        ));
    }
    for e in &s.engines {
        for (what, list) in [
            ("false alarms", &e.false_alarm_scenarios),
            ("findings", &e.finding_scenarios),
        ] {
            if list.is_empty() {
                continue;
            }
            let items: Vec<String> = list
                .iter()
                .map(|(scenario, checks)| {
                    if checks.is_empty() {
                        format!("{scenario} (run failed)")
                    } else {
                        let names: Vec<&str> = checks.iter().map(|q| q.name()).collect();
                        format!("{scenario} ({})", names.join(", "))
                    }
                })
                .collect();
            out.push_str(&format!("\n{} {what}: {}\n", e.engine, items.join("; ")));
        }
    }
    for e in s
        .engines
        .iter()
        .filter(|e| !e.judged_at_a_quarter.is_empty())
    {
        let list: Vec<String> = e
            .judged_at_a_quarter
            .iter()
            .map(|(scenario, failure)| format!("{scenario} ({failure})"))
            .collect();
        out.push_str(&format!(
            "\n{} judged at a quarter of the step, its run at dt having failed: {}\n",
            e.engine,
            list.join("; ")
        ));
    }
    let listed = |scenarios: &[String]| {
        if scenarios.is_empty() {
            String::new()
        } else {
            format!(" ({})", scenarios.join(", "))
        }
    };
    for e in &s.engines {
        out.push_str(&format!(
            "\n{}: checks at dt judged again at a quarter of the step on {} of {} scenarios{}, \
             down to a sixteenth on {}{}; on {} of its mutants ({} down to a sixteenth); \
             agreements on a single judged check: {} of {}\n",
            e.engine,
            e.confirmed_at_a_quarter.len(),
            e.scenarios,
            listed(&e.confirmed_at_a_quarter),
            e.confirmed_at_a_sixteenth.len(),
            listed(&e.confirmed_at_a_sixteenth),
            e.mutants_confirmed_at_a_quarter,
            e.mutants_confirmed_at_a_sixteenth,
            e.agree_on_one_check,
            e.agrees,
        ));
    }
    for e in s.engines.iter().filter(|e| !e.by_check.is_empty()) {
        let list: Vec<String> = e
            .by_check
            .iter()
            .map(|(q, alarms, findings)| {
                let alarm = if *alarms == 1 {
                    "false alarm"
                } else {
                    "false alarms"
                };
                let finding = if *findings == 1 {
                    "finding"
                } else {
                    "findings"
                };
                format!("{}: {alarms} {alarm}, {findings} {finding}", q.name())
            })
            .collect();
        out.push_str(&format!("\n{}: {}\n", e.engine, list.join("; ")));
    }
    if !s.detection.is_empty() {
        out.push_str("\n| mutant size | detected (95 % lower) | ");
        let params: Vec<&str> = s.detection[0]
            .per_param
            .iter()
            .map(|(p, _)| p.as_str())
            .collect();
        out.push_str(&params.join(" | "));
        out.push_str(" | insensitive | inconclusive |\n|---|---|");
        out.push_str(&"---|".repeat(params.len() + 2));
        out.push('\n');
        for d in &s.detection {
            out.push_str(&format!(
                "| {} % | {}/{} = {} ({}) | ",
                100.0 * d.size,
                d.pooled.count,
                d.pooled.of,
                pct(d.pooled.rate),
                pct(d.pooled.lower)
            ));
            let cells: Vec<String> = d
                .per_param
                .iter()
                .map(|(_, r)| format!("{}/{}", r.count, r.of))
                .collect();
            out.push_str(&cells.join(" | "));
            out.push_str(&format!(" | {} | {} |\n", d.insensitive, d.inconclusive));
        }
    }
    for (seed, why) in &s.reference_failures {
        out.push_str(&format!("\nseed {seed}: {why}\n"));
    }
    out.push_str(&format!(
        "\nwall time {:.0} s summed over the scenarios' evaluations, {} s per scenario (scenarios run side by side, one per core: the study's elapsed time is about this sum over the cores)\n",
        s.wall_time,
        s.wall_time_per_scenario
            .map_or("-".to_string(), |t| format!("{t:.1}"))
    ));
    out
}
