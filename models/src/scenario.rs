//! Scenarios: a parameter set, initial conditions, a controller and the run's
//! timing, read from TOML files whose schema outside tools share; and the
//! built-in scenarios of the paper's figures.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::control::Control;
use crate::error::{readable, ModelError};
use crate::momentum::Momenta;
use crate::params::Params;
use crate::schedule::Schedule;
use crate::state::State;

/// Relative slack allowed when checking that a time is a whole number of
/// steps: decimal inputs such as 0.01 / 0.001 are not exact in binary.
const GRID_SLACK: f64 = 1e-9;
/// The most engine steps one run may take: about 3 minutes on the analytic
/// RK4 engine and half an hour on rapier or MuJoCo (measured 1.6, 19 and
/// 16 µs a step), so that a mistyped dt or duration fails at once rather
/// than running for hours. (The former limit, 2e9, was 53 minutes of RK4
/// and about 10 hours of rapier.)
pub const MAX_STEPS: u64 = 100_000_000;
/// The most output rows one run may produce. A run holds its rows and then
/// its CSV in memory, about 410 bytes a row at peak (measured: 2e6 rows of
/// `landfish run` peak at 818 MB), so 1e7 rows need about 4 GB; the former
/// limit of 5e7 needed about 20 GB, enough to exhaust a 23 GB machine.
pub const MAX_SAMPLES: u64 = 10_000_000;
/// The largest scenario file read (bytes). The built-ins are under 700.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// A complete, runnable scenario. Times in s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    /// Simulated time (s).
    pub duration: f64,
    /// Engine step (s).
    pub dt: f64,
    /// Output interval (s); a whole number of steps.
    pub sample: f64,
    pub params: Params,
    pub initial: Initial,
    pub control: Control,
}

/// Initial configuration, hinge rate and momenta; the velocities follow from
/// the momenta on the constraint surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub phi: f64,
    pub alpha: f64,
    pub j_lt: f64,
    pub j_rw: f64,
}

impl Initial {
    pub fn momenta(&self) -> Momenta {
        Momenta {
            j_lt: self.j_lt,
            j_rw: self.j_rw,
        }
    }

    /// The full state at t = 0: every engine starts from this.
    pub fn state(&self, params: &Params) -> State {
        let v = params.tail_velocity(self.momenta(), self.theta, self.phi, self.alpha);
        State {
            t: 0.0,
            x: self.x,
            y: self.y,
            theta: self.theta,
            phi: self.phi,
            alpha: self.alpha,
            x_dot: v.x_dot,
            y_dot: v.y_dot,
            theta_dot: v.theta_dot,
        }
    }

    fn named(&self) -> [(&'static str, f64); 7] {
        [
            ("x", self.x),
            ("y", self.y),
            ("theta", self.theta),
            ("phi", self.phi),
            ("alpha", self.alpha),
            ("j_lt", self.j_lt),
            ("j_rw", self.j_rw),
        ]
    }
}

/// The built-in scenarios, shipped as TOML files in `models/scenarios/`.
const BUILTINS: &[(&str, &str)] = &[
    ("locked", include_str!("../scenarios/locked.toml")),
    ("sine", include_str!("../scenarios/sine.toml")),
    ("heading-k5", include_str!("../scenarios/heading-k5.toml")),
    ("heading-k10", include_str!("../scenarios/heading-k10.toml")),
    ("two-step", include_str!("../scenarios/two-step.toml")),
    (
        "two-step-20s",
        include_str!("../scenarios/two-step-20s.toml"),
    ),
    (
        "locked-c1-negative",
        include_str!("../scenarios/locked-c1-negative.toml"),
    ),
];

/// Names of the built-in scenarios: the paper's figures in order, then the
/// c1 < 0 case Section 4 describes without a figure.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTINS.iter().map(|(name, _)| *name).collect()
}

/// A built-in scenario by name.
pub fn builtin(name: &str) -> Option<Scenario> {
    let (_, text) = BUILTINS.iter().find(|(n, _)| *n == name)?;
    let origin = format!("built-in scenario `{name}`");
    Some(Scenario::from_toml(text, &origin).expect("built-in scenarios are valid"))
}

