//! A trajectory made elsewhere, read from CSV, for `compare --trajectory`
//! and `report --trajectory`: a researcher's own simulator judged like an
//! engine without writing one.
//!
//! The file needs the columns t, x, y, theta, phi, alpha, x_dot, y_dot,
//! theta_dot (units as in `landfish run`'s CSV, any order, more columns
//! allowed); `tau` (N·m, empty where there is none) and `hinge_error` (rad)
//! are read where present. Momenta, slip and kinetic energy are computed
//! from the state through the scenario's parameters, as for every engine.
//! Rows must lie on the scenario's sample grid, each sample time once, in
//! order; anything else is refused with the line and column named.

use std::path::Path;

use models::{Accuracy, Measured, Sample, Scenario, State, Trajectory};

use crate::engines;
use crate::error::CliError;

/// What a trajectory is judged by: what an engine reaches on the same
/// scenario (`compare::like`), or one tolerance on the agreement.
#[derive(Debug, Clone, PartialEq)]
pub enum Judge {
    /// `--like ENGINE`: the engine's canonical name, checked (a registry
    /// engine, under settings or as a mutant, not the reference).
    Like(String),
    Tolerance(f64),
}

impl Judge {
    /// From `--like ENGINE` or `--tolerance X`, exactly one of them.
    pub fn new(like: Option<&str>, tolerance: Option<f64>) -> Result<Judge, CliError> {
        match (like, tolerance) {
            (Some(like), None) => {
                let engine = engines::under_test("--like", like)?;
                Ok(Judge::Like(engine.engine.name().to_string()))
            }
            (None, Some(x)) if x.is_finite() && x > 0.0 => Ok(Judge::Tolerance(x)),
            (None, Some(x)) => Err(CliError::Input(format!(
                "--tolerance: {} must be a number > 0",
                models::error::readable(x)
            ))),
            (Some(_), Some(_)) => Err(CliError::Input(
                "--like and --tolerance: give one of them".to_string(),
            )),
            (None, None) => Err(CliError::Input(
                "--trajectory: give --like ENGINE or --tolerance X, the limits to judge it by"
                    .to_string(),
            )),
        }
    }

    /// The engine a trajectory is judged like, if it is.
    pub fn like(&self) -> Option<&str> {
        match self {
            Judge::Like(name) => Some(name),
            Judge::Tolerance(_) => None,
        }
    }

    /// What binds the trajectory's verdict: one judged `--like` an engine is
    /// held to that engine's figures on the scenario (it cannot be refined,
    /// so they are all it can be judged by); one judged by a tolerance, to
    /// that tolerance alone.
    pub fn policy(&self) -> compare::Policy {
        compare::Policy {
            hold_accuracy: matches!(self, Judge::Like(_)),
        }
    }

    /// The accuracy the trajectory in `path`, a run of the scenario of
    /// `context`, is judged by: what the engine reaches there at dt
    /// (`at_dt`, its outcome in the comparison beside the trajectory where
    /// there is one) and at twice the step (run here), without the hinge
    /// check where the file has no `hinge_error`; or the tolerance on the
    /// agreement alone (the settling check applies to every run).
    pub fn accuracy(
        &self,
        path: &Path,
        context: &compare::comparison::Context,
        at_dt: Option<&compare::comparison::EngineOutcome>,
    ) -> Result<Accuracy, CliError> {
        match self {
            Judge::Like(name) => {
                let engine = engines::under_test("--like", name)?;
                let mut accuracy =
                    compare::like::accuracy(&engine, context, at_dt, compare::Storage::Auto)?;
                if !has_column(path, "hinge_error") {
                    accuracy.hinge_error = None;
                }
                Ok(accuracy)
            }
            Judge::Tolerance(x) => Ok(Accuracy::agreement_only(Measured::new(
                *x,
                "given by --tolerance",
            ))),
        }
    }
}

/// Refuses a trajectory name that is not letters, digits, `.`, `_` and `-`
/// (the report names a file after it) or is an engine's (tables and plots
/// would not tell them apart).
pub fn check_name(flag: &str, name: &str) -> Result<(), CliError> {
    let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-');
    if name.is_empty() || name.starts_with('.') || !name.chars().all(allowed) || name.len() > 100 {
        return Err(CliError::Input(format!(
            "{flag}: `{}`: a trajectory's name is 1 to 100 letters, digits, `.`, `_` or `-`, not starting with `.`",
            name.escape_debug()
        )));
    }
    if engines::entry(crate::engine_name::base(name)).is_some() {
        return Err(CliError::Input(format!(
            "{flag}: `{name}` is an engine's name; name the trajectory something else"
        )));
    }
    Ok(())
}

/// The state columns, in the order of [`State`]'s fields after t.
const REQUIRED: [&str; 9] = [
    "t",
    "x",
    "y",
    "theta",
    "phi",
    "alpha",
    "x_dot",
    "y_dot",
    "theta_dot",
];

/// How far (relative to the sample interval) a row's t may be from its
/// sample time: a time written with 17 significant digits reads back
/// exactly, one written with 6 is within 5e-7 of a 1 s grid point.
const TIME_TOLERANCE: f64 = 1e-6;

