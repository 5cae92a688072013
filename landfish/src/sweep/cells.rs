//! The rows of a sweep and the two files they are written as,
//! `cells.csv` and `cells.json`: one row per (cell, engine), sorted by cell
//! then engine (the reference first), the same bytes whatever the thread
//! count or sharding. A settings map (a spec with `engines`) has one row
//! per cell, its engine's, with the settings figures instead of the gait
//! and settling ones; its cost is measured, so only it varies between runs.

use compare::figures::{FigureErrors, RunFigures};
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// How a cell's run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Ran to the end.
    Ok,
    /// Stopped as diverged: non-finite, past an engine limit, or |α| past
    /// the sweep's `max_alpha`.
    Diverged,
    /// The engine could not build or step the model.
    Failed,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Diverged => "diverged",
            Status::Failed => "failed",
        }
    }
}

/// creep(dt) / creep(dt/4) at or above which the creep counts as falling
/// with dt: halfway, on a log scale, between no fall (1) and first order
/// (4), so that a floor (a creep set by the time constant, impratio or the
/// cone, not the step) and a first-order creep fall on opposite sides.
pub const CREEP_FALLS: f64 = 2.0;

/// What a settings map records of one engine's run of one scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SettingsFigures {
    /// max |ΔJ_LT|, |ΔJ_RW|, |Δθ| at dt against the reference: the step
    /// error and the model error together (J_LT in kg·m/s, J_RW in
    /// kg·m²/s, θ in rad).
    pub step_error: f64,
    /// The same quantities extrapolated to dt → 0 from dt, dt/2 and dt/4
    /// ([`compare::extrapolation`]); `None` outside the asymptotic range.
    pub model_error: Option<f64>,
    /// How much that extrapolation moves when the steps are halved.
    pub model_error_uncertainty: f64,
    /// The ratio of successive differences (2 for a first-order engine in
    /// its asymptotic range).
    pub refinement_ratio: f64,
    /// The limit of the comparison's model-error check; `None` where the
    /// engine states no model error to check.
    pub model_error_limit: Option<f64>,
    /// Whether that check passed; `None` where it was not judged.
    pub model_error_passed: Option<bool>,
    /// The comparison's verdict on the run.
    pub verdict: compare::verdict::Verdict,
    /// RMS |lateral slip| of the wheel (m/s, [`models::State::lateral_slip`])
    /// over the runs at dt, dt/2 and dt/4: the creep.
    pub creep: [f64; 3],
    /// creep(dt) / creep(dt/4) ≥ [`CREEP_FALLS`].
    pub creep_falls: bool,
    /// The largest |lateral slip| (m/s) of the run at dt.
    pub max_creep: f64,
    /// The largest shadow-window error at dt ([`compare::shadow`], same
    /// units as `step_error`).
    pub shadow: Option<f64>,
    /// Wall time of the run at dt per simulated second (s/s). Measured,
    /// so it varies from run to run and with the machine's load.
    pub cost: f64,
    /// The engine's own CPU time (its thread's, building and stepping the
    /// model) in the run at dt per simulated second (s/s): what `cost`
    /// would be on an idle core. A shared machine's load stretches wall
    /// time, not this (on the built-in MuJoCo map, settings that move the
    /// model error in its fourth digit at most took 2.03e-2 to 4.73e-2 s/s
    /// of wall time on `sine`, and 2.03e-2 to 2.07e-2 of CPU time).
    pub cpu_cost: f64,
}

/// One (cell, engine).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub cell: usize,
    pub engine: String,
    pub status: Status,
    /// What stopped a run that is not `ok` (empty when ok).
    pub detail: String,
    /// Each axis's value, in axis order.
    pub coordinates: Vec<Value>,
    /// Simulated time reached (s).
    pub duration: f64,
    /// The run's figures; `None` unless it ran to the end.
    pub figures: Option<RunFigures>,
    /// Against the reference's run of the cell: for engines other than the
    /// reference where both ran to the end.
    pub errors: Option<FigureErrors>,
    /// A settings map's figures, where the cell's run and its refinement
    /// finished; absent from the rows of other sweeps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings: Option<SettingsFigures>,
}

