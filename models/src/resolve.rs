//! A scenario by the name a user gives it: a built-in, one of the paper's
//! family drawn at random (`family-KIND-SEED`), or a TOML file. Kept out of
//! `scenario`: resolving a name needs `family`, which builds on `scenario`.

use std::path::Path;

use crate::error::ModelError;
use crate::family;
use crate::scenario::{builtin, builtin_names, Scenario};

impl Scenario {
    /// A built-in name, or else a path to a TOML file.
    pub fn resolve(name_or_path: &str) -> Result<Scenario, ModelError> {
        let path = Path::new(name_or_path);
        if let Some(scenario) = builtin(name_or_path).or_else(|| family::named(name_or_path)) {
            if path.exists() {
                return Err(ModelError::invalid(
                    "scenario",
                    format!(
                        "`{name_or_path}` is both a built-in and a file here; \
                         write ./{name_or_path} for the file"
                    ),
                ));
            }
            return Ok(scenario);
        }
        if path.exists() {
            return Scenario::from_file(path);
        }
        Err(ModelError::UnknownScenario(
            name_or_path.to_string(),
            builtin_names().join(", "),
        ))
    }
}
