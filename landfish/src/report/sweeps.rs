//! The report's sweep sections: the gait map and the two-step design map,
//! run on small grids (the built-ins `gaits-small` and
//! `two-step-design-small`) so that the report stays quick; `landfish
//! sweep` runs the full ones.

use std::fmt::Write;

use models::Sweep;
use rayon::prelude::*;

use super::markup::escape;
use super::plots::{self, Heatmap, PlotError};
use crate::error::CliError;
use crate::sweep::cells::{Header, Row, Status};
use crate::sweep::{self, SweepEngines};

/// The sweeps the report runs: the gait map and the two-step design map.
pub const SWEEPS: [&str; 2] = ["gaits-small", "two-step-design-small"];
/// |φ̇| (rad/s) below which the hinge counts as at rest: the threshold the
/// claims use.
const AT_REST: f64 = compare::claims::ALPHA_AT_REST;

/// One sweep's rows.
pub struct SweepResult {
    pub sweep: Sweep,
    pub header: Header,
    pub rows: Vec<Row>,
}

/// How many cells the report's sweeps have, for the progress bar.
pub fn cell_count() -> usize {
    SWEEPS
        .iter()
        .map(|n| {
            Sweep::resolve(n)
                .expect("built-in sweeps resolve")
                .cells
                .len()
        })
        .sum()
}

/// Runs the report's sweeps on `engines`, ticking `tick` once a cell.
pub fn run(engines: &SweepEngines, tick: &(dyn Fn() + Sync)) -> Result<Vec<SweepResult>, CliError> {
    SWEEPS
        .par_iter()
        .map(|name| {
            let sweep = Sweep::resolve(name)?;
            let cells: Vec<&models::Cell> = sweep.cells.iter().collect();
            let rows = sweep::run_cells(&sweep, &cells, engines, &|_| {
                tick();
                Ok(())
            })?;
            let header = sweep::header(&sweep, engines);
            let rows = rows.into_iter().flatten().collect();
            Ok(SweepResult {
                sweep,
                header,
                rows,
            })
        })
        .collect()
}

/// Labels of an axis's values, short.
fn labels(values: &[toml::Value]) -> Vec<String> {
    values
        .iter()
        .map(|v| match v.as_float() {
            Some(f) => format!("{f:.3}")
                .trim_end_matches('0')
                .trim_end_matches('.')
                .to_string(),
            None => v.to_string(),
        })
        .collect()
}

/// One value per cell of `engine`'s rows, in cell order.
fn per_cell(
    result: &SweepResult,
    engine: &str,
    f: impl Fn(&Row) -> Option<f64>,
) -> Vec<Option<f64>> {
    let mut values = vec![None; result.sweep.cells.len()];
    for r in result.rows.iter().filter(|r| r.engine == engine) {
        values[r.cell] = f(r);
    }
    values
}

fn figure(r: &Row, name: &str) -> Option<f64> {
    r.figures?
        .numbers()
        .into_iter()
        .find(|(n, _)| *n == name)?
        .1
}

fn error(r: &Row, name: &str) -> Option<f64> {
    let e = r.errors.as_ref()?;
    e.errors.iter().find(|(n, _)| n == name)?.1
}

/// Whether a two-step cell's run succeeded: settled on θ_d = 0 with the
/// hinge at rest at the end.
pub fn succeeded(r: &Row) -> Option<bool> {
    let f = r.figures?;
    Some(f.settled? && f.final_phi_dot.abs() < AT_REST)
}

