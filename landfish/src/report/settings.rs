//! The report's settings maps: the built-in sweeps `mujoco-settings` and
//! `rapier-settings` as `landfish sweep` stored them, read, not run (they
//! take minutes): per engine and scenario, cost against model error with
//! the Pareto front, and the sentences that answer what the maps were made
//! for, each number read from the stored rows.

use std::fmt::Write;
use std::path::Path;

use super::markup::{escape, figure};
use super::plots::{self, PlotError, SettingKind, SettingPoint};
use crate::engine_name;
use crate::error::CliError;
use crate::sweep::cells::SettingsFigures;
use crate::sweep::cells::{self, Header, Row, Status};

/// The built-in settings maps the report reads, each from `DIR/NAME/`.
pub const MAPS: [&str; 2] = ["mujoco-settings", "rapier-settings"];

/// How much cheaper (relative, in CPU time) a setting must be than the
/// default to count as cheaper: on the built-in map the settings whose
/// model error matches the default's to three digits on `sine` (damping
/// ratio, impratio, noslip iterations, solver tolerance and iterations,
/// solimp) spread their CPU time over 2.03e-2–2.07e-2 s/s (2 %), so 5 % is
/// past that noise.
const COST_RESOLUTION: f64 = 0.05;

/// One stored settings map.
pub struct StoredMap {
    pub name: String,
    pub header: Header,
    pub rows: Vec<Row>,
    /// What made it, from its `provenance.json`.
    pub provenance: String,
}

/// The maps `landfish sweep --spec NAME --out DIR/NAME` left in `dir`, or
/// where it ran sharded on Slurm (`contrib/slurm/sweep.sbatch NAME
/// DIR/NAME`, then `merge.sbatch DIR/NAME`), the merged one in
/// `DIR/NAME/merged`; a map not there is skipped, one that cannot be read
/// is an error naming its file.
pub fn stored_maps(dir: &Path) -> Result<Vec<StoredMap>, CliError> {
    let mut out = Vec::new();
    for name in MAPS {
        let Some(at) = [dir.join(name), dir.join(name).join("merged")]
            .into_iter()
            .find(|d| d.join("cells.json").exists())
        else {
            continue;
        };
        let file = at.join("cells.json");
        let bytes = std::fs::read(&file)
            .map_err(|e| CliError::Run(format!("cannot read {}: {e}", file.display())))?;
        let (header, rows) = cells::from_json(&bytes).map_err(|e| {
            CliError::Input(format!("{}: not a sweep's cells: {e}", file.display()))
        })?;
        if !header.settings_map || header.sweep != name {
            return Err(CliError::Input(format!(
                "{}: holds the sweep `{}`, not the settings map `{name}`",
                file.display(),
                header.sweep
            )));
        }
        let provenance = std::fs::read(at.join("provenance.json"))
            .ok()
            .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
            .and_then(|v| v["runs"].as_array().and_then(|r| r.first().cloned()))
            .map_or_else(|| "unknown".to_string(), |p| super::provenance_line(&p));
        out.push(StoredMap {
            name: name.to_string(),
            header,
            rows,
            provenance,
        });
    }
    Ok(out)
}

/// One finished row of a map.
struct Setting<'a> {
    engine: &'a str,
    scenario: String,
    f: &'a SettingsFigures,
}

impl Setting<'_> {
    /// The registry engine the name is a setting of.
    fn base(&self) -> &str {
        engine_name::base(self.engine)
    }
    fn kind(&self) -> SettingKind {
        kind(self.engine)
    }
}

fn kind(engine: &str) -> SettingKind {
    match engine_name::parse(engine) {
        Ok(p) if p.settings.is_empty() && p.mutations.is_empty() => SettingKind::Default,
        _ if engine == "mujoco[defaults]" => SettingKind::MujocoDefaults,
        _ => SettingKind::Other,
    }
}

fn is_mutant(engine: &str) -> bool {
    engine_name::parse(engine).is_ok_and(|p| !p.mutations.is_empty())
}

