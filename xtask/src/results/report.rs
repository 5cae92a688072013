//! Tables from the main job's `metrics.json` (its schema is
//! docs/schemas/metrics.schema.json): the agreement of every engine with
//! the reference at the report's step, and the detection power.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{bail, Context, Result};
use serde_json::Value;

use super::provenance;
use super::Input;

fn metrics(dir: &Path) -> Result<Value> {
    provenance::read_json(&dir.join("metrics.json"))
}

/// The engines of `rows`' `engines` maps, in order of first appearance.
fn engines<'a>(rows: impl Iterator<Item = &'a Value>, field: &str) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for row in rows {
        let found: Vec<String> = match &row[field] {
            Value::Object(map) => map.keys().cloned().collect(),
            Value::String(s) => vec![s.clone()],
            _ => Vec::new(),
        };
        for name in found {
            if !names.contains(&name) {
                names.push(name);
            }
        }
    }
    names
}

/// A table's header row and rule: the first column, then one per engine.
fn header(out: &mut String, first: &str, engines: &[impl AsRef<str>]) {
    let names: Vec<&str> = engines.iter().map(AsRef::as_ref).collect();
    let _ = writeln!(out, "| {first} | {} |", names.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(names.len()));
}

/// Max over the run of |ΔJ_LT|, |ΔJ_RW|, |Δθ| against the reference per
/// scenario and engine, with the largest lateral slip in open loop.
pub fn agreement(dir: &Path, input: &Input) -> Result<String> {
    let m = metrics(dir)?;
    let scenarios = m["scenarios"]
        .as_array()
        .context("metrics.json has no `scenarios`")?;
    let names = engines(scenarios.iter(), "engines");
    let mut out = provenance::line(input, &m["provenance"])?;
    header(&mut out, "scenario", &names);
    for s in scenarios {
        let name = s["name"].as_str().context("a scenario without a name")?;
        let open_loop = s["kind"] == "open_loop";
        let label = match (s["amplification"].as_f64(), s["duration"].as_f64()) {
            (Some(a), Some(d)) => format!("{name} ({d} s, A = {a:.1e})"),
            (None, Some(d)) => format!("{name} ({d} s)"),
            _ => name.to_string(),
        };
        let cells = names
            .iter()
            .map(|engine| {
                let e = &s["engines"][engine];
                if e.is_null() {
                    return Ok("—".to_string());
                }
                if let Some(failure) = e["failure"].as_str() {
                    return Ok(format!("failed: {failure}"));
                }
                let err = &e["max_abs_error"];
                let largest = ["j_lt", "j_rw", "theta"]
                    .iter()
                    .map(|q| err[q].as_f64())
                    .collect::<Option<Vec<f64>>>()
                    .with_context(|| {
                        format!("{name}, {engine}: no max_abs_error of J_LT, J_RW, θ")
                    })?
                    .into_iter()
                    .fold(0.0, f64::max);
                let slip = e["lateral_slip"]["max"].as_f64();
                Ok(match slip {
                    Some(slip) if open_loop && slip > 1e-12 => {
                        format!("{largest:.1e}, slip {slip:.1e}")
                    }
                    _ => format!("{largest:.1e}"),
                })
            })
            .collect::<Result<Vec<String>>>()?;
        let _ = writeln!(out, "| {label} | {} |", cells.join(" | "));
    }
    Ok(out)
}

