//! "Which landfish each engine is": the stored `landfish fit --json`
//! outputs of `cargo xtask fit` (schema docs/schemas/fit.schema.json), a
//! row per scenario and engine.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{bail, Context, Result};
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
        let bad = |what: &str| format!("{}: {what}", file.display());
        let refined = fit
            .get("refined")
            .with_context(|| bad("not an engine's fit (no `refined`)"))?;
        let finest = &refined["fits"][2];
        let scenario = finest["scenario"]
            .as_str()
            .with_context(|| bad("no scenario"))?;
        let engine = fit["subject"].as_str().with_context(|| bad("no subject"))?;
        let combinations: Vec<String> = refined["coefficients"]
            .as_array()
            .with_context(|| bad("no coefficients"))?
            .iter()
            .map(|c| {
                let name = c["name"].as_str().unwrap_or("?");
                let factor = c["factor"].as_f64().unwrap_or(f64::NAN);
                let star = if c["extrapolated"] == true { "" } else { "*" };
                match c["interval"]
                    .as_array()
                    .map(|i| (i[0].as_f64(), i[1].as_f64()))
                {
                    Some((Some(lo), Some(hi))) => {
                        format!("{name} {factor:.6}{star} [{lo:.6}, {hi:.6}]")
                    }
                    _ => format!("{name} {factor:.6}{star}"),
                }
            })
            .collect();
        let unseen: Vec<String> = finest["identification"]["unseen"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|u| u["name"].as_str())
            .map(short_direction)
            .collect();
        let m = &refined["remaining"];
        let left = m["at_zero_step"].as_f64().unwrap_or(f64::NAN);
        let residual = if m["falls_like_step_error"] == true {
            format!("explained down to its step error ({left:.1e} left at dt → 0)")
        } else {
            format!("{left:.1e} left that does not fall with dt")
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
