//! The engine registry: every engine the harness can run, each described
//! once — its name, what builds it, whether it is the reference or the
//! accuracy it is judged by, the settings its name may carry, and its
//! colour in plots. An engine cannot be compared without stating its
//! accuracy: [`Role::Compared`] requires it. Names are read by
//! [`crate::engine_name`].

use compare::mutant::{Mutant, Param};
use compare::EngineUnderTest;
use models::{Accuracy, Engine, Params, Scenario, Simulation};

use crate::engine_name::{self, Parsed};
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

/// The settings an engine's name may carry (`mujoco[impratio=10]`), and
/// what builds the engine under them.
#[derive(Clone, Copy)]
pub enum Settable {
    /// None: the analytic engines have no solver to set.
    Fixed,
    /// [`mujoco_model::Settings`], keys [`engine_name::MUJOCO_KEYS`].
    Mujoco(fn(mujoco_model::Settings) -> Box<dyn Engine>),
    /// [`rapier_model::SolverSettings`], keys [`engine_name::RAPIER_KEYS`].
    Rapier(fn(rapier_model::SolverSettings) -> Box<dyn Engine>),
}

/// One engine, described once.
#[derive(Clone, Copy)]
pub struct Entry {
    /// The name users select it by; equal to [`Engine::name`].
    pub name: &'static str,
    /// The engine at its default settings.
    pub build: fn() -> Box<dyn Engine>,
    pub role: Role,
    pub settable: Settable,
    /// Its colour in every plot (RGB).
    pub color: (u8, u8, u8),
}

