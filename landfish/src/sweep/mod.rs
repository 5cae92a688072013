//! `landfish sweep`: a grid of scenarios on several engines, in parallel,
//! each cell's runs summed up by [`compare::figures`] and measured against
//! the reference's run of the same cell.
//!
//! - [`cells`]: the rows and the files `cells.csv` / `cells.json`;
//! - [`dir`]: the output directory, its marker, lock and journal;
//! - this module: which cells a shard runs, running a cell, and the whole
//!   sweep with its progress bar; merging shards.
//!
//! A cell's runs are independent of every other cell's and of the thread
//! that runs them, and the rows are sorted by cell before they are
//! written, so the files are the same bytes whatever the thread count.

pub mod cells;
pub mod dir;
pub mod settings;

use std::path::Path;
use std::sync::Mutex;

use compare::comparison::EngineUnderTest;
use compare::figures::{FigureErrors, RunFigures};
use models::{Cell, Engine, EngineError, Sample, Sweep, Trajectory};
use rayon::prelude::*;

use crate::error::CliError;
use cells::{Header, Row, Status};
use dir::{Manifest, SweepDir};

/// `--shard I/N`: the cells whose index ≡ I (mod N).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` with 0 ≤ I < N.
    pub fn parse(text: &str) -> Result<Shard, CliError> {
        let bad = || {
            CliError::Input(format!(
                "--shard: `{text}` is not I/N with 0 ≤ I < N (I counts from 0)"
            ))
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    pub fn runs(&self, cell: usize) -> bool {
        cell % self.count == self.index
    }
}

/// The engines a sweep runs, the reference first: what each row's errors
/// are measured against.
pub struct SweepEngines<'a> {
    pub reference: &'a dyn Engine,
    pub others: Vec<&'a dyn Engine>,
    /// A settings map's engines, in the order of the spec's `engines`, each
    /// with the accuracy it is judged by, read before anything runs (each
    /// cell builds its own again, to time it alone); empty for other sweeps.
    pub map: &'a [EngineUnderTest],
}

impl SweepEngines<'_> {
    /// The reference and the others; a settings map's engines.
    pub fn names(&self) -> Vec<String> {
        if !self.map.is_empty() {
            return self
                .map
                .iter()
                .map(|e| e.engine.name().to_string())
                .collect();
        }
        std::iter::once(&self.reference)
            .chain(&self.others)
            .map(|e| e.name().to_string())
            .collect()
    }
}

/// The header of `sweep`'s files run on `engines`.
pub fn header(sweep: &Sweep, engines: &SweepEngines) -> Header {
    Header {
        schema_version: crate::provenance::SCHEMA_VERSION,
        sweep: sweep.name.clone(),
        identity: sweep.identity(),
        axes: sweep.axes.iter().map(|a| a.key.clone()).collect(),
        engines: engines.names(),
        cells: sweep.cells.len(),
        periodic: sweep
            .cells
            .iter()
            .any(|c| compare::figures::is_periodic(&c.scenario.control)),
        closed_loop: sweep
            .cells
            .iter()
            .any(|c| c.scenario.control.is_closed_loop()),
        settings_map: !sweep.engines.is_empty(),
    }
}

/// Runs the cells of `shard` (all without one) that `dir`'s journal does
/// not hold yet, on `threads` threads, ticking `progress`; writes
/// `cells.csv` and `cells.json` when all are done.
pub fn run(
    sweep: &Sweep,
    engines: &SweepEngines,
    out: &Path,
    shard: Option<Shard>,
    resume: bool,
    threads: usize,
    progress: &indicatif::ProgressBar,
) -> Result<(), CliError> {
    let provenance = crate::provenance::Provenance::now().value();
    let header = header(sweep, engines);
    let manifest = Manifest {
        program: format!("landfish {}", env!("CARGO_PKG_VERSION")),
        identity: header.identity.clone(),
        engines: header.engines.clone(),
        shard: shard.map(|s| (s.index, s.count)),
    };
    let (dir, done) = SweepDir::open(out, &manifest, resume)?;
    // This run's record goes in before any cell runs, beside those of the
    // runs a resumed sweep continues, so that a killed run keeps its own.
    let mut runs = provenance_runs(dir.path());
    runs.push(provenance);
    write_provenance(dir.path(), runs)?;
    let finished: std::collections::BTreeSet<usize> = done
        .iter()
        .filter_map(|rows| rows.first())
        .map(|r| r.cell)
        .collect();
    let pending: Vec<&Cell> = sweep
        .cells
        .iter()
        .filter(|c| shard.is_none_or(|s| s.runs(c.index)))
        .filter(|c| !finished.contains(&c.index))
        .collect();
    progress.set_length(pending.len() as u64);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Run(format!("cannot start {threads} threads: {e}")))?;
    let dir = Mutex::new(dir);
    let fresh = pool.install(|| {
        run_cells(sweep, &pending, engines, &|rows| {
            dir.lock().unwrap_or_else(|e| e.into_inner()).record(rows)?;
            progress.inc(1);
            Ok(())
        })
    })?;
    let dir = dir.into_inner().unwrap_or_else(|e| e.into_inner());
    let mut rows: Vec<Row> = done.into_iter().chain(fresh).flatten().collect();
    rows.sort_by_key(|r| r.cell);
    write(dir.path(), &header, &rows)
}