/// The figures (file stem, SVG) of every sweep.
pub fn figures(results: &[SweepResult]) -> Result<Vec<(String, String)>, PlotError> {
    let mut out = Vec::new();
    for result in results {
        let [y_axis, x_axis] = &result.sweep.axes[..] else {
            continue;
        };
        let (xl, yl) = (labels(&x_axis.values), labels(&y_axis.values));
        let name = &result.sweep.name;
        let reference = &result.header.engines[0];
        let mut map = |stem: String, title: &str, scale: &str, values: Vec<Option<f64>>| {
            let svg = plots::heatmap(&Heatmap {
                title,
                x: (axis_name(&x_axis.key), &xl),
                y: (axis_name(&y_axis.key), &yl),
                values: &values,
                scale,
            })?;
            out.push((stem, svg));
            Ok::<(), PlotError>(())
        };
        if result.header.periodic {
            for (figure_name, scale) in GAIT_FIGURES {
                map(
                    format!("{name}-{figure_name}"),
                    &format!("{figure_name} (reference)"),
                    scale,
                    per_cell(result, reference, |r| figure(r, figure_name)),
                )?;
                for engine in &result.header.engines[1..] {
                    map(
                        format!("{name}-{figure_name}-{engine}"),
                        &format!("{engine}: log10 |error| of {figure_name}"),
                        "log10 |engine − reference|",
                        per_cell(result, engine, |r| {
                            error(r, figure_name).map(|e| e.abs().max(1e-16).log10())
                        }),
                    )?;
                }
            }
        } else {
            for engine in &result.header.engines {
                map(
                    format!("{name}-settling-{engine}"),
                    &format!("{engine}: settling time where it succeeds"),
                    "settling time (s)",
                    per_cell(result, engine, |r| {
                        succeeded(r)
                            .filter(|ok| *ok)
                            .and_then(|_| r.figures?.settling_time)
                    }),
                )?;
            }
        }
    }
    Ok(out)
}

const GAIT_FIGURES: [(&str, &str); 3] = [
    ("j_lt_gain_per_cycle", "kg·m/s per cycle"),
    ("turn_per_cycle", "rad per cycle"),
    ("advance", "m over the run"),
];

/// An axis's name on a map: its key, with the unit where we know it.
fn axis_name(key: &str) -> &str {
    match key {
        "phi_amplitude" => "Φ (rad)",
        "omega" => "ω (rad/s)",
        "control.stages.0.theta_d" => "overshoot θ_d1 (rad)",
        "control.stages.1.k" => "second gain k2",
        other => other,
    }
}

/// The "Gaits" and "Two-step design" sections.
pub fn sections(h: &mut String, results: &[SweepResult], figures: &[(String, String)]) {
    for result in results {
        if result.header.periodic {
            gaits_section(h, result, figures);
        } else {
            design_section(h, result, figures);
        }
    }
}

fn status_note(result: &SweepResult) -> String {
    let not_ok: Vec<String> = result
        .header
        .engines
        .iter()
        .map(|e| {
            let n = result
                .rows
                .iter()
                .filter(|r| &r.engine == e && r.status != Status::Ok)
                .count();
            format!("{e} {n}")
        })
        .collect();
    format!(
        "Cells that did not run to the end (grey in the maps): {}.",
        not_ok.join(", ")
    )
}