/// The scenario of a row: its `base` coordinate where the map has one.
fn scenario_of(header: &Header, row: &Row) -> String {
    header
        .axes
        .iter()
        .position(|a| a == models::sweep::BASE_AXIS)
        .and_then(|i| row.coordinates[i].as_str().map(str::to_string))
        .unwrap_or_else(|| header.sweep.clone())
}

fn settings_of(map: &StoredMap) -> Vec<Setting<'_>> {
    map.rows
        .iter()
        .filter(|r| r.status == Status::Ok)
        .filter_map(|r| {
            Some(Setting {
                engine: &r.engine,
                scenario: scenario_of(&map.header, r),
                f: r.settings.as_ref()?,
            })
        })
        .collect()
}

/// The (engine, scenario) groups of a map, in the order they first appear.
fn groups(settings: &[Setting]) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for s in settings {
        let key = (s.base().to_string(), s.scenario.clone());
        if !out.contains(&key) {
            out.push(key);
        }
    }
    out
}

/// Whether `p` is on the Pareto front of `all`: no other setting is at
/// most as costly and at most as far from the paper's model, and better
/// in one. Mutants and settings with no model error are never on it.
fn on_front(p: &Setting, all: &[&Setting]) -> bool {
    let Some(e) = p.f.model_error else {
        return false;
    };
    !all.iter().any(|q| {
        q.f.model_error.is_some_and(|qe| {
            q.f.cpu_cost <= p.f.cpu_cost && qe <= e && (q.f.cpu_cost < p.f.cpu_cost || qe < e)
        })
    })
}

fn stem(map: &str, engine: &str, scenario: &str) -> String {
    format!("{map}-{engine}-{scenario}")
}

/// Each map's figures: one per engine and scenario.
pub fn figures(maps: &[StoredMap]) -> Result<Vec<(String, String)>, PlotError> {
    let mut out = Vec::new();
    for map in maps {
        let settings = settings_of(map);
        for (engine, scenario) in groups(&settings) {
            let group = members(&settings, &engine, &scenario);
            let points: Vec<SettingPoint> = group
                .iter()
                .filter_map(|s| {
                    Some(SettingPoint {
                        cost: s.f.cpu_cost,
                        model_error: s.f.model_error?,
                        kind: s.kind(),
                        on_front: on_front(s, &group),
                    })
                })
                .collect();
            if points.is_empty() {
                continue;
            }
            let svg = plots::pareto(
                &format!("{engine} on {scenario}: cost against model error"),
                &points,
            )?;
            out.push((stem(&map.name, &engine, &scenario), svg));
        }
    }
    Ok(out)
}

/// The settings of one engine on one scenario, mutants left out.
fn members<'a>(settings: &'a [Setting<'a>], engine: &str, scenario: &str) -> Vec<&'a Setting<'a>> {
    settings
        .iter()
        .filter(|s| s.base() == engine && s.scenario == scenario && !is_mutant(s.engine))
        .collect()
}

fn sci(v: f64) -> String {
    format!("{v:.2e}")
}

fn model_error(f: &SettingsFigures) -> String {
    match f.model_error {
        Some(e) => format!("{} ± {}", sci(e), sci(f.model_error_uncertainty)),
        None => format!(
            "not extrapolated (ratio {:.2}, step error {})",
            f.refinement_ratio,
            sci(f.step_error)
        ),
    }
}

fn costs(f: &SettingsFigures) -> String {
    format!("{} ({})", sci(f.cpu_cost), sci(f.cost))
}

fn creep(f: &SettingsFigures) -> String {
    format!(
        "{}, {}, {} ({})",
        sci(f.creep[0]),
        sci(f.creep[1]),
        sci(f.creep[2]),
        if f.creep_falls {
            "falls"
        } else {
            "does not fall"
        }
    )
}