/// The records in a sweep directory's `provenance.json` (none if it has
/// none, as a directory written by an earlier version).
fn provenance_runs(dir: &Path) -> Vec<serde_json::Value> {
    std::fs::read(dir.join(PROVENANCE))
        .ok()
        .and_then(|bytes| serde_json::from_slice::<serde_json::Value>(&bytes).ok())
        .and_then(|v| v["runs"].as_array().cloned())
        .unwrap_or_default()
}

/// `provenance.json`: what ran the sweep, one record a run (a resumed
/// shard has one for each run that worked on it), beside `cells.*` and
/// outside their byte-identity.
fn write_provenance(dir: &Path, runs: Vec<serde_json::Value>) -> Result<(), CliError> {
    let value = serde_json::json!({
        "schema_version": crate::provenance::SCHEMA_VERSION,
        "runs": runs,
    });
    crate::output::write_atomic(&dir.join(PROVENANCE), crate::json::pretty(value).as_bytes())
}

/// The provenance file of a sweep directory.
const PROVENANCE: &str = "provenance.json";

/// Runs `cells` in parallel (on the current rayon pool), handing each
/// cell's rows to `done` as it finishes; the rows in the order of `cells`.
pub fn run_cells(
    sweep: &Sweep,
    cells: &[&Cell],
    engines: &SweepEngines,
    done: &(dyn Fn(&[Row]) -> Result<(), CliError> + Sync),
) -> Result<Vec<Vec<Row>>, CliError> {
    let contexts = settings::Contexts::default();
    cells
        .par_iter()
        .map(|cell| {
            let rows = match &cell.engine {
                Some(name) => {
                    let at = sweep
                        .engines
                        .iter()
                        .position(|e| e == name)
                        .expect("a cell's engine is one of the spec's");
                    vec![settings::run_cell(
                        cell,
                        &format!("engines[{at}]"),
                        name,
                        json_coordinates(cell),
                        &contexts,
                    )]
                }
                None => run_cell(sweep, cell, engines),
            };
            done(&rows)?;
            Ok(rows)
        })
        .collect()
}

/// Writes the two files atomically.
pub fn write(dir: &Path, header: &Header, rows: &[Row]) -> Result<(), CliError> {
    crate::output::write_atomic(&dir.join("cells.csv"), &cells::to_csv(header, rows))?;
    crate::output::write_atomic(&dir.join("cells.json"), &cells::to_json(header, rows))
}

/// Why a cell's run stopped early.
enum Stop {
    Engine(EngineError),
    Alpha { t: f64, alpha: f64, limit: f64 },
}

impl From<EngineError> for Stop {
    fn from(e: EngineError) -> Self {
        Stop::Engine(e)
    }
}

/// One engine's run of a cell, stopped where |α| passes `max_alpha`: a
/// cost bound as much as a verdict, since the adaptive reference slows
/// down as the hinge winds up.
fn bounded_run(
    engine: &dyn Engine,
    cell: &Cell,
    max_alpha: f64,
) -> (Trajectory, Option<(Status, String)>) {
    let mut samples: Vec<Sample> = Vec::with_capacity(cell.scenario.sample_count());
    let result = models::run_each(engine, &cell.scenario, |s: &Sample| {
        samples.push(*s);
        if s.state.alpha.abs() > max_alpha {
            return Err(Stop::Alpha {
                t: s.state.t,
                alpha: s.state.alpha,
                limit: max_alpha,
            });
        }
        Ok(())
    });
    let (stop, switches) = match result {
        Ok(switches) => (None, switches),
        Err(Stop::Alpha { t, alpha, limit }) => (
            Some((
                Status::Diverged,
                format!(
                    "|alpha| passed max_alpha = {limit} rad/s at t = {t} s (alpha = {alpha:.4})"
                ),
            )),
            Vec::new(),
        ),
        Err(Stop::Engine(e @ EngineError::Diverged { .. })) => {
            (Some((Status::Diverged, e.to_string())), Vec::new())
        }
        Err(Stop::Engine(e @ EngineError::Failed { .. })) => {
            (Some((Status::Failed, e.to_string())), Vec::new())
        }
    };
    let trajectory = Trajectory {
        engine: engine.name().to_string(),
        scenario: cell.scenario.name.clone(),
        samples,
        switches,
    };
    (trajectory, stop)
}

/// A cell's coordinates as JSON.
fn json_coordinates(cell: &Cell) -> Vec<serde_json::Value> {
    cell.coordinates
        .iter()
        .map(|v| serde_json::to_value(v).expect("a TOML value is JSON"))
        .collect()
}