fn gaits_section(h: &mut String, result: &SweepResult, figures: &[(String, String)]) {
    let s = &result.sweep;
    let reference = &result.header.engines[0];
    let best = result
        .rows
        .iter()
        .filter(|r| &r.engine == reference)
        .filter_map(|r| Some((figure(r, "j_lt_gain_per_cycle")?, r)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let _ = write!(
        h,
        "<h2 id=\"gaits\">Gaits</h2>\n<p>The gait φ(t) = Φ·sin(ωt) from rest, {} cycles per cell, on a {} grid \
         (<code>landfish sweep --spec {}</code>; the full map is <code>--spec gaits</code>). \
         Each figure is measured per cycle, since a gait from rest keeps gaining momentum: the momentum gained per \
         cycle, the net turn per cycle of the cycle-averaged heading, and the distance the wheel rolled. ",
        s.cycles.unwrap_or(0),
        grid(s),
        escape(&s.name),
    );
    if let Some((gain, r)) = best {
        let _ = write!(
            h,
            "On the reference the largest gain per cycle, {gain:.3} kg·m/s, is at {}. ",
            escape(&coordinates(s, r))
        );
    }
    if let Some(spread) = advance_spread(result) {
        let _ = write!(
            h,
            "At a fixed Φ the advance over the run varies by at most {:.2} % across ω: the reduced equations have no \
             time scale of their own, so a gait's path over whole cycles depends on its shape, not its speed. ",
            100.0 * spread
        );
    }
    let _ = writeln!(h, "{}</p>", escape(&status_note(result)));
    h.push_str("<div class=\"maps\">\n");
    for (name, _) in GAIT_FIGURES {
        let _ = writeln!(
            h,
            "<figure>{}<figcaption>{} on the reference over Φ and ω: brighter is larger.</figcaption></figure>",
            super::markup::figure(figures, &format!("{}-{name}", s.name)),
            name
        );
    }
    h.push_str("</div>\n<p>Each engine's error on the three figures, on a log scale (−3 is 1e-3 in the figure's unit):</p>\n<div class=\"maps\">\n");
    for engine in &result.header.engines[1..] {
        for (name, _) in GAIT_FIGURES {
            let _ = writeln!(
                h,
                "<figure>{}<figcaption>{}'s error on {name}: brighter is a larger error; a bright corner is where the engine departs.</figcaption></figure>",
                super::markup::figure(figures, &format!("{}-{name}-{engine}", s.name)),
                escape(engine)
            );
        }
    }
    h.push_str("</div>\n");
}

/// On the reference, the largest relative spread (max − min)/max|·| of
/// the advance across the second axis at a fixed value of the first.
fn advance_spread(result: &SweepResult) -> Option<f64> {
    let columns = result.sweep.axes.get(1)?.values.len();
    let values = per_cell(result, &result.header.engines[0], |r| figure(r, "advance"));
    values
        .chunks(columns)
        .map(|row| {
            let row: Vec<f64> = row.iter().copied().collect::<Option<_>>()?;
            let (lo, hi) = row
                .iter()
                .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
            let scale = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            Some((hi - lo) / scale)
        })
        .collect::<Option<Vec<f64>>>()
        .map(|spreads| spreads.into_iter().fold(0.0, f64::max))
}

fn design_section(h: &mut String, result: &SweepResult, figures: &[(String, String)]) {
    let s = &result.sweep;
    let reference = &result.header.engines[0];
    let verdicts = |engine: &str| -> Vec<Option<bool>> {
        let mut v = vec![None; s.cells.len()];
        for r in result.rows.iter().filter(|r| r.engine == engine) {
            v[r.cell] = succeeded(r);
        }
        v
    };
    let on_reference = verdicts(reference);
    let wins = on_reference.iter().filter(|v| **v == Some(true)).count();
    let _ = write!(
        h,
        "<h2 id=\"two-step-design\">Two-step design</h2>\n<p>The paper's two-step controller (k1 = 10 towards the overshoot \
         θ_d1 until settled there, at 40 s at the latest, then k2 towards 0) over θ_d1 and k2, {} s, on a {} grid (<code>landfish sweep --spec {}</code>; \
         the full map is <code>--spec two-step-design</code>). Success is settled on θ_d = 0 (|θ| &lt; 0.02 rad and \
         |θ̇| &lt; 0.05 rad/s for the last 2 s) with |φ̇| &lt; {AT_REST} rad/s at the end. On the reference {wins} of {} \
         cells succeed. ",
        s.cells.first().map_or(0.0, |c| c.scenario.duration),
        grid(s),
        escape(&s.name),
        s.cells.len(),
    );
    let agreement: Vec<String> = result.header.engines[1..]
        .iter()
        .map(|e| {
            let same = verdicts(e)
                .iter()
                .zip(&on_reference)
                .filter(|(a, b)| a.unwrap_or(false) == b.unwrap_or(false))
                .count();
            format!("{e} {same}/{}", s.cells.len())
        })
        .collect();
    let parted: Vec<String> = s
        .cells
        .iter()
        .filter(|c| {
            result.header.engines[1..].iter().any(|e| {
                verdicts(e)[c.index].unwrap_or(false) != on_reference[c.index].unwrap_or(false)
            })
        })
        .map(|c| models::sweep::describe(&s.axes, &c.coordinates))
        .collect();
    let parted = if parted.is_empty() {
        "every engine agrees on every cell".to_string()
    } else {
        format!("the verdicts part at {}", parted.join("; "))
    };
    let _ = writeln!(
        h,
        "Cells whose verdict agrees with the reference's: {}; {}. {}</p>",
        agreement.join(", "),
        escape(&parted),
        escape(&status_note(result))
    );
    h.push_str("<div class=\"maps\">\n");
    for engine in &result.header.engines {
        let _ = writeln!(
            h,
            "<figure>{}<figcaption>Where {} succeeds, and how soon it settles (darker is sooner); grey does not succeed.</figcaption></figure>",
            super::markup::figure(figures, &format!("{}-settling-{engine}", s.name)),
            escape(engine)
        );
    }
    h.push_str("</div>\n<p>Grey: the cell does not succeed (or did not run to the end).</p>\n");
}

fn grid(s: &Sweep) -> String {
    s.axes
        .iter()
        .map(|a| a.values.len().to_string())
        .collect::<Vec<_>>()
        .join(" × ")
}

fn coordinates(s: &Sweep, r: &Row) -> String {
    models::sweep::describe(&s.axes, &s.cells[r.cell].coordinates)
}
