//! The engine registry: every engine the harness can run, each described
//! once — its name, what builds it, whether it is the reference or the
//! accuracy it is judged by, and its colour in plots. An engine cannot be
//! compared without stating its accuracy: [`Role::Compared`] requires it.

use compare::EngineUnderTest;
use models::{Accuracy, Engine};

use crate::error::CliError;

/// What an engine is to the comparison.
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

/// The engine called `name`, or an input error naming `flag` and listing
/// the known engines.
pub fn by_name(flag: &str, name: &str) -> Result<&'static Entry, CliError> {
    entry(name).ok_or_else(|| {
        CliError::Input(format!(
            "{flag}: unknown engine `{name}` (known: {})",
            names().join(", ")
        ))
    })
}

/// The engines a comparison measures: those named in a comma-separated
/// list, or every engine but the reference. The reference itself cannot be
/// measured against itself.
pub fn selected(list: Option<&str>) -> Result<Vec<EngineUnderTest>, CliError> {
    let entries: Vec<&Entry> = match list {
        Some(list) => list
            .split(',')
            .map(|name| by_name("--engines", name.trim()))
            .collect::<Result<_, _>>()?,
        None => ENGINES
            .iter()
            .filter(|e| e.role != Role::Reference)
            .collect(),
    };
    entries
        .into_iter()
        .map(|e| match e.role {
            Role::Compared(accuracy) => Ok(EngineUnderTest {
                engine: (e.build)(),
                accuracy,
            }),
            Role::Reference => Err(CliError::Input(format!(
                "--engines: `{}` is the reference every engine is measured against",
                e.name
            ))),
        })
        .collect()
}

/// An engine's plot colour; engines outside the registry (none today) get
/// a neutral purple.
pub fn color(name: &str) -> (u8, u8, u8) {
    entry(name).map_or((148, 103, 189), |e| e.color)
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
    fn names_and_colours_are_distinct() {
        for (i, a) in ENGINES.iter().enumerate() {
            for b in &ENGINES[i + 1..] {
                assert_ne!(a.name, b.name);
                assert_ne!(a.color, b.color, "{} and {}", a.name, b.name);
            }
        }
    }
}
