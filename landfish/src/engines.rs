//! The engine registry: every engine the harness can run, each described
//! once — its name, what builds it, whether it is the reference or the
//! accuracy it is judged by, and its colour in plots. An engine cannot be
//! compared without stating its accuracy: [`Role::Compared`] requires it.

use compare::mutant::{Mutant, Param};
use compare::EngineUnderTest;
use models::{Accuracy, Engine};

use crate::error::CliError;

/// What an engine is to the comparison.
// The accuracy is about 230 bytes beside an empty variant; a role lives once per
// engine in the static registry, where a box cannot be built.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Role {
    /// What every other engine is measured against.
    Reference,
    /// Measured against the reference and judged by gates built from the
    /// accuracy the engine states of itself.
    Compared(Accuracy),
}

/// One engine, described once.
#[derive(Clone, Copy)]
pub struct Entry {
    /// The name users select it by; equal to [`Engine::name`].
    pub name: &'static str,
    pub build: fn() -> Box<dyn Engine>,
    pub role: Role,
    /// Its colour in every plot (RGB).
    pub color: (u8, u8, u8),
}

/// Every engine, in the order tables list them.
pub const ENGINES: &[Entry] = &[
    Entry {
        name: "analytic-adaptive",
        build: || Box::new(analytic::AdaptiveEngine::default()),
        role: Role::Reference,
        color: (0, 0, 0),
    },
    Entry {
        name: "analytic",
        build: || Box::new(analytic::Rk4Engine),
        role: Role::Compared(analytic::RK4_ACCURACY),
        color: (31, 119, 180),
    },
    Entry {
        name: "rapier",
        build: || Box::new(rapier_model::RapierEngine::default()),
        role: Role::Compared(rapier_model::MULTIBODY_ACCURACY),
        color: (214, 39, 40),
    },
    Entry {
        name: "rapier-impulse",
        build: || Box::new(rapier_model::RapierImpulseEngine::default()),
        role: Role::Compared(rapier_model::IMPULSE_ACCURACY),
        color: (255, 127, 14),
    },
    Entry {
        name: "mujoco",
        build: || Box::new(mujoco_model::MujocoEngine::default()),
        role: Role::Compared(mujoco_model::ACCURACY),
        color: (44, 160, 44),
    },
];

/// Every engine's name, in table order.
pub fn names() -> Vec<&'static str> {
    ENGINES.iter().map(|e| e.name).collect()
}

/// The entry called `name`, if any.
pub fn entry(name: &str) -> Option<&'static Entry> {
    ENGINES.iter().find(|e| e.name == name)
}

/// The reference's entry.
pub fn reference() -> &'static Entry {
    ENGINES
        .iter()
        .find(|e| e.role == Role::Reference)
        .expect("the registry has a reference")
}

/// An engine chosen by name: a registry entry, or a mutant of one
/// (`ENGINE+PARAM*FACTOR[+PARAM*FACTOR…]`, e.g. `rapier+i_h*1.02`), which
/// runs ENGINE with those parameters scaled and keeps its role.
pub struct Chosen {
    pub entry: &'static Entry,
    pub engine: Box<dyn Engine>,
}

/// The engine called `name`, or an input error naming `flag` and what is
/// wrong with the name.
pub fn by_name(flag: &str, name: &str) -> Result<Chosen, CliError> {
    let mut parts = name.split('+');
    let base = parts.next().unwrap_or_default();
    let entry = entry(base).ok_or_else(|| {
        CliError::Input(format!(
            "{flag}: unknown engine `{base}` (known: {}; a mutant is ENGINE+PARAM*FACTOR)",
            names().join(", ")
        ))
    })?;
    let scales: Vec<(Param, f64)> = parts
        .map(|part| mutation(flag, name, part))
        .collect::<Result<_, _>>()?;
    let engine = if scales.is_empty() {
        (entry.build)()
    } else {
        Box::new(Mutant::new((entry.build)(), scales, Some(name.to_string())))
    };
    Ok(Chosen { entry, engine })
}