/// Every engine, in the order tables list them.
pub const ENGINES: &[Entry] = &[
    Entry {
        name: "analytic-adaptive",
        build: || Box::new(analytic::AdaptiveEngine::default()),
        role: Role::Reference,
        settable: Settable::Fixed,
        color: (0, 0, 0),
    },
    Entry {
        name: "analytic",
        build: || Box::new(analytic::Rk4Engine),
        role: Role::Compared(analytic::RK4_ACCURACY),
        settable: Settable::Fixed,
        color: (31, 119, 180),
    },
    Entry {
        name: "rapier",
        build: || Box::new(rapier_model::RapierEngine::default()),
        role: Role::Compared(rapier_model::MULTIBODY_ACCURACY),
        settable: Settable::Rapier(|settings| {
            Box::new(rapier_model::RapierEngine {
                settings,
                ..Default::default()
            })
        }),
        color: (214, 39, 40),
    },
    Entry {
        name: "rapier-impulse",
        build: || Box::new(rapier_model::RapierImpulseEngine::default()),
        role: Role::Compared(rapier_model::IMPULSE_ACCURACY),
        settable: Settable::Rapier(|settings| {
            Box::new(rapier_model::RapierImpulseEngine { settings })
        }),
        color: (255, 127, 14),
    },
    Entry {
        name: "mujoco",
        build: || Box::new(mujoco_model::MujocoEngine::default()),
        role: Role::Compared(mujoco_model::ACCURACY),
        settable: Settable::Mujoco(|settings| Box::new(mujoco_model::MujocoEngine { settings })),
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

/// An engine chosen by name: a registry entry, optionally under settings
/// (`ENGINE[KEY=VALUE,…]`, e.g. `mujoco[impratio=10]`), optionally a
/// mutant (`+PARAM*FACTOR[+PARAM*FACTOR…]`, e.g. `rapier+i_h*1.02`, which
/// runs ENGINE with those parameters scaled). Either way it keeps its
/// entry's role, and so the accuracy the entry states at its defaults;
/// its name is the canonical one ([`crate::engine_name`]).
pub struct Chosen {
    pub entry: &'static Entry,
    pub engine: Box<dyn Engine>,
}

/// The engine called `name`, or an input error naming `flag` and what is
/// wrong with the name, on one line.
pub fn by_name(flag: &str, name: &str) -> Result<Chosen, CliError> {
    let bad = |why: String| CliError::Input(format!("{flag}: `{}`: {why}", name.trim()));
    let parsed = engine_name::parse(name).map_err(bad)?;
    let entry = entry(parsed.base).ok_or_else(|| {
        CliError::Input(format!(
            "{flag}: unknown engine `{}` (known: {}; a mutant is ENGINE+PARAM*FACTOR, settings ENGINE[KEY=VALUE,…])",
            parsed.base,
            names().join(", ")
        ))
    })?;
    let (engine, settings) = configured(entry, &parsed).map_err(bad)?;
    let canonical = parsed.canonical(&settings);
    let scales: Vec<(Param, f64)> = parsed
        .mutations
        .iter()
        .map(|m| (m.param, m.scale))
        .collect();
    let engine: Box<dyn Engine> = if !scales.is_empty() {
        Box::new(Mutant::new(engine, scales, Some(canonical)))
    } else if !settings.is_empty() {
        Box::new(Named {
            inner: engine,
            name: canonical,
        })
    } else {
        engine
    };
    Ok(Chosen { entry, engine })
}

/// The entry's engine under the parsed settings, and those settings in
/// canonical form; the message names the key and the engine.
fn configured(entry: &Entry, parsed: &Parsed) -> Result<(Box<dyn Engine>, Vec<String>), String> {
    if parsed.settings.is_empty() {
        return Ok(((entry.build)(), Vec::new()));
    }
    match entry.settable {
        Settable::Fixed => {
            let takes: Vec<&str> = ENGINES
                .iter()
                .filter(|e| !matches!(e.settable, Settable::Fixed))
                .map(|e| e.name)
                .collect();
            let what = if entry.role == Role::Reference {
                "is the reference and takes no settings"
            } else {
                "takes no settings"
            };
            Err(format!(
                "{} {what} (`{}` given); only {} do",
                entry.name,
                parsed.settings[0].key,
                takes.join(", ")
            ))
        }
        Settable::Mujoco(build) => {
            let (settings, canonical) = engine_name::mujoco_settings(
                entry.name,
                mujoco_model::Settings::default(),
                &parsed.settings,
            )?;
            Ok((build(settings), canonical))
        }
        Settable::Rapier(build) => {
            let (settings, canonical) = engine_name::rapier_settings(entry.name, &parsed.settings)?;
            Ok((build(settings), canonical))
        }
    }
}

/// An engine under settings its name states: the engine itself, under that
/// name, so that tables, files and JSON tell it from the defaults.
struct Named {
    inner: Box<dyn Engine>,
    name: String,
}

impl Engine for Named {
    fn name(&self) -> &str {
        &self.name
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, models::EngineError> {
        self.inner.start(scenario)
    }

    fn model_params(&self, scenario: &Scenario) -> Params {
        self.inner.model_params(scenario)
    }
}

/// The MuJoCo settings the name `name` states (`mujoco` or
/// `mujoco[KEY=VALUE,…]`): what `export-mjcf --engine` writes. Any other
/// engine, and a mutant (whose scaled parameters belong in the scenario),
/// is refused naming `flag`.
pub fn mujoco_settings(flag: &str, name: &str) -> Result<mujoco_model::Settings, CliError> {
    let bad = |why: String| CliError::Input(format!("{flag}: `{}`: {why}", name.trim()));
    let parsed = engine_name::parse(name).map_err(bad)?;
    let entry = entry(parsed.base).filter(|e| matches!(e.settable, Settable::Mujoco(_)));
    let Some(entry) = entry else {
        return Err(bad(
            "the file is MuJoCo's model: name `mujoco`, with settings if any".to_string(),
        ));
    };
    if !parsed.mutations.is_empty() {
        return Err(bad(
            "a mutant's scaled parameters belong in the scenario (--scenario)".to_string(),
        ));
    }
    engine_name::mujoco_settings(
        entry.name,
        mujoco_model::Settings::default(),
        &parsed.settings,
    )
    .map(|(settings, _)| settings)
    .map_err(bad)
}

/// The names in `list`, split at its top-level commas; the message, naming
/// `flag`, where a bracket is unbalanced.
pub fn split(flag: &str, list: &str) -> Result<Vec<String>, CliError> {
    engine_name::split_list(list)
        .map(|names| names.into_iter().map(str::to_string).collect())
        .map_err(|why| CliError::Input(format!("{flag}: {why}")))
}

/// The engines a comparison measures: those named in a comma-separated
/// list, or every engine but the reference. The reference cannot be
/// measured against itself, and states no accuracy to judge a mutant of it
/// by.
pub fn selected(list: Option<&str>) -> Result<Vec<EngineUnderTest>, CliError> {
    selected_by("--engines", list)
}

/// [`selected`], with errors naming `flag`.
pub fn selected_by(flag: &str, list: Option<&str>) -> Result<Vec<EngineUnderTest>, CliError> {
    match list {
        Some(list) => selected_names(flag, &split(flag, list)?),
        None => selected_names(flag, &[]),
    }
}

/// The engines called `names` (every engine but the reference where there
/// are none), with errors naming `flag` (the Python package's `engines=`).
pub fn selected_names(flag: &str, names: &[String]) -> Result<Vec<EngineUnderTest>, CliError> {
    let chosen: Vec<Chosen> = match names {
        [_, ..] => names
            .iter()
            .map(|name| by_name(flag, name))
            .collect::<Result<_, _>>()?,
        [] => ENGINES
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
    entry(engine_name::base(name)).map_or((148, 103, 189), |e| e.color)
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
    fn settings_make_an_engine_of_their_own_name() {
        let m = by_name("--engines", "mujoco[cone=pyramidal, impratio=10.0]").unwrap();
        assert_eq!(m.engine.name(), "mujoco[impratio=10,cone=pyramidal]");
        assert_eq!(m.entry.name, "mujoco");
        let r = by_name("--engines", "rapier[substeps=8]+m_h*1e+0").unwrap();
        assert_eq!(r.engine.name(), "rapier[substeps=8]+m_h*1e+0");
        assert_eq!(
            color("rapier[substeps=8]+m_h*1e+0"),
            entry("rapier").unwrap().color
        );
        let plain = by_name("--engines", "mujoco[]").unwrap();
        assert_eq!(plain.engine.name(), "mujoco");
        let names: Vec<String> = selected(Some("mujoco[impratio=10,cone=pyramidal],rapier"))
            .unwrap()
            .iter()
            .map(|e| e.engine.name().to_string())
            .collect();
        assert_eq!(names, ["mujoco[impratio=10,cone=pyramidal]", "rapier"]);
        for (bad, needle) in [
            (
                "analytic[substeps=2]",
                "analytic takes no settings (`substeps` given)",
            ),
            (
                "analytic-adaptive[substeps=2]",
                "analytic-adaptive is the reference and takes no settings",
            ),
            (
                "rapier-impulse[impratio=1]",
                "rapier-impulse has no setting `impratio`",
            ),
        ] {
            let e = by_name("--engine", bad).err().expect(bad).to_string();
            assert!(e.contains(needle), "{bad}: {e}");
        }
        let s = mujoco_settings("--engine", "mujoco[cone=pyramidal]").unwrap();
        assert_eq!(s.cone, mujoco_model::Cone::Pyramidal);
        for bad in ["rapier", "mujoco+m_h*2", "analytic[x=1]"] {
            assert!(mujoco_settings("--engine", bad).is_err(), "{bad}");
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