/// What the files say about the sweep besides its rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// [`crate::provenance::SCHEMA_VERSION`].
    pub schema_version: u32,
    pub sweep: String,
    /// [`models::Sweep::identity`]: shards and resumed runs are matched by it.
    pub identity: String,
    pub axes: Vec<String>,
    pub engines: Vec<String>,
    pub cells: usize,
    /// Whether any cell's control is periodic (the gait columns apply).
    pub periodic: bool,
    /// Whether any cell is closed loop (the settling columns apply).
    pub closed_loop: bool,
    /// Whether the engines are an axis of the sweep (one row per cell, with
    /// the settings figures); absent from other sweeps' files.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub settings_map: bool,
}

/// The figure columns, as in [`RunFigures::numbers`].
const NUMBERS: [&str; 10] = [
    "displacement",
    "heading_change",
    "j_lt_gain_per_cycle",
    "turn_per_cycle",
    "advance",
    "settling_time",
    "final_theta",
    "final_phi_dot",
    "final_j_lt",
    "final_j_rw",
];
const GAIT: [&str; 3] = ["j_lt_gain_per_cycle", "turn_per_cycle", "advance"];

impl Header {
    /// How many rows each cell has: one per engine, or a settings map's one.
    pub fn rows_per_cell(&self) -> usize {
        if self.settings_map {
            1
        } else {
            self.engines.len()
        }
    }

    /// The figure columns this sweep has: the gait ones where a control is
    /// periodic, `settling_time` where a loop is closed.
    fn numbers(&self) -> Vec<&'static str> {
        NUMBERS
            .into_iter()
            .filter(|n| self.periodic || !GAIT.contains(n))
            .filter(|n| self.closed_loop || *n != "settling_time")
            .collect()
    }
}

/// A number as the shortest text that reads back to the same f64.
fn number(v: f64) -> String {
    format!("{v:?}")
}

fn coordinate(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => match n.as_f64() {
            Some(f) if n.is_f64() => number(f),
            _ => n.to_string(),
        },
        other => other.to_string(),
    }
}

/// A settings map's figure columns, after `duration`.
const SETTINGS_COLUMNS: [&str; 16] = [
    "step_error",
    "model_error",
    "model_error_uncertainty",
    "refinement_ratio",
    "model_error_limit",
    "model_error_passed",
    "verdict",
    "creep",
    "creep_half_dt",
    "creep_quarter_dt",
    "creep_falls",
    "max_creep",
    "shadow",
    "cost",
    "cpu_cost",
    "detail",
];

/// A settings map's `cells.csv`.
fn settings_csv(header: &Header, rows: &[Row]) -> Vec<u8> {
    // The axis `engine` is the column `engine` (its name as the engines
    // write it; cells.json keeps the spec's spelling in the coordinates).
    let shown: Vec<bool> = header
        .axes
        .iter()
        .map(|a| a != models::sweep::ENGINE_AXIS)
        .collect();
    let mut columns: Vec<String> = ["cell", "engine", "status"].map(String::from).to_vec();
    columns.extend(
        header
            .axes
            .iter()
            .zip(&shown)
            .filter(|(_, s)| **s)
            .map(|(a, _)| a.clone()),
    );
    columns.push("duration".into());
    columns.extend(SETTINGS_COLUMNS.map(String::from));
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(&columns).expect("writing to memory");
    let opt = |v: Option<f64>| v.map(number).unwrap_or_default();
    for row in rows {
        let mut record: Vec<String> = vec![
            row.cell.to_string(),
            row.engine.clone(),
            row.status.name().into(),
        ];
        record.extend(
            row.coordinates
                .iter()
                .zip(&shown)
                .filter(|(_, s)| **s)
                .map(|(c, _)| coordinate(c)),
        );
        record.push(number(row.duration));
        match &row.settings {
            Some(f) => record.extend([
                number(f.step_error),
                opt(f.model_error),
                number(f.model_error_uncertainty),
                number(f.refinement_ratio),
                opt(f.model_error_limit),
                f.model_error_passed
                    .map(|p| p.to_string())
                    .unwrap_or_default(),
                serde_json::to_value(f.verdict)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_string))
                    .unwrap_or_default(),
                number(f.creep[0]),
                number(f.creep[1]),
                number(f.creep[2]),
                f.creep_falls.to_string(),
                number(f.max_creep),
                opt(f.shadow),
                number(f.cost),
                number(f.cpu_cost),
            ]),
            None => record.extend(std::iter::repeat_n(
                String::new(),
                SETTINGS_COLUMNS.len() - 1,
            )),
        }
        record.push(row.detail.clone());
        out.write_record(&record).expect("writing to memory");
    }
    out.into_inner().expect("writing to memory")
}