/// One `PARAM*FACTOR` of a mutant's name.
fn mutation(flag: &str, name: &str, part: &str) -> Result<(Param, f64), CliError> {
    let bad = |why: String| CliError::Input(format!("{flag}: `{name}`: {why}"));
    let (param, factor) = part
        .split_once('*')
        .ok_or_else(|| bad(format!("`{part}` is not PARAM*FACTOR")))?;
    let param = Param::from_name(param.trim()).ok_or_else(|| {
        let known: Vec<&str> = Param::ALL.iter().map(|p| p.name()).collect();
        bad(format!(
            "unknown parameter `{param}` (known: {})",
            known.join(", ")
        ))
    })?;
    let factor = factor
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|f| f.is_finite() && *f > 0.0)
        .ok_or_else(|| bad(format!("factor `{factor}` must be a number > 0")))?;
    Ok((param, factor))
}

/// The engines a comparison measures: those named in a comma-separated
/// list, or every engine but the reference. The reference cannot be
/// measured against itself, and states no accuracy to judge a mutant of it
/// by.
pub fn selected(list: Option<&str>) -> Result<Vec<EngineUnderTest>, CliError> {
    selected_by("--engines", list)
}

/// [`selected`], with errors naming `flag` (the Python package's
/// `engines=`).
pub fn selected_by(flag: &str, list: Option<&str>) -> Result<Vec<EngineUnderTest>, CliError> {
    let chosen: Vec<Chosen> = match list {
        Some(list) => list
            .split(',')
            .map(|name| by_name(flag, name.trim()))
            .collect::<Result<_, _>>()?,
        None => ENGINES
            .iter()
            .filter(|e| e.role != Role::Reference)
            .map(|e| Chosen {
                entry: e,
                engine: (e.build)(),
            })
            .collect(),
    };
    chosen.into_iter().map(|c| compared(flag, c)).collect()
}

/// The engine called `name`, to be measured: refused where it is the
/// reference (or a mutant of it).
pub fn under_test(flag: &str, name: &str) -> Result<EngineUnderTest, CliError> {
    compared(flag, by_name(flag, name)?)
}

fn compared(flag: &str, c: Chosen) -> Result<EngineUnderTest, CliError> {
    match c.entry.role {
        Role::Compared(accuracy) => Ok(EngineUnderTest {
            engine: c.engine,
            accuracy,
        }),
        Role::Reference => Err(CliError::Input(format!(
            "{flag}: `{}` is the reference every engine is measured against, \
             and states no accuracy to judge it or a mutant of it by",
            c.engine.name()
        ))),
    }
}

/// An engine's plot colour, a mutant's that of its engine; names outside
/// the registry (none today) get a neutral purple.
pub fn color(name: &str) -> (u8, u8, u8) {
    let base = name.split('+').next().unwrap_or(name);
    entry(base).map_or((148, 103, 189), |e| e.color)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_entry_builds_the_engine_it_names() {
        for e in ENGINES {
            assert_eq!((e.build)().name(), e.name);
        }
    }

    #[test]
    fn there_is_one_reference_and_it_is_compares_reference() {
        let references: Vec<&str> = ENGINES
            .iter()
            .filter(|e| e.role == Role::Reference)
            .map(|e| e.name)
            .collect();
        assert_eq!(references, [compare::reference::name()]);
    }

    #[test]
    fn mutant_names_are_parsed_or_refused_by_name() {
        let m = by_name("--engine", "rapier+a*0.98+b*1.02").unwrap();
        assert_eq!(m.engine.name(), "rapier+a*0.98+b*1.02");
        assert_eq!(m.entry.name, "rapier");
        for (bad, needle) in [
            ("nope+a*2", "unknown engine `nope`"),
            ("rapier+q*2", "unknown parameter `q`"),
            ("rapier+a", "`a` is not PARAM*FACTOR"),
            ("rapier+a*-1", "factor `-1` must be a number > 0"),
            ("rapier+a*nan", "factor `nan`"),
        ] {
            let e = by_name("--engine", bad).err().expect(bad).to_string();
            assert!(e.contains(needle), "{bad}: {e}");
        }
    }

    #[test]
    fn names_and_colours_are_distinct() {
        for (i, a) in ENGINES.iter().enumerate() {
            for b in &ENGINES[i + 1..] {
                assert_ne!(a.name, b.name);
                assert_ne!(a.color, b.color, "{} and {}", a.name, b.name);
            }
        }
    }
}
