//! Sweeps: a base scenario and axes over any of its keys, expanded into a
//! grid of cells, each a whole, validated scenario; and the built-in sweeps
//! in `models/sweeps/`.
//!
//! A spec is TOML:
//!
//! ```toml
//! name = "my-sweep"
//! base = "two-step"              # a built-in scenario, or a [base] table
//! set = { duration = 100.0 }     # keys given one value in every cell
//! max_alpha = 10.0               # |α| (rad/s) past which a cell diverged
//!
//! [[axes]]
//! key = "control.stages.0.theta_d"
//! from = -0.6
//! to = -0.05
//! steps = 12                     # scale = "linear" (default) or "log"
//!
//! [[axes]]
//! key = "params.m_h"
//! values = [1.0, 2.0, 4.0]
//! ```
//!
//! A key is a dotted path into the scenario's TOML (`params.m_h`,
//! `initial.theta`, `control.stages.1.k`, `dt`). With a `[gait]` table the
//! control is the gait φ(t) = Φ·sin(ωt): the keys `phi_amplitude` (Φ, rad)
//! and `omega` (ω, rad/s) may be axes, and each cell gets α0 = Φω, φ0 = 0,
//! the law α̇ = −Φω²·sin(ωt) and a duration of `cycles` whole periods 2π/ω
//! (rounded to the step grid). Cells are numbered row-major: the first
//! axis varies slowest.
//!
//! `base` may also be a list of built-in scenarios' names, an axis `base`
//! (the slowest); and `engines = ["mujoco", "mujoco[impratio=10]", …]`
//! makes the engines an axis `engine` (the fastest): each cell is then one
//! engine on one scenario, a settings map. The names are kept as written;
//! the caller, which knows the engines, parses them.

use std::path::Path;

use serde::Deserialize;
use toml::{Table, Value};

use crate::control::Control;
use crate::error::{readable, ModelError};
use crate::keys;
use crate::scenario::{builtin, Scenario};

/// The most cells one sweep may have: a million cells of MuJoCo at 0.35 s
/// each is four days of one core, past what anyone runs by mistake.
pub const MAX_CELLS: usize = 1_000_000;
/// |α| (rad/s) past which a cell is stopped as diverged unless the spec says
/// otherwise: three times the fastest hinge rate of the built-in gait map
/// (Φω ≤ 3.6 rad/s), where a two-step second stage that has lost the
/// heading is already winding up (the reference reaches 29.5 rad/s by
/// 160 s and 425 rad/s by 240 s with k2 = 1 after a 20 s switch, slowing
/// as it goes).
pub const DEFAULT_MAX_ALPHA: f64 = 10.0;

/// The built-in sweeps, shipped as TOML files in `models/sweeps/`.
const BUILTINS: &[(&str, &str)] = &[
    ("gaits", include_str!("../sweeps/gaits.toml")),
    (
        "two-step-design",
        include_str!("../sweeps/two-step-design.toml"),
    ),
    ("gaits-small", include_str!("../sweeps/gaits-small.toml")),
    (
        "two-step-design-small",
        include_str!("../sweeps/two-step-design-small.toml"),
    ),
    (
        "mujoco-settings",
        include_str!("../sweeps/mujoco-settings.toml"),
    ),
    (
        "rapier-settings",
        include_str!("../sweeps/rapier-settings.toml"),
    ),
];

/// The built-in sweeps' names and one-line descriptions.
pub fn builtin_sweeps() -> Vec<(&'static str, String)> {
    BUILTINS
        .iter()
        .map(|(name, text)| {
            let sweep = Sweep::from_toml(text, name).expect("built-in sweeps are valid");
            (*name, sweep.description)
        })
        .collect()
}

/// A sweep expanded into its cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    pub name: String,
    pub description: String,
    pub axes: Vec<Axis>,
    pub cells: Vec<Cell>,
    /// |α| (rad/s) past which a cell's run is stopped as diverged.
    pub max_alpha: f64,
    /// Whole gait periods per cell, where the control is a `[gait]`.
    pub cycles: Option<u32>,
    /// The spec's `engines`, as written: the values of the axis `engine`;
    /// empty where the engines are not an axis.
    pub engines: Vec<String>,
}

