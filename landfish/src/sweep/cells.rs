//! The rows of a sweep and the two files they are written as,
//! `cells.csv` and `cells.json`: one row per (cell, engine), sorted by cell
//! then engine (the reference first), the same bytes whatever the thread
//! count or sharding.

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

/// `cells.csv`.
pub fn to_csv(header: &Header, rows: &[Row]) -> Vec<u8> {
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
