//! "Which landfish each engine is": the stored `landfish fit --json`
//! outputs of `cargo xtask fit` (schema docs/schemas/fit.schema.json), a
//! row per scenario and engine.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use serde_json::Value;

use super::provenance;
use super::Input;

pub fn table(dir: &Path, input: &Input) -> Result<String> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("{} holds no stored fit", dir.display());
    }
    let fits: Vec<Value> = files
        .iter()
        .map(|f| provenance::read_json(f))
        .collect::<Result<_>>()?;
    // One line of provenance for the table where the fits share a commit.
    let mut out = provenance::line(input, &fits[0]["provenance"])?;
    if fits
        .iter()
        .any(|f| f["provenance"]["git_commit"] != fits[0]["provenance"]["git_commit"])
    {
        bail!("the stored fits were made at different commits: store one `cargo xtask fit`");
    }
    let _ = writeln!(
        out,
        "| scenario | engine | identified combinations (factor [95 % interval]; * not extrapolated) | unseen | residual |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|");
    for (file, fit) in files.iter().zip(&fits) {
        let bad = |what: &str| anyhow!("{}: not a stored engine fit: {what}", file.display());
        let refined = fit.get("refined").ok_or_else(|| bad("no `refined`"))?;
        // The fits at dt, dt/2 and dt/4, finest last.
        let finest = match refined["fits"].as_array().map(Vec::as_slice) {
            Some([_, _, finest]) => finest,
            _ => return Err(bad("`refined.fits` is not three fits")),
        };
        let scenario = finest["scenario"]
            .as_str()
            .ok_or_else(|| bad("no scenario"))?;
        let engine = fit["subject"].as_str().ok_or_else(|| bad("no subject"))?;
        let combinations = refined["coefficients"]
            .as_array()
            .ok_or_else(|| bad("no coefficients"))?
            .iter()
            .map(|c| {
                let name = c["name"]
                    .as_str()
                    .ok_or_else(|| bad("a combination without a name"))?;
                let factor = c["factor"]
                    .as_f64()
                    .ok_or_else(|| bad(&format!("{name} has no factor")))?;
                let star = match c["extrapolated"].as_bool() {
                    Some(true) => "",
                    Some(false) => "*",
                    None => {
                        return Err(bad(&format!(
                            "{name} does not say whether it was extrapolated"
                        )))
                    }
                };
                let numbers: Option<Vec<f64>> = c["interval"]
                    .as_array()
                    .map(|i| i.iter().filter_map(Value::as_f64).collect());
                Ok(match (numbers.as_deref(), c["interval"].is_null()) {
                    (Some([lo, hi]), _) => format!("{name} {factor:.6}{star} [{lo:.6}, {hi:.6}]"),
                    (None, true) => format!("{name} {factor:.6}{star} (no interval)"),
                    _ => return Err(bad(&format!("{name}'s interval is not two numbers"))),
                })
            })
            .collect::<Result<Vec<String>>>()?;
        let unseen = finest["identification"]["unseen"]
            .as_array()
            .ok_or_else(|| bad("no identification.unseen"))?
            .iter()
            .map(|u| u["name"].as_str().map(short_direction))
            .collect::<Option<Vec<String>>>()
            .ok_or_else(|| bad("an unseen direction without a name"))?;
        let m = &refined["remaining"];
        let left = m["at_zero_step"]
            .as_f64()
            .ok_or_else(|| bad("no remaining.at_zero_step"))?;
        let residual = match m["falls_like_step_error"].as_bool() {
            // The words of the report's "which landfish each engine is".
            Some(true) => format!("explained down to its step error (left at dt → 0: {left:.1e})"),
            Some(false) => format!("{left:.1e} left that no parameter explains"),
            None => return Err(bad("no remaining.falls_like_step_error")),
        };
        let _ = writeln!(
            out,
            "| {scenario} | {engine} | {} | {} | {residual} |",
            combinations.join("; "),
            unseen.join("; ")
        );
    }
    Ok(out)
}

/// A derived direction's name up to its explanation ("the mass scale …
/// at fixed …: why" is named by what precedes " at fixed").
fn short_direction(name: &str) -> String {
    name.split(" at fixed").next().unwrap_or(name).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn stored(fit: &Value) -> Result<String> {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("sine-rapier.json"), fit.to_string()).unwrap();
        table(dir.path(), &super::super::FITS)
    }

    fn fit(interval: Value) -> Value {
        let one = json!({"scenario": "sine", "identification": {"unseen": [
            {"name": "the split of the head between m_h and b at fixed m_t + m_h: why"}
        ]}});
        json!({
            "provenance": {"git_commit": "0123456789", "git_dirty": "false",
                           "time": "t", "cpu": "c", "threads": 2},
            "subject": "rapier",
            "refined": {
                "fits": [one, one, one],
                "coefficients": [{"name": "a", "factor": 1.0, "extrapolated": true,
                                  "interval": interval}],
                "remaining": {"at_zero_step": 0.0, "falls_like_step_error": true}
            }
        })
    }

    #[test]
    fn a_stored_fit_is_a_row_and_a_malformed_one_an_error_naming_it() {
        let row = stored(&fit(json!([0.9, 1.1]))).unwrap();
        assert!(
            row.contains("| sine | rapier | a 1.000000 [0.900000, 1.100000] | the split of the head between m_h and b | explained"),
            "{row}"
        );
        let short = stored(&fit(json!([0.9]))).unwrap_err();
        assert!(
            format!("{short:#}").contains("a's interval is not two numbers"),
            "{short:#}"
        );
        let mut two = fit(json!(null));
        two["refined"]["fits"] = json!([{}, {}]);
        let e = stored(&two).unwrap_err();
        assert!(format!("{e:#}").contains("not three fits"), "{e:#}");
    }
}