/// One axis: a key and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub key: String,
    pub values: Vec<Value>,
}

/// One point of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Position in the grid, from 0.
    pub index: usize,
    /// The value of each axis, in axis order.
    pub coordinates: Vec<Value>,
    pub scenario: Scenario,
    /// The engine of a cell of a settings map (the axis `engine`).
    pub engine: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    name: String,
    #[serde(default)]
    description: String,
    base: Value,
    #[serde(default)]
    set: Table,
    gait: Option<GaitFile>,
    max_alpha: Option<f64>,
    #[serde(default)]
    axes: Vec<AxisFile>,
    engines: Option<Vec<String>>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
struct GaitFile {
    cycles: u32,
    phi_amplitude: Option<f64>,
    omega: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisFile {
    key: String,
    values: Option<Vec<Value>>,
    from: Option<f64>,
    to: Option<f64>,
    steps: Option<usize>,
    #[serde(default)]
    scale: Scale,
}

#[derive(Deserialize, Default, Clone, Copy, PartialEq)]
#[serde(rename_all = "lowercase")]
enum Scale {
    #[default]
    Linear,
    Log,
}

/// The gait keys a `[gait]` spec may sweep.
const GAIT_KEYS: [&str; 2] = ["phi_amplitude", "omega"];
/// The axis a list of base scenarios makes.
pub const BASE_AXIS: &str = "base";
/// The axis a spec's `engines` make.
pub const ENGINE_AXIS: &str = "engine";

impl Sweep {
    /// A built-in sweep's name, or else a path to a spec file.
    pub fn resolve(name_or_path: &str) -> Result<Sweep, ModelError> {
        let path = Path::new(name_or_path);
        if let Some((_, text)) = BUILTINS.iter().find(|(n, _)| *n == name_or_path) {
            if path.exists() {
                return Err(ModelError::invalid(
                    "--spec",
                    format!(
                        "`{name_or_path}` is both a built-in sweep and a file here; \
                         write ./{name_or_path} for the file"
                    ),
                ));
            }
            return Sweep::from_toml(text, &format!("built-in sweep `{name_or_path}`"));
        }
        if !path.exists() {
            let names: Vec<&str> = BUILTINS.iter().map(|(n, _)| *n).collect();
            return Err(ModelError::invalid(
                "--spec",
                format!(
                    "`{name_or_path}`: no built-in sweep of that name and no such file (built-ins: {})",
                    names.join(", ")
                ),
            ));
        }
        let text = crate::scenario::read_capped(path, "sweep spec").map_err(|reason| {
            ModelError::invalid("--spec", format!("{}: {reason}", path.display()))
        })?;
        Sweep::from_toml(&text, &path.display().to_string())
    }