/// `cells.csv`.
pub fn to_csv(header: &Header, rows: &[Row]) -> Vec<u8> {
    if header.settings_map {
        return settings_csv(header, rows);
    }
    let numbers = header.numbers();
    let mut columns: Vec<String> = ["cell", "engine", "status"].map(String::from).to_vec();
    columns.extend(header.axes.iter().cloned());
    columns.push("duration".into());
    let mut figure_columns: Vec<String> = Vec::new();
    for n in &numbers {
        if *n == "settling_time" {
            figure_columns.push("settled".into());
        }
        figure_columns.push((*n).into());
    }
    columns.extend(figure_columns.iter().cloned());
    columns.extend(numbers.iter().map(|n| format!("{n}_error")));
    columns.push("max_error".into());
    columns.push("detail".into());

    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(&columns).expect("writing to memory");
    for row in rows {
        let mut record: Vec<String> = vec![
            row.cell.to_string(),
            row.engine.clone(),
            row.status.name().into(),
        ];
        record.extend(row.coordinates.iter().map(coordinate));
        record.push(number(row.duration));
        let figures = row.figures.map(|f| f.numbers());
        let value_of = |name: &str| -> String {
            let found = figures
                .as_ref()
                .and_then(|f| f.iter().find(|(n, _)| *n == name))
                .and_then(|(_, v)| *v);
            found.map(number).unwrap_or_default()
        };
        for n in &numbers {
            if *n == "settling_time" {
                let settled = row.figures.and_then(|f| f.settled);
                record.push(settled.map(|s| s.to_string()).unwrap_or_default());
            }
            record.push(value_of(n));
        }
        for n in &numbers {
            let e = row
                .errors
                .as_ref()
                .and_then(|e| e.errors.iter().find(|(name, _)| name == n))
                .and_then(|(_, v)| *v);
            record.push(e.map(number).unwrap_or_default());
        }
        record.push(
            row.errors
                .as_ref()
                .map(|e| number(e.max_error))
                .unwrap_or_default(),
        );
        record.push(row.detail.clone());
        out.write_record(&record).expect("writing to memory");
    }
    out.into_inner().expect("writing to memory")
}

/// `cells.json`: the header and every row.
pub fn to_json(header: &Header, rows: &[Row]) -> Vec<u8> {
    #[derive(Serialize)]
    struct File<'a> {
        #[serde(flatten)]
        header: &'a Header,
        rows: &'a [Row],
    }
    let mut text = serde_json::to_vec_pretty(&File { header, rows }).expect("rows serialize");
    text.push(b'\n');
    text
}

/// Reads a `cells.json` back: what merging shards starts from.
pub fn from_json(bytes: &[u8]) -> Result<(Header, Vec<Row>), String> {
    #[derive(Deserialize)]
    struct File {
        #[serde(flatten)]
        header: Header,
        rows: Vec<Row>,
    }
    let file: File = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
    Ok((file.header, file.rows))
}
