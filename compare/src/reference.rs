//! The reference every engine is measured against: the paper's reduced
//! equations integrated by DOP853 at rtol = atol = 1e-12
//! ([`analytic::AdaptiveEngine`]). The only engine this crate knows.

use models::{Scenario, Trajectory};

use crate::error::CompareError;
use crate::store::{self, Kept, Storage};

/// The reference engine.
pub fn engine() -> analytic::AdaptiveEngine {
    analytic::AdaptiveEngine::default()
}

/// The reference engine's name.
pub fn name() -> &'static str {
    analytic::AdaptiveEngine::NAME
}

/// The reference run of `scenario`, kept as `storage` says.
pub fn record(scenario: &Scenario, storage: Storage) -> Result<Kept, CompareError> {
    store::record(&engine(), scenario, storage)?.map_err(|source| CompareError::Reference {
        scenario: scenario.name.clone(),
        source,
    })
}

/// The reference run of `scenario`.
pub fn run(scenario: &Scenario) -> Result<Trajectory, CompareError> {
    models::run(&engine(), scenario).map_err(|source| CompareError::Reference {
        scenario: scenario.name.clone(),
        source,
    })
}