/// The "Settings maps" section.
pub fn section(h: &mut String, maps: &[StoredMap], figures: &[(String, String)]) {
    h.push_str("<h2 id=\"settings\">Settings maps</h2>\n");
    if maps.is_empty() {
        h.push_str("<p class=\"none\">No stored settings map: <code>landfish sweep --spec mujoco-settings --out target/landfish-settings/mujoco-settings</code> \
                    (and <code>rapier-settings</code>) makes them (docs/sweeps.md); the report reads them, it does not run them.</p>\n");
        return;
    }
    h.push_str("<p>Each engine setting on each scenario, measured as <code>compare</code> measures it: the model error is the trajectory \
                extrapolated to dt → 0 from dt, dt/2 and dt/4 (max |ΔJ_LT|, |ΔJ_RW|, |Δθ|, ± how much it moves when the steps are halved), \
                the creep the RMS lateral slip of the wheel (m/s) at dt, dt/2 and dt/4, \
                the cost the engine's own CPU time in the run at dt per simulated second (its wall time beside it, in brackets: \
                on a shared machine the wall time of settings that move the model error in its fourth digit at most varied twofold, their CPU time by 2 %). \
                The Pareto front joins the settings no other beats on both cost and model error.</p>\n");
    for map in maps {
        let _ = writeln!(
            h,
            "<h3>{}</h3>\n<p class=\"provenance\">Made by {}.</p>",
            escape(&map.name),
            escape(&map.provenance)
        );
        let settings = settings_of(map);
        answers(h, &settings);
        for (engine, scenario) in groups(&settings) {
            let group = members(&settings, &engine, &scenario);
            let _ = writeln!(
                h,
                "<h4>{} on {}</h4>\n<figure>{}<figcaption>Each setting's cost against its model error; lower left is better. \
                 The line joins the Pareto front; the triangle is the harness's default, the cross MuJoCo's own defaults. \
                 Settings that fell outside the asymptotic range, failed or diverged are not drawn (see every cell below).</figcaption></figure>",
                escape(&engine),
                escape(&scenario),
                figure(figures, &stem(&map.name, &engine, &scenario))
            );
            h.push_str("<table><tr><th>setting on the front</th><th>model error</th><th>step error at dt</th><th>CPU (wall) s per simulated s</th><th>creep at dt, dt/2, dt/4 (m/s)</th><th>shadow at dt</th></tr>\n");
            let mut front: Vec<&&Setting> = group.iter().filter(|s| on_front(s, &group)).collect();
            front.sort_by(|a, b| a.f.cpu_cost.total_cmp(&b.f.cpu_cost));
            for s in front {
                let _ = writeln!(
                    h,
                    "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    escape(s.engine),
                    model_error(s.f),
                    sci(s.f.step_error),
                    costs(s.f),
                    creep(s.f),
                    s.f.shadow.map_or("–".into(), sci)
                );
            }
            h.push_str("</table>\n");
        }
        every_cell(h, map);
    }
}

/// Every row, in a fold: the settings off the front, the failed ones with
/// their reason, the mutants with their check.
fn every_cell(h: &mut String, map: &StoredMap) {
    h.push_str("<details><summary>Every cell</summary><table><tr><th>engine</th><th>scenario</th><th>status</th><th>model error</th><th>check</th><th>CPU (wall) s per simulated s</th><th>creep at dt, dt/2, dt/4 (m/s)</th></tr>\n");
    for r in &map.rows {
        let scenario = scenario_of(&map.header, r);
        let cells = match &r.settings {
            Some(f) => format!(
                "<td>{}</td><td>{}</td><td>{}</td><td>{}</td>",
                model_error(f),
                match f.model_error_passed {
                    Some(true) => "passed",
                    Some(false) => "EXCEEDED",
                    None => "not judged",
                },
                costs(f),
                creep(f)
            ),
            None => format!("<td colspan=\"4\">{}</td>", escape(&r.detail)),
        };
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td>{cells}</tr>",
            escape(&r.engine),
            escape(&scenario),
            r.status.name()
        );
    }
    h.push_str("</table></details>\n");
}

/// The sentences the maps answer, per engine.
fn answers(h: &mut String, settings: &[Setting]) {
    let mut engines: Vec<&str> = Vec::new();
    for s in settings {
        if !engines.contains(&s.base()) {
            engines.push(s.base());
        }
    }
    let mut scenarios: Vec<&str> = Vec::new();
    for s in settings {
        if !scenarios.contains(&s.scenario.as_str()) {
            scenarios.push(&s.scenario);
        }
    }
    h.push_str("<ul>\n");
    for engine in engines {
        for line in answer_lines(settings, engine, &scenarios) {
            let _ = writeln!(h, "<li>{line}</li>");
        }
    }
    h.push_str("</ul>\n");
}

