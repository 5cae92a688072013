//! How a command fails, and the exit code each failure gives.

use compare::CompareError;
use models::{EngineError, ModelError};

/// A failed command. Its message is always one line.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The user's input cannot be used (exit 2).
    #[error("{0}")]
    Input(String),
    /// A run could not finish, e.g. an engine diverged (exit 1).
    #[error("{0}")]
    Run(String),
    /// Everything ran but an engine's landfish is not the paper's, or a run
    /// failed (exit 3).
    #[error("{0}")]
    GateFailed(String),
    /// Everything ran, nothing disagreed, but some engine could not be
    /// judged: no check that could fail was made (exit 4).
    #[error("{0}")]
    Inconclusive(String),
}

impl CliError {
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Run(_) => 1,
            CliError::Input(_) => 2,
            CliError::GateFailed(_) => 3,
            CliError::Inconclusive(_) => 4,
        }
    }
}

impl From<ModelError> for CliError {
    fn from(e: ModelError) -> Self {
        CliError::Input(e.to_string())
    }
}

impl From<EngineError> for CliError {
    fn from(e: EngineError) -> Self {
        CliError::Run(e.to_string())
    }
}

/// A measurement's error in the CLI's terms: a study's steps come from
/// `--dts`, so that is the flag a bad step is blamed on.
impl From<CompareError> for CliError {
    fn from(e: CompareError) -> Self {
        match e {
            CompareError::Scenario(e) => e.into(),
            CompareError::Steps(reason) => CliError::Input(format!("--dts: {reason}")),
            CompareError::Window(reason) => CliError::Input(format!("--window: {reason}")),
            e @ CompareError::LikeStep { .. } => CliError::Input(format!("--like: {e}")),
            e @ CompareError::LikeRun { .. } => CliError::Run(format!("--like: {e}")),
            e @ (CompareError::Reference { .. }
            | CompareError::Storage(_)
            | CompareError::Fit(_)) => CliError::Run(e.to_string()),
        }
    }
}
