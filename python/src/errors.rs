//! The Python exceptions a call raises, each carrying the harness's one-line
//! message. The classes are defined in `landfish/_errors.py`, so that they
//! can derive from both the package's base and the built-in they refine:
//! - `InputError(LandfishError, ValueError)`: what the caller gave cannot be
//!   used (the CLI's exit 2);
//! - `RunError(LandfishError, RuntimeError)`: a run could not finish, e.g.
//!   an engine diverged (the CLI's exit 1).

use landfish::CliError;
use pyo3::PyErr;

pyo3::import_exception!(landfish._errors, InputError);
pyo3::import_exception!(landfish._errors, RunError);

/// The exception for a harness error.
pub fn to_py(e: CliError) -> PyErr {
    match e {
        CliError::Input(m) => InputError::new_err(m),
        // A verdict is a result, not an error: `compare` returns it, so
        // this arm only maps a run failure.
        CliError::Run(m) | CliError::GateFailed(m) | CliError::Inconclusive(m) => {
            RunError::new_err(m)
        }
    }
}

/// An input error with `message`.
pub fn input(message: impl Into<String>) -> PyErr {
    InputError::new_err(message.into())
}
