//! The engines the CLI can run, by name.

use models::Engine;

use crate::error::CliError;

/// Every engine's name, in the order tables list them.
pub fn names() -> Vec<&'static str> {
    all().iter().map(|e| e.name()).collect()
}

/// Every engine the harness knows.
pub fn all() -> Vec<Box<dyn Engine>> {
    vec![
        Box::new(analytic::AdaptiveEngine::default()),
        Box::new(analytic::Rk4Engine),
        Box::new(rapier_model::RapierEngine::default()),
        Box::new(rapier_model::RapierImpulseEngine::default()),
        Box::new(mujoco_model::MujocoEngine::default()),
    ]
}

/// The engine called `name`, or an input error listing the known ones.
pub fn by_name(name: &str) -> Result<Box<dyn Engine>, CliError> {
    all().into_iter().find(|e| e.name() == name).ok_or_else(|| {
        CliError::Input(format!(
            "--engine: unknown engine `{name}` (known: {})",
            names().join(", ")
        ))
    })
}

/// The engines a comparison runs: those named in a comma-separated list, or
/// every engine but the reference.
pub fn selected(list: Option<&str>) -> Result<Vec<Box<dyn Engine>>, CliError> {
    match list {
        Some(list) => list.split(',').map(|name| by_name(name.trim())).collect(),
        None => Ok(all()
            .into_iter()
            .filter(|e| e.name() != REFERENCE)
            .collect()),
    }
}

/// The engine every other is measured against.
pub const REFERENCE: &str = "analytic-adaptive";
