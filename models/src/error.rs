//! Errors a user can cause: every message is one line that names the field
//! or value at fault.

use std::path::PathBuf;

/// A scenario, parameter set or option that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A value that parsed but is not allowed, e.g. `params.m_t: -1 must be finite and > 0`.
    #[error("{field}: {reason}")]
    Invalid { field: String, reason: String },
    /// A scenario file that could not be read.
    #[error("{path}: cannot read scenario file: {reason}", path = path.display())]
    Read { path: PathBuf, reason: String },
    /// A scenario that is not valid TOML or does not follow the schema.
    #[error("{origin}: {reason}")]
    Parse { origin: String, reason: String },
    /// A scenario argument that is neither a built-in name nor a file.
    #[error("scenario `{0}`: no built-in of that name and no such file (built-ins: {1})")]
    UnknownScenario(String, String),
}

impl ModelError {
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        ModelError::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// A value as short as it reads: plain for ordinary magnitudes, scientific
/// where plain would print dozens of digits (1e300 has 301, a subnormal
/// 5e-324 has 324), so that every message stays one short line.
pub fn readable(value: f64) -> String {
    if value == 0.0 || !value.is_finite() || (1e-4..1e6).contains(&value.abs()) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}