impl Scenario {
    /// Parses and validates a scenario from TOML text; `origin` names the
    /// source in error messages.
    pub fn from_toml(text: &str, origin: &str) -> Result<Scenario, ModelError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| ModelError::Parse {
            origin: origin.to_string(),
            reason: one_line_toml_error(text, &e),
        })?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Reads a scenario file.
    /// Reads at most [`MAX_FILE_BYTES`]: a scenario is a few hundred bytes,
    /// and `/dev/zero` or a wrong path to a large file must fail at once,
    /// not fill the memory. Pipes (`/dev/stdin`, `<(…)`) are read alike.
    pub fn from_file(path: &Path) -> Result<Scenario, ModelError> {
        let text = read_capped(path, "scenario file").map_err(|reason| ModelError::Read {
            path: path.to_path_buf(),
            reason,
        })?;
        Scenario::from_toml(&text, &path.display().to_string())
    }

    /// Serializes back to the shared TOML schema.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serializes")
    }

    /// Checks every rule the schema cannot express.
    pub fn validate(&self) -> Result<(), ModelError> {
        if self.name.trim().is_empty() {
            return Err(ModelError::invalid("name", "must not be empty"));
        }
        if self.name.chars().any(char::is_control) {
            // Tables and messages print the name: a carriage return or an
            // escape sequence in it would garble them.
            return Err(ModelError::invalid(
                "name",
                format!("{:?} must not contain control characters", self.name),
            ));
        }
        self.params.validate()?;
        for (field, value) in self.initial.named() {
            if !value.is_finite() {
                return Err(ModelError::invalid(
                    format!("initial.{field}"),
                    format!("{value} must be finite"),
                ));
            }
        }
        self.validate_initial_state()?;
        self.control.validate()?;
        if matches!(self.control, Control::Locked) && self.initial.alpha != 0.0 {
            return Err(ModelError::invalid(
                "initial.alpha",
                format!(
                    "{} must be 0 when control.kind = \"locked\" (the head does not move)",
                    self.initial.alpha
                ),
            ));
        }
        self.validate_timing()
    }

    /// Finite inputs can still overflow or underflow f64 on the way to the
    /// first output row (e.g. every parameter 1e300, or 1e-300: D(φ) turns
    /// infinite or zero and θ̇ = N/D is NaN); such a scenario is bad input,
    /// not an engine diverging at t = 0.
    fn validate_initial_state(&self) -> Result<(), ModelError> {
        let state = self.initial.state(&self.params);
        let momenta = self.params.momenta(&state);
        let derived = state.named().into_iter().chain([
            ("j_lt (from the velocities)", momenta.j_lt),
            ("j_rw (from the velocities)", momenta.j_rw),
            ("kinetic_energy", state.kinetic_energy(&self.params)),
        ]);
        for (quantity, value) in derived {
            if !value.is_finite() {
                return Err(ModelError::invalid(
                    "initial",
                    format!(
                        "the initial {quantity} these params and initial values give is {value}: \
                         they are too extreme for f64 arithmetic"
                    ),
                ));
            }
        }
        Ok(())
    }

    fn validate_timing(&self) -> Result<(), ModelError> {
        positive("duration", self.duration)?;
        positive("dt", self.dt)?;
        positive("sample", self.sample)?;
        if self.dt > self.duration {
            return Err(ModelError::invalid(
                "dt",
                format!(
                    "{} must not exceed duration {}",
                    readable(self.dt),
                    readable(self.duration)
                ),
            ));
        }
        let steps = whole_steps("duration", self.duration, self.dt)?;
        if steps > MAX_STEPS {
            return Err(ModelError::invalid(
                "duration",
                format!(
                    "{} s at dt = {} is {} steps, more than the limit of {MAX_STEPS}",
                    readable(self.duration),
                    readable(self.dt),
                    readable(self.duration / self.dt)
                ),
            ));
        }
        let per_sample = whole_steps("sample", self.sample, self.dt)?;
        if per_sample > steps {
            return Err(ModelError::invalid(
                "sample",
                format!(
                    "{} must not exceed duration {}",
                    readable(self.sample),
                    readable(self.duration)
                ),
            ));
        }
        if let Control::TwoStep { stages } = &self.control {
            // The switch must fall on a step boundary, so that every engine
            // switches at the same instant (see `crate::schedule`).
            for (i, stage) in stages.iter().enumerate() {
                let fixed = stage.until.and_then(crate::control::Until::time);
                let ends = [("until", fixed), ("deadline", stage.deadline)];
                for (name, until) in ends.into_iter().filter_map(|(n, t)| Some((n, t?))) {
                    let field = format!("control.stages[{i}].{name}");
                    whole_steps(&field, until, self.dt)?;
                    if until >= self.duration {
                        return Err(ModelError::invalid(
                            field,
                            format!(
                                "{} must be before the end of the run ({} s): the next stage would never run",
                                readable(until),
                                readable(self.duration)
                            ),
                        ));
                    }
                }
            }
        }
        if steps / per_sample > MAX_SAMPLES {
            return Err(ModelError::invalid(
                "sample",
                format!(
                    "{} over {} s gives more than {MAX_SAMPLES} rows",
                    readable(self.sample),
                    readable(self.duration)
                ),
            ));
        }
        Ok(())
    }

    /// This scenario as a whole run of it switched: each stage that ends
    /// when settled ends at the step the run's `switches` say, and the
    /// stage in force at the end runs on (see
    /// [`Control::with_switch_times`]). What a measurement
    /// of the run (its torque segments, a reference restarted from its
    /// state) must use, since the run's heading, not the scenario, decided
    /// the switch.
    pub fn replaying(&self, switches: &[crate::schedule::Switch]) -> Scenario {
        let times: Vec<f64> = switches.iter().map(|s| s.time(self.dt)).collect();
        Scenario {
            control: self.control.with_switch_times(&times),
            ..self.clone()
        }
    }

    /// Which control law governs which step.
    pub fn schedule(&self) -> Schedule {
        Schedule::new(&self.control, self.dt)
    }

    /// Number of engine steps in the run.
    pub fn steps(&self) -> u64 {
        (self.duration / self.dt).round() as u64
    }

    /// Engine steps between output samples.
    pub fn steps_per_sample(&self) -> u64 {
        (self.sample / self.dt).round() as u64
    }

    /// The step indices at which a sample is taken: every `steps_per_sample`
    /// from 0, and always the last step, so rows run from t = 0 to the
    /// duration inclusive.
    pub fn sample_steps(&self) -> Vec<u64> {
        self.sample_step_iter().collect()
    }

    /// [`Scenario::sample_steps`] one at a time.
    pub fn sample_step_iter(&self) -> impl Iterator<Item = u64> {
        let (n, every) = (self.steps(), self.steps_per_sample());
        let regular = (0..=n).step_by(every as usize);
        let last = (n % every != 0).then_some(n);
        regular.chain(last)
    }

    /// How many samples a run takes.
    pub fn sample_count(&self) -> usize {
        let (n, every) = (self.steps(), self.steps_per_sample());
        (n / every + 1 + u64::from(n % every != 0)) as usize
    }
}