/// The smallest relative error of each parameter, worse sign, that fails
/// some gate: per scenario and engine the range over the parameters, the
/// parameters above 1 % named.
pub fn power(dir: &Path, input: &Input) -> Result<String> {
    let m = metrics(dir)?;
    let searches = m["power"]
        .as_array()
        .context("metrics.json has no `power`: the report was run without --power")?;
    let names = engines(searches.iter(), "engine");
    let mut scenarios: Vec<&str> = Vec::new();
    for s in searches {
        let name = s["scenario"]
            .as_str()
            .context("a search without a scenario")?;
        if !scenarios.contains(&name) {
            scenarios.push(name);
        }
    }
    let mut out = provenance::line(input, &m["provenance"])?;
    header(&mut out, "scenario", &names);
    let mut evaluations = 0;
    let mut signs = 0;
    let mut at_floor = 0;
    // Searches that end with their failure close above a pass; runs made
    // before the searches recorded it carry no count.
    let mut bracketed: Option<u64> = None;
    // Runs made before mutants were judged on borrowed refinements first
    // carry no count of them.
    let mut borrowed: Option<u64> = None;
    // Every search judges the smallest factor first, so the smallest
    // factor any search records (failing or passing) is where they start.
    let floor = searches
        .iter()
        .flat_map(|s| s["params"].as_array().into_iter().flatten())
        .flat_map(|p| [&p["up"], &p["down"]])
        .flat_map(|side| [side["fails_at"].as_f64(), side["passes_at"].as_f64()])
        .flatten()
        .fold(f64::INFINITY, f64::min);
    if !floor.is_finite() {
        bail!("metrics.json's `power` judged no mutant");
    }
    for scenario in &scenarios {
        let mut cells = Vec::new();
        for engine in &names {
            let Some(s) = searches
                .iter()
                .find(|s| s["scenario"] == *scenario && s["engine"] == engine.as_str())
            else {
                cells.push("—".to_string());
                continue;
            };
            if let Some(why) = s["undefined"].as_str() {
                cells.push(format!("not searched: {why}"));
                continue;
            }
            let mut range = (f64::INFINITY, f64::NEG_INFINITY);
            let mut large = Vec::new();
            let mut undetectable = Vec::new();
            let mut unseen = Vec::new();
            let params = s["params"]
                .as_array()
                .with_context(|| format!("{scenario}, {engine}: no `params`"))?;
            for p in params {
                let param = p["param"]
                    .as_str()
                    .with_context(|| format!("{scenario}, {engine}: a search without a param"))?;
                if p["undetectable"] == true {
                    undetectable.push(param.to_string());
                    continue;
                }
                for sign in ["up", "down"] {
                    let side = &p[sign];
                    signs += 1;
                    evaluations += side["evaluations"].as_u64().with_context(|| {
                        format!("{scenario}, {engine}, {param} {sign}: no evaluation count")
                    })?;
                    if let Some(b) = side["borrowed"].as_u64() {
                        *borrowed.get_or_insert(0) += b;
                    }
                    if side["fails_at"].as_f64() == Some(floor) && side["passes_at"].is_null() {
                        at_floor += 1;
                    }
                    if let Some(b) = side["bracketed"].as_bool() {
                        *bracketed.get_or_insert(0) += u64::from(b);
                    }
                }
                match p["threshold"].as_f64() {
                    Some(t) => {
                        range = (range.0.min(t), range.1.max(t));
                        if t > 0.01 {
                            large.push(format!("{param} {}", percent(t)));
                        }
                    }
                    None => unseen.push(param.to_string()),
                }
            }
            let mut cell = if range.0 > range.1 {
                "none detected".to_string()
            } else if range.0 == range.1 {
                percent(range.0)
            } else {
                format!("{}–{}", number(range.0 * 100.0), percent(range.1))
            };
            if !large.is_empty() {
                let _ = write!(cell, " ({})", large.join(", "));
            }
            if !unseen.is_empty() {
                let _ = write!(
                    cell,
                    "; not caught up to the largest error searched: {}",
                    unseen.join(", ")
                );
            }
            if !undetectable.is_empty() {
                let _ = write!(cell, "; undetectable: {}", undetectable.join(", "));
            }
            cells.push(cell);
        }
        let _ = writeln!(out, "| {scenario} | {} |", cells.join(" | "));
    }
    let _ = write!(
        out,
        "\n{evaluations} mutant evaluations; {at_floor} of the {signs} searches (parameter \
         and sign) end at the smallest factor tried, {}",
        percent(floor)
    );
    let others = signs - at_floor;
    if let Some(bracketed) = bracketed.filter(|_| others > 0) {
        let _ = write!(
            out,
            "; {bracketed} of the other {others} end bracketed, a failure within the search's \
             closing bracket of a pass below it (the rest: the threshold's prediction failed, \
             or nothing up to the largest error failed)"
        );
    }
    out.push('.');
    if let Some(b) = borrowed {
        let _ = write!(
            out,
            " {b} of the evaluations failed on the unmutated engine's refinement, at one run \
             of the mutant."
        );
    }
    out.push('\n');
    Ok(out)
}

