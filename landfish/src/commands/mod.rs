//! One module per `landfish` command.

pub mod calibrate;
pub mod compare;
pub mod converge;
pub mod export;
pub mod fit;
pub mod limits;
pub mod power;
pub mod report;
pub mod run;
pub mod scenario_args;
pub mod scenarios;
pub mod sweep;

use crate::error::CliError;

/// A comma-separated list of positive finite numbers given to `flag`; a bad
/// entry is named, with `unit` after "a positive number".
pub fn positive_list(flag: &str, list: &str, unit: &str) -> Result<Vec<f64>, CliError> {
    list.split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|d| d.is_finite() && *d > 0.0)
                .ok_or_else(|| {
                    CliError::Input(format!("{flag}: `{v}` is not a positive number{unit}"))
                })
        })
        .collect()
}