/// A setting with its mean cost over the scenarios (CPU s/s) and its model
/// error on each.
type Ranked<'a> = (&'a str, f64, Vec<f64>);

/// What one engine's settings say, as HTML sentences.
fn answer_lines(settings: &[Setting], engine: &str, scenarios: &[&str]) -> Vec<String> {
    let of = |name: &str, scenario: &str| {
        settings
            .iter()
            .find(|s| s.engine == name && s.scenario == scenario)
            .map(|s| s.f)
    };
    let mut names: Vec<&str> = Vec::new();
    for s in settings
        .iter()
        .filter(|s| s.base() == engine && !is_mutant(s.engine))
    {
        if !names.contains(&s.engine) {
            names.push(s.engine);
        }
    }
    let code = |n: &str| format!("<code>{}</code>", escape(n));
    let mut out = Vec::new();
    // MuJoCo's defaults against the paper's wheel.
    if let Some(d) = names
        .iter()
        .find(|n| kind(n) == SettingKind::MujocoDefaults)
    {
        let parts: Vec<String> = scenarios
            .iter()
            .filter_map(|sc| {
                let (f, base) = (of(d, sc)?, of(engine, sc)?);
                Some(format!(
                    "on {sc} model error {} (the default's {}), creep {} m/s at dt (the default's {})",
                    model_error(f),
                    model_error(base),
                    sci(f.creep[0]),
                    sci(base.creep[0])
                ))
            })
            .collect();
        if !parts.is_empty() {
            out.push(format!(
                "{} from the paper's wheel: {}.",
                code(d),
                parts.join("; ")
            ));
        }
    }
    // Mean cost over the scenarios, where a setting has a model error on all.
    let everywhere = |n: &str| -> Option<(f64, Vec<f64>)> {
        let fs: Vec<&SettingsFigures> = scenarios
            .iter()
            .map(|sc| of(n, sc))
            .collect::<Option<_>>()?;
        let errors: Vec<f64> = fs.iter().map(|f| f.model_error).collect::<Option<_>>()?;
        Some((
            fs.iter().map(|f| f.cpu_cost).sum::<f64>() / fs.len() as f64,
            errors,
        ))
    };
    let Some((base_cost, base_errors)) = everywhere(engine) else {
        return out;
    };
    let listed = |errors: &[f64]| {
        scenarios
            .iter()
            .zip(errors)
            .map(|(sc, e)| format!("{} on {sc}", sci(*e)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    // A setting that leaves every model error bit-identical to the
    // default's runs the default's motion; its cost differs by noise alone
    // and says nothing about the setting, so it is named, not ranked.
    let (same, differ): (Vec<Ranked>, Vec<Ranked>) = names
        .iter()
        .filter(|n| kind(n) != SettingKind::Default)
        .filter_map(|n| everywhere(n).map(|(c, e)| (*n, c, e)))
        .partition(|(_, _, e)| *e == base_errors);
    let no_worse: Vec<&Ranked> = differ
        .iter()
        .filter(|(_, _, e)| e.iter().zip(&base_errors).all(|(a, b)| a <= b))
        .collect();
    let cheapest = no_worse.iter().min_by(|a, b| a.1.total_cmp(&b.1));
    match cheapest {
        Some((n, c, e)) if *c < (1.0 - COST_RESOLUTION) * base_cost => out.push(format!(
            "Cheapest {engine} setting whose model error is no larger than the default's ({}) on every scenario: {} at {} s/s (CPU) against the default's {} ({:.2}×), model error {}.",
            listed(&base_errors),
            code(n),
            sci(*c),
            sci(base_cost),
            c / base_cost,
            listed(e)
        )),
        _ => out.push(format!(
            "No {engine} setting is both cheaper than the default ({} s/s, CPU, mean over the scenarios; cheaper by more than {:.0} %, the cost's noise) and no further from the paper's model on every scenario ({}){}.",
            sci(base_cost),
            COST_RESOLUTION * 100.0,
            listed(&base_errors),
            match cheapest {
                Some((n, c, e)) => format!(
                    "; the cheapest no further is {} at {} s/s ({:.2}×), model error {}",
                    code(n),
                    sci(*c),
                    c / base_cost,
                    listed(e)
                ),
                None => String::new(),
            }
        )),
    }
    if !same.is_empty() {
        out.push(format!(
            "These leave every model error bit-identical to the default's, so their cost is the default's up to noise: {}.",
            same.iter().map(|(n, c, _)| format!("{} ({} s/s)", code(n), sci(*c))).collect::<Vec<_>>().join(", ")
        ));
    }
    for sc in scenarios {
        let Some(base) = of(engine, sc) else { continue };
        let best = names
            .iter()
            .filter_map(|n| of(n, sc).map(|f| (*n, f)))
            .filter(|(_, f)| f.cpu_cost <= 2.0 * base.cpu_cost)
            .filter_map(|(n, f)| f.model_error.map(|e| (n, f, e)))
            .min_by(|a, b| a.2.total_cmp(&b.2));
        if let Some((n, f, e)) = best {
            out.push(format!(
                "Smallest {engine} model error on {sc} at no more than twice the default's cost ({} s/s): {} from {}, at {} s/s (the default's {}).",
                sci(base.cpu_cost),
                sci(e),
                code(n),
                sci(f.cpu_cost),
                model_error(base)
            ));
        }
    }
    // Creep against dt, for each setting of MuJoCo's friction rows and of
    // its contact's time constant.
    if engine == "mujoco" {
        let defaults = |sc: &str| of("mujoco[defaults]", sc);
        for n in names.iter().filter(|n| {
            kind(n) != SettingKind::Other
                || ["impratio=", "cone=", "timeconst"]
                    .iter()
                    .any(|k| n.contains(k))
        }) {
            for sc in scenarios {
                let Some(f) = of(n, sc) else { continue };
                // MuJoCo's own time constant is in seconds: under it the
                // creep cannot fall with dt.
                let in_seconds = (n.contains("defaults") || n.contains("timeconst="))
                    && !n.contains("timeconst_steps");
                let frictional = n.contains("impratio=") || n.contains("cone=");
                let what = match (f.creep_falls, in_seconds, frictional, defaults(sc)) {
                    (true, ..) => "falls with dt".to_string(),
                    (false, true, true, Some(d)) => format!(
                        "does not fall with dt: a floor set by the contact's time constant, fixed in seconds, whose level impratio and the cone move (<code>mujoco[defaults]</code>'s {} m/s)",
                        sci(d.creep[0])
                    ),
                    (false, true, ..) => {
                        "does not fall with dt: a floor set by the contact's time constant, fixed in seconds".to_string()
                    }
                    (false, false, true, _) => {
                        "is set by impratio or the cone rather than dt: it does not fall with dt".to_string()
                    }
                    (false, false, false, _) => "does not fall with dt".to_string(),
                };
                out.push(format!(
                    "{} on {sc}: creep {what}; {} m/s at dt, {} at dt/2, {} at dt/4.",
                    code(n),
                    sci(f.creep[0]),
                    sci(f.creep[1]),
                    sci(f.creep[2])
                ));
            }
        }
    }
    // Mutants: is a slightly wrong model at a setting still caught?
    for s in settings
        .iter()
        .filter(|s| s.base() == engine && is_mutant(s.engine))
    {
        let unmutated = s.engine.split_once('+').map_or(s.engine, |(a, _)| a);
        let group = members(settings, engine, &s.scenario);
        let front = group
            .iter()
            .find(|g| g.engine == unmutated)
            .is_some_and(|g| on_front(g, &group));
        let caught = match s.f.model_error_passed {
            Some(false) => "caught",
            Some(true) => "NOT caught",
            None => "not judged",
        };
        out.push(format!(
            "{} on {}: model error {} against the check's limit {}: {caught} ({} {} on the front there).",
            code(s.engine),
            s.scenario,
            model_error(s.f),
            s.f.model_error_limit.map_or("–".into(), sci),
            code(unmutated),
            if front { "is" } else { "is not" }
        ));
    }
    // rapier: model error or step error?
    if engine.starts_with("rapier") {
        for n in names.iter().filter(|n| kind(n) == SettingKind::Other) {
            let parts: Vec<String> = scenarios
                .iter()
                .filter_map(|sc| {
                    let (f, base) = (of(n, sc)?, of(engine, sc)?);
                    Some(format!(
                        "on {sc} model error {} (default {}), step error at dt {} (default {})",
                        model_error(f),
                        model_error(base),
                        sci(f.step_error),
                        sci(base.step_error)
                    ))
                })
                .collect();
            if !parts.is_empty() {
                out.push(format!("{}: {}.", code(n), parts.join("; ")));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{self, SweepEngines};

    /// A short map named as the built-in one, run on the real engines and
    /// stored as `landfish sweep` stores it.
    fn stored(dir: &Path) -> Vec<StoredMap> {
        let spec = r#"
            name = "mujoco-settings"
            base = ["sine", "heading-k5"]
            set = { duration = 1.0 }
            engines = ["mujoco", "mujoco[defaults]", "mujoco[substeps=2]", "mujoco[defaults,preload=1e4]", "mujoco[substeps=2]+m_h*1.02"]
        "#;
        let sweep = models::Sweep::from_toml(spec, "test").unwrap();
        let map: Vec<_> = sweep
            .engines
            .iter()
            .map(|n| crate::engines::under_test("test", n).unwrap())
            .collect();
        let reference = (crate::engines::reference().build)();
        let engines = SweepEngines {
            reference: reference.as_ref(),
            others: Vec::new(),
            map: &map,
        };
        let cells: Vec<&models::Cell> = sweep.cells.iter().collect();
        let rows: Vec<Row> = sweep::run_cells(&sweep, &cells, &engines, &|_| Ok(()))
            .unwrap()
            .into_iter()
            .flatten()
            .collect();
        let at = dir.join("mujoco-settings");
        std::fs::create_dir_all(&at).unwrap();
        sweep::write(&at, &sweep::header(&sweep, &engines), &rows).unwrap();
        stored_maps(dir).unwrap()
    }

    #[test]
    fn the_section_reads_a_stored_map_and_says_what_it_found() {
        let tmp = tempfile::tempdir().unwrap();
        let maps = stored(tmp.path());
        assert_eq!(maps.len(), 1);
        let figures = figures(&maps).unwrap();
        let stems: Vec<&str> = figures.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(
            stems,
            [
                "mujoco-settings-mujoco-sine",
                "mujoco-settings-mujoco-heading-k5"
            ]
        );
        let mut h = String::new();
        section(&mut h, &maps, &figures);
        for needle in [
            "<code>mujoco[defaults]</code> from the paper's wheel: on sine model error",
            "at no more than twice the default's cost",
            "<code>mujoco[defaults]</code> on sine: creep does not fall with dt: a floor",
            "<code>mujoco</code> on sine: creep falls with dt",
            "<code>mujoco[substeps=2]+m_h*1.02</code> on sine: model error",
            ": caught (",
            "cannot rest on the ground",
            "<th>setting on the front</th>",
        ] {
            assert!(h.contains(needle), "missing `{needle}` in:\n{h}");
        }
        // The mutant is never on the front: the front is of settings.
        let group_front = h
            .split("<th>setting on the front</th>")
            .nth(1)
            .and_then(|t| t.split("</table>").next())
            .unwrap();
        assert!(!group_front.contains("m_h*1.02"), "{group_front}");
    }

    #[test]
    fn another_sweep_where_a_map_should_be_is_refused_in_one_line() {
        let tmp = tempfile::tempdir().unwrap();
        let at = tmp.path().join("rapier-settings");
        std::fs::create_dir_all(&at).unwrap();
        std::fs::write(at.join("cells.json"), b"{\"rows\": 3}").unwrap();
        let e = stored_maps(tmp.path()).err().unwrap().to_string();
        assert!(
            e.contains("rapier-settings/cells.json: not a sweep's cells"),
            "{e}"
        );
        assert!(!e.contains('\n'), "{e}");
    }
}
