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
    /// A fit that cannot be made or did not converge ([`crate::fit`]).
    #[error("{0}")]
    Fit(String),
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
    /// A trajectory is judged like an engine, which needs the scenario at
    /// twice its step, and the scenario has no such step.
    #[error("judged like {engine}: the scenario cannot be run at twice its step ({dt} s), which the engine's figures are measured at: {why}")]
    LikeStep {
        engine: String,
        dt: f64,
        why: String,
    },
    /// The engine a trajectory is judged like gave nothing to judge it by.
    #[error("judged like {engine}: {engine} at twice the step ({dt} s): {why}, so there is no figure to judge the trajectory by")]
    LikeRun {
        engine: String,
        dt: f64,
        why: String,
    },
}