/// Reads `path` as the trajectory `name` of `scenario`.
pub fn read(path: &Path, name: &str, scenario: &Scenario) -> Result<Trajectory, CliError> {
    let file = path.display().to_string();
    let bad = |what: String| CliError::Input(format!("{file}: {what}"));
    // The switches of a run made elsewhere are those fixed in advance; a
    // stage that ends when settled ended wherever that simulator's heading
    // settled, which its rows do not record.
    let schedule = scenario.schedule();
    if scenario.control.ends_when_settled() {
        return Err(bad(format!(
            "scenario `{}` has a stage that ends when settled, and a trajectory made elsewhere does not \
             record where it switched: judge it on a scenario with a fixed `until`",
            scenario.name
        )));
    }
    let mut reader = ::csv::ReaderBuilder::new()
        .trim(::csv::Trim::All)
        .from_path(path)
        .map_err(|e| bad(format!("cannot read: {}", csv_reason(&e))))?;
    let headers = reader
        .headers()
        .map_err(|e| bad(format!("cannot read the header: {}", csv_reason(&e))))?
        .clone();
    if let Some((i, name)) = headers
        .iter()
        .enumerate()
        .find(|(i, h)| headers.iter().take(*i).any(|earlier| earlier == *h))
    {
        return Err(bad(format!(
            "the header names column `{name}` twice (again as column {})",
            i + 1
        )));
    }
    let column = |name: &str| headers.iter().position(|h| h == name);
    let required: Vec<usize> = REQUIRED
        .iter()
        .map(|c| {
            column(c).ok_or_else(|| {
                bad(format!(
                    "no column `{c}` (a trajectory needs {})",
                    REQUIRED.join(",")
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    let (tau, hinge_error) = (column("tau"), column("hinge_error"));

    let times: Vec<f64> = scenario
        .sample_step_iter()
        .map(|step| step as f64 * scenario.dt)
        .collect();
    let tolerance = TIME_TOLERANCE * scenario.sample;
    let params = scenario.params;
    let mut samples = Vec::with_capacity(times.len());
    for (index, record) in reader.records().enumerate() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(index as u64 + 2, |p| p.line());
            bad(format!("line {line}: {}", csv_reason(&e)))
        })?;
        // The file's own line number, header included: what an editor
        // shows, whatever blank lines the reader skipped.
        let row = record.position().map_or(index as u64 + 2, |p| p.line());
        let field = |i: usize| record.get(i).unwrap_or("");
        let number = |i: usize| -> Result<f64, CliError> {
            let text = field(i);
            let value: f64 = text.parse().map_err(|_| {
                bad(format!(
                    "line {row}, column `{}`: `{text}` is not a number",
                    &headers[i]
                ))
            })?;
            if !value.is_finite() {
                return Err(bad(format!(
                    "line {row}, column `{}`: {text} is not finite",
                    &headers[i]
                )));
            }
            Ok(value)
        };
        let v: Vec<f64> = required
            .iter()
            .map(|&i| number(i))
            .collect::<Result<_, _>>()?;
        let t = v[0];
        let Some(&expected) = times.get(index) else {
            return Err(bad(format!(
                "line {row}: t = {t} lies beyond the scenario's {} samples, which end at {} s",
                times.len(),
                scenario.duration
            )));
        };
        if (t - expected).abs() > tolerance {
            let why = if t < expected {
                "repeats or goes back in time"
            } else {
                "skips a sample"
            };
            return Err(bad(format!(
                "line {row}, column `t`: {t} {why}: the scenario samples every {} s, so this row is t = {expected}",
                scenario.sample
            )));
        }
        let state = State {
            t: expected,
            x: v[1],
            y: v[2],
            theta: v[3],
            phi: v[4],
            alpha: v[5],
            x_dot: v[6],
            y_dot: v[7],
            theta_dot: v[8],
        };
        let tau = match tau {
            Some(i) if !field(i).is_empty() => Some(number(i)?),
            _ => None,
        };
        let hinge_error = hinge_error.map(number).transpose()?.unwrap_or(0.0);
        samples.push(Sample {
            state,
            momenta: params.momenta(&state),
            lateral_slip: state.lateral_slip(&params),
            kinetic_energy: state.kinetic_energy(&params),
            tau,
            hinge_error,
        });
    }
    if samples.len() < times.len() {
        return Err(bad(format!(
            "{} rows, but the scenario has {} samples (every {} s to {} s): rows from t = {} are missing",
            samples.len(),
            times.len(),
            scenario.sample,
            scenario.duration,
            times[samples.len()]
        )));
    }
    Ok(Trajectory {
        engine: name.to_string(),
        scenario: scenario.name.clone(),
        samples,
        switches: schedule.switches().to_vec(),
    })
}

/// Whether the file's header has the column `name`.
fn has_column(path: &Path, name: &str) -> bool {
    ::csv::ReaderBuilder::new()
        .trim(::csv::Trim::All)
        .from_path(path)
        .ok()
        .and_then(|mut r| r.headers().ok().map(|h| h.iter().any(|c| c == name)))
        .unwrap_or(false)
}

/// A CSV error in one line, without the crate's position prefix where the
/// caller names the row itself.
fn csv_reason(e: &::csv::Error) -> String {
    match e.kind() {
        ::csv::ErrorKind::Io(io) => io.to_string(),
        ::csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("{len} fields where the header has {expected_len}"),
        ::csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".to_string(),
        _ => e.to_string(),
    }
}
