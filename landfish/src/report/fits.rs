//! "Which landfish each engine is": the stored fits `cargo xtask fit`
//! leaves (one `landfish fit --json` per engine and open-loop built-in),
//! read, not run, so that the report's time does not grow with them.

use std::path::Path;

use serde_json::Value;

use crate::error::CliError;

/// One stored fit, as the report shows it.
pub struct StoredFit {
    pub scenario: String,
    pub subject: String,
    /// Per identified combination: its name, factor at dt → 0 (or at the
    /// fit's one step), 95 % interval and whether it was extrapolated.
    pub coefficients: Vec<(String, f64, Option<[f64; 2]>, bool)>,
    pub unseen: Vec<String>,
    /// What the parameters leave unexplained, in words.
    pub remaining: String,
    pub provenance: String,
}

/// The fits `landfish fit --json` wrote as `*.json` into `dir`, in file
/// name order; none where `dir` does not exist. A file that is not a fit
/// is an error naming it.
pub fn stored_fits(dir: &Path) -> Result<Vec<StoredFit>, CliError> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(Vec::new());
    };
    let mut files: Vec<_> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    files.iter().map(|f| read(f)).collect()
}

fn read(file: &Path) -> Result<StoredFit, CliError> {
    let bad = |what: &str| CliError::Input(format!("{}: not a stored fit: {what}", file.display()));
    let text = std::fs::read_to_string(file)
        .map_err(|e| CliError::Run(format!("cannot read {}: {e}", file.display())))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| bad(&e.to_string()))?;
    let number = |v: &Value| v.as_f64();
    let interval = |v: &Value| -> Option<[f64; 2]> {
        let a = v.as_array()?;
        Some([a.first()?.as_f64()?, a.get(1)?.as_f64()?])
    };
    let (coefficients, finest, remaining) = if let Some(r) = v.get("refined") {
        let coefficients = r["coefficients"]
            .as_array()
            .ok_or_else(|| bad("no refined.coefficients"))?
            .iter()
            .map(|c| {
                Some((
                    c["name"].as_str()?.to_string(),
                    number(&c["factor"])?,
                    interval(&c["interval"]),
                    c["extrapolated"].as_bool()?,
                ))
            })
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| bad("a coefficient without its fields"))?;
        let m = &r["remaining"];
        let remaining = if m["falls_like_step_error"] == true {
            format!(
                "explained down to its step error (left at dt → 0: {:.1e})",
                number(&m["at_zero_step"]).unwrap_or(f64::NAN)
            )
        } else {
            format!(
                "{:.1e} left that no parameter explains",
                number(&m["at_zero_step"]).unwrap_or(f64::NAN)
            )
        };
        (coefficients, &r["fits"][2], remaining)
    } else if let Some(f) = v.get("fit") {
        let coefficients = f["identification"]["coefficients"]
            .as_array()
            .ok_or_else(|| bad("no fit.identification.coefficients"))?
            .iter()
            .map(|c| {
                Some((
                    c["name"].as_str()?.to_string(),
                    number(&c["factor"])?,
                    interval(&c["interval"]),
                    false,
                ))
            })
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| bad("a coefficient without its fields"))?;
        let remaining = format!(
            "residual {:.1e} at one step",
            number(&f["residual"]["rms"]).unwrap_or(f64::NAN)
        );
        (coefficients, f, remaining)
    } else {
        return Err(bad("neither `fit` nor `refined`"));
    };
    let unseen = finest["identification"]["unseen"]
        .as_array()
        .ok_or_else(|| bad("no identification.unseen"))?
        .iter()
        .filter_map(|u| u["name"].as_str().map(str::to_string))
        .collect();
    let p = &v["provenance"];
    Ok(StoredFit {
        scenario: finest["scenario"].as_str().unwrap_or("?").to_string(),
        subject: v["subject"]
            .as_str()
            .ok_or_else(|| bad("no subject"))?
            .to_string(),
        coefficients,
        unseen,
        remaining,
        provenance: format!(
            "landfish {} (commit {}), run {}",
            p["landfish"].as_str().unwrap_or("?"),
            p["git_commit"].as_str().unwrap_or("unknown"),
            p["time"].as_str().unwrap_or("?"),
        ),
    })
}