/// A relative error as a percentage: three decimals below 1 %, one above.
fn percent(fraction: f64) -> String {
    format!("{} %", number(fraction * 100.0))
}

fn number(x: f64) -> String {
    if x >= 1.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.3}")
    }
}

/// Each of the paper's claims and whether it holds on each engine.
pub fn claims(dir: &Path, input: &Input) -> Result<String> {
    let m = metrics(dir)?;
    let claims = m["claims"]
        .as_object()
        .context("metrics.json has no `claims`")?;
    let names: Vec<&String> = claims.keys().collect();
    let mut rows: Vec<(String, String)> = Vec::new();
    for list in claims.values() {
        for c in list.as_array().context("an engine's claims are a list")? {
            let id = c["id"]
                .as_str()
                .context("a claim without an id")?
                .to_string();
            if !rows.iter().any(|(i, _)| *i == id) {
                let text = c["claim"].as_str().unwrap_or("?").to_string();
                rows.push((id, text));
            }
        }
    }
    let mut out = provenance::line(input, &m["provenance"])?;
    header(&mut out, "claim (section)", &names);
    for (id, text) in &rows {
        let mut section = String::new();
        let cells: Vec<&str> = names
            .iter()
            .map(|engine| {
                let found = claims[*engine]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .find(|c| c["id"] == id.as_str());
                match found {
                    Some(c) => {
                        if let Some(s) = c["section"].as_str() {
                            section = s.to_string();
                        }
                        if c["holds"] == true {
                            "holds"
                        } else {
                            "**does not hold**"
                        }
                    }
                    None => "—",
                }
            })
            .collect();
        let _ = writeln!(out, "| {text} ({section}) | {} |", cells.join(" | "));
    }
    Ok(out)
}