/// Every engine's row for `cell`, the reference's first.
pub fn run_cell(sweep: &Sweep, cell: &Cell, engines: &SweepEngines) -> Vec<Row> {
    let coordinates = json_coordinates(cell);
    let row = |engine: &dyn Engine| {
        let (trajectory, stop) = bounded_run(engine, cell, sweep.max_alpha);
        let duration = trajectory.samples.last().map_or(0.0, |s| s.state.t);
        let (status, detail) = stop.unwrap_or((Status::Ok, String::new()));
        let figures = (status == Status::Ok).then(|| RunFigures::of(&trajectory, &cell.scenario));
        let row = Row {
            cell: cell.index,
            engine: engine.name().to_string(),
            status,
            detail,
            coordinates: coordinates.clone(),
            duration,
            figures,
            errors: None,
            settings: None,
        };
        (row, trajectory)
    };
    let (reference, reference_run) = row(engines.reference);
    let mut rows = vec![reference.clone()];
    for engine in &engines.others {
        let (mut r, run) = row(*engine);
        if let (Some(a), Some(b)) = (&r.figures, &reference.figures) {
            r.errors = Some(FigureErrors::between((a, &run), (b, &reference_run)));
        }
        rows.push(r);
    }
    rows
}

/// Joins finished shards into the files one unsharded sweep writes.
pub fn merge(shards: &[std::path::PathBuf], out: &Path) -> Result<(), CliError> {
    let mut parts: Vec<(Manifest, Header, Vec<Row>, &Path)> = Vec::new();
    for dir in shards {
        let (manifest, bytes) = dir::read_finished(dir)?;
        let (header, rows) = cells::from_json(&bytes)
            .map_err(|e| CliError::Input(format!("{}: cells.json: {e}", dir.display())))?;
        parts.push((manifest, header, rows, dir));
    }
    let Some((first, first_header, _, first_dir)) = parts.first() else {
        return Err(CliError::Input(
            "sweep merge: give the shard directories".into(),
        ));
    };
    let Some((_, count)) = first.shard else {
        return Err(CliError::Input(format!(
            "{}: not a shard (the sweep there ran whole)",
            first_dir.display()
        )));
    };
    let mut seen = vec![None::<&Path>; count];
    for (m, h, _, dir) in &parts {
        if m.identity != first.identity || m.engines != first.engines || h != first_header {
            return Err(CliError::Input(format!(
                "{} and {} are shards of different sweeps (spec {} vs {}, engines {} vs {})",
                first_dir.display(),
                dir.display(),
                first.identity,
                m.identity,
                first.engines.join(","),
                m.engines.join(",")
            )));
        }
        let (i, n) = m.shard.ok_or_else(|| {
            CliError::Input(format!(
                "{}: not a shard (the sweep there ran whole)",
                dir.display()
            ))
        })?;
        if n != count {
            return Err(CliError::Input(format!(
                "{} is shard {i}/{n}, {} one of {count}",
                dir.display(),
                first_dir.display()
            )));
        }
        if i >= count {
            return Err(CliError::Input(format!(
                "{}: shard {i}/{n} is not a shard of {count}",
                dir.display()
            )));
        }
        if let Some(other) = seen[i] {
            return Err(CliError::Input(format!(
                "shard {i}/{count} given twice: {} and {}",
                other.display(),
                dir.display()
            )));
        }
        seen[i] = Some(dir);
    }
    if seen.iter().any(Option::is_none) {
        let missing: Vec<String> = seen
            .iter()
            .enumerate()
            .filter(|(_, s)| s.is_none())
            .map(|(i, _)| format!("{i}/{count}"))
            .collect();
        return Err(CliError::Input(format!(
            "missing shards of {count}: {}",
            missing.join(", ")
        )));
    }
    let header = first_header.clone();
    // Each shard's record, in shard order; a shard without one (written by
    // an earlier version) contributes none.
    let mut ordered: Vec<(usize, &Path)> = parts
        .iter()
        .filter_map(|(m, _, _, dir)| m.shard.map(|(i, _)| (i, *dir)))
        .collect();
    ordered.sort_by_key(|(i, _)| *i);
    let provenance: Vec<serde_json::Value> = ordered
        .iter()
        .flat_map(|(_, dir)| provenance_runs(dir))
        .collect();
    let manifest = Manifest {
        program: first.program.clone(),
        identity: first.identity.clone(),
        engines: first.engines.clone(),
        shard: None,
    };
    let mut rows: Vec<Row> = parts.into_iter().flat_map(|p| p.2).collect();
    rows.sort_by_key(|r| r.cell);
    let cells: std::collections::BTreeSet<usize> = rows.iter().map(|r| r.cell).collect();
    if cells.len() != header.cells || rows.len() != header.cells * header.rows_per_cell() {
        return Err(CliError::Input(format!(
            "the shards hold {} of the sweep's {} cells ({} rows, {} a cell): a shard is incomplete",
            cells.len(),
            header.cells,
            rows.len(),
            header.rows_per_cell()
        )));
    }
    // The merged directory is a whole sweep like any other: its journal
    // holds every cell, so that `--resume` there has nothing left to run.
    let (mut out_dir, _) = SweepDir::open(out, &manifest, false)?;
    for rows_of_cell in rows.chunk_by(|a, b| a.cell == b.cell) {
        out_dir.record(rows_of_cell)?;
    }
    write(out_dir.path(), &header, &rows)?;
    write_provenance(out_dir.path(), provenance)
}
