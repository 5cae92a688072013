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
    pub coefficients: Vec<Identified>,
    pub unseen: Vec<String>,
    /// What the parameters leave unexplained, in words.
    pub remaining: String,
    pub provenance: String,
}

/// One identified combination of a stored fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Identified {
    pub name: String,
    /// Its factor at dt → 0 (or at the fit's one step) and 95 % interval.
    pub factor: f64,
    pub interval: Option<[f64; 2]>,
    /// Whether it was extrapolated to dt → 0.
    pub extrapolated: bool,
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
    let (coefficients, finest, remaining) = if let Some(r) = v.get("refined") {
        let coefficients =
            coefficients(&r["coefficients"]).ok_or_else(|| bad("refined.coefficients"))?;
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
        let coefficients = coefficients(&f["identification"]["coefficients"])
            .ok_or_else(|| bad("fit.identification.coefficients"))?;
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

/// The combinations of a fit's `coefficients` array, with their factors,
/// intervals and whether each was extrapolated (a fit at one step has no
/// such field: not extrapolated); `None` where one lacks its fields.
fn coefficients(list: &Value) -> Option<Vec<Identified>> {
    let interval = |v: &Value| -> Option<[f64; 2]> {
        let a = v.as_array()?;
        Some([a.first()?.as_f64()?, a.get(1)?.as_f64()?])
    };
    list.as_array()?
        .iter()
        .map(|c| {
            Some(Identified {
                name: c["name"].as_str()?.to_string(),
                factor: c["factor"].as_f64()?,
                interval: interval(&c["interval"]),
                extrapolated: c["extrapolated"].as_bool().unwrap_or(false),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::fit::{of_engine, Outcome};
    use compare::fit::Options;
    use compare::mutant::Param;

    #[test]
    fn a_stored_fit_is_read_as_fit_wrote_it_and_anything_else_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let scenario = models::Scenario {
            duration: 2.0,
            ..models::builtin("sine").unwrap()
        };
        let engine = crate::engines::under_test("test", "rapier+m_h*1.02").unwrap();
        let options = Options {
            params: Param::ALL.to_vec(),
            window: 1.0,
            torque: true,
            max_iterations: compare::fit::DEFAULT_MAX_ITERATIONS,
        };
        let outcome = of_engine(&engine, &scenario, &options, true).unwrap();
        let Outcome::Refined(refined) = &outcome else {
            panic!("rapier states its order: a refined fit")
        };
        std::fs::write(
            dir.path().join("sine-rapier.json"),
            outcome.json("rapier+m_h*1.02"),
        )
        .unwrap();
        let fits = stored_fits(dir.path()).unwrap();
        assert_eq!(fits.len(), 1);
        let f = &fits[0];
        assert_eq!(
            (f.scenario.as_str(), f.subject.as_str()),
            ("sine", "rapier+m_h*1.02")
        );
        // The same combinations, in order, with the factors the fit made.
        assert_eq!(f.coefficients.len(), refined.coefficients.len());
        for (read, made) in f.coefficients.iter().zip(&refined.coefficients) {
            assert_eq!(
                (read.name.as_str(), read.factor, read.interval),
                (made.name, made.factor, made.interval)
            );
        }
        assert!(
            f.unseen.iter().any(|u| u.contains("split of the head")),
            "{:?}",
            f.unseen
        );
        // A file that is not a fit is named.
        std::fs::write(dir.path().join("other.json"), "{\"schema_version\": 2}").unwrap();
        let Err(e) = stored_fits(dir.path()) else {
            panic!("a file that is not a fit was read")
        };
        assert!(
            e.to_string().contains("other.json: not a stored fit"),
            "{e}"
        );
        // No directory: no fits, no error.
        assert!(stored_fits(&dir.path().join("none")).unwrap().is_empty());
    }
}