/// The order of convergence in dt each engine's error is fitted to, per
/// scenario of the report's convergence studies, with the order between
/// each step and the one before it.
pub fn convergence(dir: &Path, input: &Input) -> Result<String> {
    let m = metrics(dir)?;
    let studies = m["convergence"]
        .as_object()
        .context("metrics.json has no `convergence`")?;
    let names = engines(
        studies
            .values()
            .flat_map(|s| s.as_array().into_iter().flatten()),
        "engine",
    );
    let mut out = provenance::line(input, &m["provenance"])?;
    header(&mut out, "scenario", &names);
    for (scenario, study) in studies {
        let cells: Vec<String> = names
            .iter()
            .map(|engine| {
                let e = study
                    .as_array()
                    .into_iter()
                    .flatten()
                    .find(|e| e["engine"] == engine.as_str());
                let Some(e) = e else {
                    return "—".to_string();
                };
                let points: Vec<&Value> = e["points"].as_array().into_iter().flatten().collect();
                let orders: Vec<String> = points
                    .iter()
                    .filter_map(|p| p["order"].as_f64())
                    .map(|o| format!("{o:.2}"))
                    .collect();
                let dts: Vec<f64> = points.iter().filter_map(|p| p["dt"].as_f64()).collect();
                let span = match (dts.first(), dts.last()) {
                    (Some(a), Some(b)) if !orders.is_empty() => {
                        format!(" (per step: {}, dt {a:.1e} to {b:.1e})", orders.join(", "))
                    }
                    _ => String::new(),
                };
                match e["fitted_order"].as_f64() {
                    Some(order) => format!("{order:.2}{span}"),
                    None => format!("not fitted{span}"),
                }
            })
            .collect();
        let _ = writeln!(out, "| {scenario} | {} |", cells.join(" | "));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn with_power(power: Value) -> Result<String> {
        let dir = tempfile::tempdir().unwrap();
        let metrics = json!({
            "provenance": {"git_commit": "0123456789", "git_dirty": "false",
                           "time": "t", "cpu": "c", "threads": 2},
            "power": power,
        });
        std::fs::write(dir.path().join("metrics.json"), metrics.to_string()).unwrap();
        super::power(dir.path(), &super::super::REPORT)
    }

    fn side(fails_at: f64, passes_at: Option<f64>, evaluations: u64) -> Value {
        json!({"fails_at": fails_at, "passes_at": passes_at, "evaluations": evaluations})
    }

    fn borrowed(fails_at: f64, evaluations: u64, borrowed: u64) -> Value {
        json!({"fails_at": fails_at, "passes_at": null, "evaluations": evaluations,
               "borrowed": borrowed})
    }

    #[test]
    fn the_power_table_counts_the_failures_on_borrowed_refinements_where_recorded() {
        let table = with_power(json!([{
            "scenario": "sine", "engine": "rapier", "undefined": null,
            "params": [
                {"param": "m_t", "threshold": 1e-4, "undetectable": false,
                 "up": borrowed(1e-4, 1, 1), "down": borrowed(1e-4, 2, 0)}
            ]
        }]))
        .unwrap();
        assert!(
            table.contains("3 mutant evaluations; 2 of the 2 searches (parameter and sign) end at the smallest factor tried, 0.010 %. 1 of the evaluations failed on the unmutated engine's refinement, at one run of the mutant.\n"),
            "{table}"
        );
    }

    #[test]
    fn the_power_table_counts_the_searches_that_end_bracketed_where_recorded() {
        let bracketed = |fails_at: f64, passes_at: Option<f64>, evaluations: u64, b: bool| {
            json!({"fails_at": fails_at, "passes_at": passes_at,
                   "evaluations": evaluations, "bracketed": b})
        };
        let table = with_power(json!([{
            "scenario": "sine", "engine": "mujoco", "undefined": null,
            "params": [
                {"param": "m_t", "threshold": 2e-3, "undetectable": false,
                 "up": bracketed(1e-4, None, 1, false),
                 "down": bracketed(2e-3, Some(1.8e-3), 4, true)},
                {"param": "b", "threshold": 3e-3, "undetectable": false,
                 "up": bracketed(3e-3, Some(1e-4), 6, false),
                 "down": bracketed(1e-4, None, 1, false)}
            ]
        }]))
        .unwrap();
        assert!(
            table.contains("2 of the 4 searches (parameter and sign) end at the smallest factor tried, 0.010 %; 1 of the other 2 end bracketed, a failure within the search's closing bracket of a pass below it (the rest:"),
            "{table}"
        );
    }

    #[test]
    fn the_power_table_counts_searches_and_floors_from_the_searches() {
        let table = with_power(json!([{
            "scenario": "sine", "engine": "rapier", "undefined": null,
            "params": [
                {"param": "m_t", "threshold": 1e-4, "undetectable": false,
                 "up": side(1e-4, None, 1), "down": side(1e-4, None, 1)},
                {"param": "b", "threshold": 0.03, "undetectable": false,
                 "up": side(0.03, Some(0.025), 4), "down": side(2e-3, Some(1.8e-3), 3)},
                {"param": "i_h", "threshold": null, "undetectable": true,
                 "up": null, "down": null}
            ]
        }]))
        .unwrap();
        assert!(
            table.contains("| sine | 0.010–3.0 % (b 3.0 %); undetectable: i_h |"),
            "{table}"
        );
        assert!(
            table.contains("9 mutant evaluations; 2 of the 4 searches (parameter and sign) end at the smallest factor tried, 0.010 %."),
            "{table}"
        );
        assert!(!table.contains("unmutated engine's refinement"), "{table}");
        let none = with_power(json!([])).unwrap_err();
        assert!(format!("{none:#}").contains("judged no mutant"), "{none:#}");
    }
}