/// The UTF-8 text of the file at `path`, read up to [`MAX_FILE_BYTES`]
/// and refused past it (`what` names the kind of file in the message), so
/// that `/dev/zero` or a wrong path to a large file fails at once.
pub(crate) fn read_capped(path: &Path, what: &str) -> Result<String, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!("more than {MAX_FILE_BYTES} bytes: not a {what}"));
    }
    String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text: {e}"))
}

fn positive(field: &str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::invalid(
            field,
            format!("{} must be finite and > 0", readable(value)),
        ))
    }
}

/// `value / dt` as a whole number of steps, or an error naming `field`.
fn whole_steps(field: &str, value: f64, dt: f64) -> Result<u64, ModelError> {
    let ratio = value / dt;
    let steps = ratio.round();
    if steps < 1.0 || (ratio - steps).abs() > GRID_SLACK * ratio.max(1.0) {
        return Err(ModelError::invalid(
            field,
            format!(
                "{} must be a whole number of steps of dt = {} (it is {} steps)",
                readable(value),
                readable(dt),
                readable(ratio)
            ),
        ));
    }
    Ok(steps as u64)
}

/// toml's messages span several lines (a source excerpt with a caret); keep
/// the line number and the message proper. The message quotes the input
/// (an unknown key or variant), so other control characters in it, such as
/// a carriage return that would overwrite the line on a terminal, are
/// escaped.
fn one_line_toml_error(text: &str, error: &toml::de::Error) -> String {
    let message: String = error
        .message()
        .trim()
        .chars()
        .map(|c| match c {
            '\n' => " ".to_string(),
            c if c.is_control() => c.escape_default().to_string(),
            c => c.to_string(),
        })
        .collect();
    match error.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("line {line}: {message}")
        }
        None => message,
    }
}
