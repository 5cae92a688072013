//! How a measurement fails. Messages are one line and name what is wrong
//! in the terms of the measurement, not of any front end's options.

use models::{EngineError, ModelError};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompareError {
    /// A scenario, or one derived for a study, is not valid.
    #[error(transparent)]
    Scenario(#[from] ModelError),
    /// A study's list of steps cannot be used.
    #[error("{0}")]
    Steps(String),
    /// A shadow window that is not a whole number of samples.
    #[error("{0}")]
    Window(String),
    /// A run could not be kept on disk or read back ([`crate::store`]).
    #[error("{0}")]
    Storage(String),
    /// The reference run failed: nothing can be measured without it.
    #[error("{scenario}: the reference run failed: {source}")]
    Reference {
        scenario: String,
        source: EngineError,
    },
}