    /// Parses a spec and expands it; `origin` names it in messages.
    pub fn from_toml(text: &str, origin: &str) -> Result<Sweep, ModelError> {
        let spec: SpecFile = toml::from_str(text).map_err(|e| ModelError::Parse {
            origin: origin.to_string(),
            reason: e
                .message()
                .lines()
                .next()
                .unwrap_or("invalid TOML")
                .to_string(),
        })?;
        let bad = |field: &str, reason: String| ModelError::Invalid {
            field: format!("{origin}: {field}"),
            reason,
        };
        if spec.name.trim().is_empty() || spec.name.chars().any(char::is_control) {
            return Err(bad(
                "name",
                "must be non-empty, without control characters".into(),
            ));
        }
        let max_alpha = spec.max_alpha.unwrap_or(DEFAULT_MAX_ALPHA);
        if !(max_alpha.is_finite() && max_alpha > 0.0) {
            return Err(bad(
                "max_alpha",
                format!("{} must be finite and > 0", readable(max_alpha)),
            ));
        }
        // Each base scenario with the spec's `set` applied, and the axis
        // the bases make where there is more than one.
        let (names, base_axis) = match &spec.base {
            Value::Array(list) => {
                let names = list
                    .iter()
                    .map(|v| match v {
                        Value::String(s) => Ok(Value::String(s.clone())),
                        other => Err(bad(
                            "base",
                            format!(
                                "a list of bases holds built-in scenarios' names; `{other}` is not one"
                            ),
                        )),
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                if names.is_empty() {
                    return Err(bad("base", "the list of bases must not be empty".into()));
                }
                let axis = Axis {
                    key: BASE_AXIS.into(),
                    values: names.clone(),
                };
                (names, Some(axis))
            }
            one => (vec![one.clone()], None),
        };
        let bases: Vec<Value> = names
            .iter()
            .map(|name| {
                let base = base_scenario(name).map_err(|reason| bad("base", reason))?;
                let mut base = Value::try_from(&base).expect("a scenario always serializes");
                for (key, value) in &spec.set {
                    keys::set(&mut base, key, value.clone())
                        .map_err(|reason| bad("set", reason))?;
                }
                Ok(base)
            })
            .collect::<Result<_, ModelError>>()?;
        let mut axes: Vec<Axis> = base_axis.into_iter().collect();
        for (i, a) in spec.axes.iter().enumerate() {
            if [BASE_AXIS, ENGINE_AXIS].contains(&a.key.as_str()) {
                return Err(bad(
                    &format!("axes[{i}].key"),
                    format!(
                        "`{}` is not a scenario key: give a list `base = [...]` or `engines = [...]`",
                        a.key
                    ),
                ));
            }
            // The key must exist in every base; tried on each, the base
            // named where there are several.
            let mut made = None;
            for (base, name) in bases.iter().zip(&names) {
                made = Some(axis(a, spec.gait.is_some(), base).map_err(|r| {
                    let r = match spec.base {
                        Value::Array(_) => format!("{r} (base {name})"),
                        _ => r,
                    };
                    bad(&format!("axes[{i}]"), r)
                })?);
            }
            axes.extend(made);
        }
        let engines = spec.engines.clone().unwrap_or_default();
        if let Some(list) = &spec.engines {
            if list.is_empty() {
                return Err(bad("engines", "must not be empty where given".into()));
            }
            for (i, name) in list.iter().enumerate() {
                if list[..i].contains(name) {
                    return Err(bad(
                        &format!("engines[{i}]"),
                        format!("`{name}` is listed twice"),
                    ));
                }
            }
            axes.push(Axis {
                key: ENGINE_AXIS.into(),
                values: list.iter().cloned().map(Value::String).collect(),
            });
        }
        for (i, a) in axes.iter().enumerate() {
            if axes[..i].iter().any(|b| b.key == a.key) {
                return Err(bad(
                    &format!("axes[{i}].key"),
                    format!("`{}` is an axis twice", a.key),
                ));
            }
        }
        let count = axes
            .iter()
            .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
            .filter(|n| *n <= MAX_CELLS)
            .ok_or_else(|| bad("axes", format!("more than {MAX_CELLS} cells")))?;
        let cells =
            (0..count)
                .map(|index| {
                    let coordinates = coordinates_of(&axes, index);
                    let scenario = cell_scenario(&spec, &bases, &axes, &coordinates, index)
                        .map_err(|e| ModelError::Invalid {
                            field: format!(
                                "{origin}: cell {index} ({})",
                                describe(&axes, &coordinates)
                            ),
                            reason: e.to_string(),
                        })?;
                    let engine = axes
                        .iter()
                        .zip(&coordinates)
                        .find(|(a, _)| a.key == ENGINE_AXIS)
                        .and_then(|(_, v)| v.as_str().map(str::to_string));
                    Ok(Cell {
                        index,
                        coordinates,
                        scenario,
                        engine,
                    })
                })
                .collect::<Result<_, ModelError>>()?;
        Ok(Sweep {
            name: spec.name,
            description: spec.description,
            axes,
            cells,
            max_alpha,
            cycles: spec.gait.map(|g| g.cycles),
            engines,
        })
    }

    /// A text that two sweeps share exactly when they run the same cells
    /// with the same limits: what shards and a resumed sweep are matched by.
    pub fn identity(&self) -> String {
        let mut text = format!(
            "sweep {}\nmax_alpha {:?}\naxes {}\n",
            self.name,
            self.max_alpha,
            self.axes
                .iter()
                .map(|a| a.key.as_str())
                .collect::<Vec<_>>()
                .join(",")
        );
        for cell in &self.cells {
            text.push_str(&cell.scenario.to_toml());
            if let Some(engine) = &cell.engine {
                text.push_str(&format!("engine {engine}\n"));
            }
        }
        format!("{}:{:016x}", self.cells.len(), fnv1a(text.as_bytes()))
    }
}

/// FNV-1a, 64 bits. Hand-written because the hash must stay the same
/// across builds and Rust versions, which std's hasher does not promise;
/// it labels a spec, it guards against nothing adversarial.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// "key = value, …" for messages.
pub fn describe(axes: &[Axis], coordinates: &[Value]) -> String {
    axes.iter()
        .zip(coordinates)
        .map(|(a, v)| format!("{} = {v}", a.key))
        .collect::<Vec<_>>()
        .join(", ")
}

fn base_scenario(base: &Value) -> Result<Scenario, String> {
    match base {
        Value::String(name) => builtin(name).ok_or_else(|| {
            format!(
                "`{name}` is not a built-in scenario (built-ins: {}); give a [base] table for your own",
                crate::scenario::builtin_names().join(", ")
            )
        }),
        Value::Table(table) => {
            let scenario: Scenario = table
                .clone()
                .try_into()
                .map_err(|e: toml::de::Error| e.message().to_string())?;
            scenario.validate().map_err(|e| e.to_string())?;
            Ok(scenario)
        }
        other => Err(format!(
            "must be a built-in scenario's name or a table, not a {}",
            other.type_str()
        )),
    }
}

fn axis(a: &AxisFile, gait: bool, base: &Value) -> Result<Axis, String> {
    if GAIT_KEYS.contains(&a.key.as_str()) {
        if !gait {
            return Err(format!(
                "key `{}` is a gait key: it needs a [gait] table",
                a.key
            ));
        }
    } else {
        // The key must exist in the scenario; try it on a copy.
        let mut probe = base.clone();
        let sample = match &a.values {
            Some(v) => v.first().cloned().unwrap_or(Value::Float(0.0)),
            None => Value::Float(a.from.unwrap_or(0.0)),
        };
        keys::set(&mut probe, &a.key, sample).map_err(|r| format!("key: {r}"))?;
    }
    let values = match (&a.values, a.from, a.to, a.steps) {
        (Some(values), None, None, None) => {
            if values.is_empty() {
                return Err("values: must not be empty".into());
            }
            if a.scale != Scale::Linear {
                return Err("scale: applies to from/to/steps, not to values".into());
            }
            values.clone()
        }
        (None, Some(from), Some(to), Some(steps)) => range(from, to, steps, a.scale)?
            .into_iter()
            .map(Value::Float)
            .collect(),
        _ => {
            return Err(format!(
                "`{}` needs either `values = [...]` or all of `from`, `to` and `steps`",
                a.key
            ))
        }
    };
    Ok(Axis {
        key: a.key.clone(),
        values,
    })
}

/// `steps` values from `from` to `to` inclusive, evenly spaced on the
/// scale; the ends exactly as written, the others rounded to 12
/// significant digits so that a step of 0.15 gives −0.3, not
/// −0.30000000000000004 (a change of at most 5e-13 relative).
fn range(from: f64, to: f64, steps: usize, scale: Scale) -> Result<Vec<f64>, String> {
    if !from.is_finite() || !to.is_finite() {
        return Err("from and to must be finite".into());
    }
    if steps == 0 || steps > MAX_CELLS {
        return Err(format!("steps: {steps} must be from 1 to {MAX_CELLS}"));
    }
    if steps == 1 && from != to {
        return Err("steps: 1 step needs from = to".into());
    }
    if scale == Scale::Log && (from <= 0.0 || to <= 0.0) {
        return Err(format!(
            "a log scale needs from and to > 0 (from = {}, to = {})",
            readable(from),
            readable(to)
        ));
    }
    let last = (steps - 1).max(1) as f64;
    Ok((0..steps)
        .map(|i| {
            if i == 0 {
                return from;
            }
            if i + 1 == steps {
                return to;
            }
            let f = i as f64 / last;
            let v = match scale {
                Scale::Linear => from + (to - from) * f,
                Scale::Log => (from.ln() + (to.ln() - from.ln()) * f).exp(),
            };
            format!("{v:.11e}").parse().expect("a formatted f64 parses")
        })
        .collect())
}

/// Cell `index`'s value of each axis: row-major, the last axis fastest.
fn coordinates_of(axes: &[Axis], mut index: usize) -> Vec<Value> {
    let mut out = vec![Value::Float(0.0); axes.len()];
    for (slot, axis) in out.iter_mut().zip(axes).rev() {
        let n = axis.values.len();
        *slot = axis.values[index % n].clone();
        index /= n;
    }
    out
}

fn cell_scenario(
    spec: &SpecFile,
    bases: &[Value],
    axes: &[Axis],
    coordinates: &[Value],
    index: usize,
) -> Result<Scenario, ModelError> {
    // The cell's base: the axis `base` comes first where there is one.
    let which = match axes.first() {
        Some(a) if a.key == BASE_AXIS => a
            .values
            .iter()
            .position(|v| *v == coordinates[0])
            .expect("a coordinate is one of its axis's values"),
        _ => 0,
    };
    let mut value = bases[which].clone();
    let mut gait = spec.gait;
    for (axis, v) in axes.iter().zip(coordinates) {
        if [BASE_AXIS, ENGINE_AXIS].contains(&axis.key.as_str()) {
            continue;
        }
        let number = || {
            v.as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .ok_or_else(|| ModelError::invalid(&axis.key, format!("{v} is not a number")))
        };
        match (axis.key.as_str(), gait.as_mut()) {
            ("phi_amplitude", Some(g)) => g.phi_amplitude = Some(number()?),
            ("omega", Some(g)) => g.omega = Some(number()?),
            (key, _) => {
                keys::set(&mut value, key, v.clone()).map_err(|r| ModelError::invalid(key, r))?
            }
        }
    }
    let mut scenario: Scenario = value
        .try_into()
        .map_err(|e: toml::de::Error| ModelError::invalid("scenario", e.message().to_string()))?;
    scenario.name = format!("{}-{index}", spec.name);
    if let Some(g) = gait {
        apply_gait(&mut scenario, g)?;
    }
    scenario.validate()?;
    Ok(scenario)
}

/// φ(t) = Φ·sin(ωt): φ0 = 0, α0 = Φω, α̇ = −Φω²·sin(ωt), over `cycles`
/// periods on the step grid.
fn apply_gait(scenario: &mut Scenario, g: GaitFile) -> Result<(), ModelError> {
    let phi = g.phi_amplitude.ok_or_else(|| {
        ModelError::invalid(
            "gait.phi_amplitude",
            "missing (give it, or make it an axis)",
        )
    })?;
    let omega = g.omega.ok_or_else(|| {
        ModelError::invalid("gait.omega", "missing (give it, or make it an axis)")
    })?;
    if !(omega.is_finite() && omega > 0.0) {
        return Err(ModelError::invalid(
            "omega",
            format!("{} must be finite and > 0", readable(omega)),
        ));
    }
    if !phi.is_finite() {
        return Err(ModelError::invalid(
            "phi_amplitude",
            format!("{phi} must be finite"),
        ));
    }
    if g.cycles == 0 {
        return Err(ModelError::invalid("gait.cycles", "must be at least 1"));
    }
    scenario.initial.phi = 0.0;
    scenario.initial.alpha = phi * omega;
    scenario.control = Control::Sine {
        amplitude: phi * omega * omega,
        omega,
        phase: 0.0,
    };
    let period = std::f64::consts::TAU / omega;
    let steps = (f64::from(g.cycles) * period / scenario.dt)
        .round()
        .max(1.0);
    scenario.duration = steps * scenario.dt;
    Ok(())
}

/// The period (s) of a periodic control (the sine gait), `None` otherwise.
pub fn control_period(control: &Control) -> Option<f64> {
    match control {
        Control::Sine { omega, .. } if *omega != 0.0 => Some(std::f64::consts::TAU / omega.abs()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_sweep_expands() {
        for (name, _) in builtin_sweeps() {
            let s = Sweep::resolve(name).unwrap();
            assert!(!s.cells.is_empty(), "{name}");
        }
    }

    #[test]
    fn a_gait_cell_is_the_sine_law_of_its_amplitude_and_frequency() {
        let s = Sweep::from_toml(
            r#"
            name = "g"
            base = "sine"
            [gait]
            cycles = 3
            [[axes]]
            key = "phi_amplitude"
            values = [0.5]
            [[axes]]
            key = "omega"
            from = 1.0
            to = 4.0
            steps = 3
            scale = "log"
            "#,
            "test",
        )
        .unwrap();
        assert_eq!(s.cells.len(), 3);
        let c = &s.cells[2].scenario;
        assert_eq!(
            c.control,
            Control::Sine {
                amplitude: 0.5 * 16.0,
                omega: 4.0,
                phase: 0.0
            }
        );
        assert_eq!(c.initial.alpha, 2.0);
        // Three periods of 2π/4 s on the 1 ms grid.
        assert!((c.duration - 3.0 * std::f64::consts::TAU / 4.0).abs() <= 0.5e-3);
        assert_eq!(s.cells[1].coordinates[1], Value::Float(2.0));
    }

    #[test]
    fn the_gait_of_amplitude_1_and_frequency_1_is_the_papers_sine_gait() {
        let s = Sweep::from_toml(
            "name = \"g\"\nbase = \"sine\"\n[gait]\ncycles = 3\nphi_amplitude = 1.0\nomega = 1.0\n",
            "test",
        )
        .unwrap();
        let (cell, paper) = (&s.cells[0].scenario, builtin("sine").unwrap());
        assert_eq!(cell.control, paper.control);
        assert_eq!(cell.initial, paper.initial);
        assert_eq!(
            cell.duration,
            (3.0 * std::f64::consts::TAU / 1e-3).round() * 1e-3
        );
    }

    #[test]
    fn cells_are_row_major_and_keys_reach_arrays() {
        let s = Sweep::from_toml(
            r#"
            name = "t"
            base = "two-step-20s"
            set = { duration = 30 }
            [[axes]]
            key = "control.stages.0.theta_d"
            values = [-0.3, -0.1]
            [[axes]]
            key = "control.stages.1.k"
            values = [1, 2, 3]
            "#,
            "test",
        )
        .unwrap();
        assert_eq!(s.cells.len(), 6);
        let Control::TwoStep { stages } = &s.cells[4].scenario.control else {
            panic!("two-step")
        };
        assert_eq!((stages[0].theta_d, stages[1].k), (-0.1, 2.0));
        assert_eq!(s.cells[4].scenario.duration, 30.0);
        assert_eq!(s.cells[4].scenario.name, "t-4");
    }

    #[test]
    fn a_list_of_bases_and_of_engines_are_axes_of_the_map() {
        let s = Sweep::from_toml(
            r#"
            name = "m"
            base = ["sine", "heading-k5"]
            set = { duration = 2.0 }
            engines = ["mujoco", "mujoco[impratio=10,cone=pyramidal]", "rapier"]
            "#,
            "test",
        )
        .unwrap();
        let keys: Vec<&str> = s.axes.iter().map(|a| a.key.as_str()).collect();
        assert_eq!(keys, [BASE_AXIS, ENGINE_AXIS]);
        assert_eq!(s.cells.len(), 6);
        // The engine varies fastest, the base slowest.
        let c = &s.cells[4];
        assert_eq!(
            c.engine.as_deref(),
            Some("mujoco[impratio=10,cone=pyramidal]")
        );
        assert_eq!(c.coordinates[0], Value::String("heading-k5".into()));
        assert!(c.scenario.control.is_closed_loop());
        assert!(!s.cells[1].scenario.control.is_closed_loop());
        assert_eq!(c.scenario.duration, 2.0);
        assert_eq!(
            s.engines,
            ["mujoco", "mujoco[impratio=10,cone=pyramidal]", "rapier"]
        );
        // Another engine list is another sweep.
        let other = Sweep::from_toml(
            "name = \"m\"\nbase = [\"sine\", \"heading-k5\"]\nset = { duration = 2.0 }\nengines = [\"mujoco\", \"mujoco[impratio=1]\", \"rapier\"]\n",
            "test",
        )
        .unwrap();
        assert_ne!(s.identity(), other.identity());
    }

    #[test]
    fn a_bad_list_of_bases_names_the_base() {
        for (text, needle) in [
            (
                "name = \"t\"\nbase = [\"sine\", 3]\n",
                "base: a list of bases holds built-in scenarios' names; `3` is not one",
            ),
            (
                "name = \"t\"\nbase = []\n",
                "base: the list of bases must not be empty",
            ),
            (
                "name = \"t\"\nbase = [\"sine\", \"heading-k5\"]\n[[axes]]\nkey = \"control.k\"\nvalues = [1.0]\n",
                "is not a key of the scenario (base \"sine\")",
            ),
        ] {
            let e = Sweep::from_toml(text, "spec").unwrap_err().to_string();
            assert!(e.contains(needle), "{text}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
    }

    #[test]
    fn bad_specs_name_the_field() {
        let base = "name = \"t\"\nbase = \"locked\"\n";
        for (extra, needle) in [
            ("[[axes]]\nkey = \"params.mh\"\nvalues = [1.0]\n", "`params.mh` is not a key"),
            ("[[axes]]\nkey = \"params.m_h\"\nvalues = []\n", "values: must not be empty"),
            ("[[axes]]\nkey = \"params.m_h\"\nfrom = 1.0\nto = 2.0\n", "needs either"),
            ("[[axes]]\nkey = \"params.m_h\"\nvalues = [-1.0]\n", "cell 0 (params.m_h = -1.0): params.m_h"),
            ("[[axes]]\nkey = \"omega\"\nvalues = [1.0]\n", "needs a [gait] table"),
            ("[[axes]]\nkey = \"params.m_h\"\nfrom = -1.0\nto = 2.0\nsteps = 3\nscale = \"log\"\n", "log scale"),
            ("[[axes]]\nkey = \"params.m_h\"\nvalues = [\"x\"]\n", "is a float in the scenario"),
            ("max_alpha = 0\n", "max_alpha"),
            ("engines = []\n", "engines: must not be empty"),
            ("engines = [\"mujoco\", \"mujoco\"]\n", "engines[1]: `mujoco` is listed twice"),
            ("[[axes]]\nkey = \"engine\"\nvalues = [\"mujoco\"]\n", "not a scenario key"),
        ] {
            // Top-level keys must come before the [[axes]] tables.
            let text = if extra.starts_with('[') {
                format!("{base}{extra}")
            } else {
                format!("{extra}{base}")
            };
            let e = Sweep::from_toml(&text, "spec").unwrap_err().to_string();
            assert!(e.contains(needle), "{extra}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
    }
}
