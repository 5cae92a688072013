//! The report page: one self-contained HTML file with its SVG figures
//! inline, no scripts, no external fonts or styles.

use std::fmt::Write;

use models::Trajectory;

use super::markup::{escape, figure};
use super::plots::{self, PlotError};
use super::Results;
use crate::table::sci;
use compare::claims;
use compare::comparison::{Comparison, EngineOutcome};
use compare::convergence::Study;
use compare::gates::GateResult;
use compare::verdict::{Counts, Verdict};

/// Evenly timed snapshots of the landfish in trajectory plots.
const SNAPSHOTS: usize = 8;

/// Every figure of the report as (file stem, SVG text).
pub fn figures(results: &Results) -> Result<Vec<(String, String)>, PlotError> {
    let mut out = Vec::new();
    for c in &results.comparisons {
        let name = &c.scenario.name;
        let runs = runs_of(c);
        out.push((
            format!("{name}-trajectory"),
            plots::trajectory(&c.scenario.params, &runs, SNAPSHOTS)?,
        ));
        out.push((
            format!("{name}-animation"),
            super::animation::animation(
                &format!("{name}: the landfish on every engine"),
                &c.scenario.params,
                &runs,
            ),
        ));
        out.push((
            format!("{name}-j_lt"),
            plots::against_time("J_LT", "J_LT (kg·m/s)", &runs, |s| Some(s.momenta.j_lt))?,
        ));
        out.push((
            format!("{name}-j_rw"),
            plots::against_time("J_RW", "J_RW (kg·m²/s)", &runs, |s| Some(s.momenta.j_rw))?,
        ));
        out.push((
            format!("{name}-tau"),
            plots::against_time(
                "hinge torque τ applied by each engine",
                "τ (N·m)",
                &runs,
                |s| s.tau,
            )?,
        ));
        out.push((
            format!("{name}-error"),
            plots::error_against_time(super::reference_of(c), &runs[1..])?,
        ));
        let shadows: Vec<(&str, &compare::shadow::Shadow)> = c
            .engines
            .iter()
            .filter_map(|e| e.shadow.as_ref().map(|s| (e.engine.as_str(), s)))
            .collect();
        out.push((
            format!("{name}-shadow"),
            plots::shadow_windows(c.scenario.duration, &shadows)?,
        ));
    }
    for (name, studies) in &results.studies {
        out.push((
            format!("{name}-convergence"),
            plots::log_log(
                &format!("{name}: error against dt"),
                "dt (s)",
                studies,
                |p| p.error.map(|e| (p.dt, e)),
            )?,
        ));
        out.push((
            format!("{name}-speed-accuracy"),
            plots::log_log(
                &format!("{name}: error against cost"),
                "wall time per simulated second (s/s)",
                studies,
                |p| Some((p.cost?, p.error?)),
            )?,
        ));
    }
    Ok(out)
}

/// The reference first, then every engine's finished run.
fn runs_of(c: &Comparison) -> Vec<&Trajectory> {
    let mut runs = vec![super::reference_of(c)];
    runs.extend(c.engines.iter().filter_map(|e| e.trajectory.as_ref()));
    runs
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:1em 0;font-size:0.9em;display:block;max-width:100%;overflow-x:auto}th,td{border:1px solid #bbb;padding:0.25em 0.5em;text-align:left;vertical-align:top}
th{background:#eee}.pass{background:#d8f0d8}.fail{background:#f6d0d0}.none{color:#888}
svg{max-width:100%;height:auto}figcaption{font-size:0.85em;color:#444;margin-top:0.2em}summary{cursor:pointer}.maps{display:flex;flex-wrap:wrap}.maps figure{margin:0.3em;width:460px}code{background:#f3f3f3;padding:0 0.2em}h2{border-bottom:1px solid #ccc;margin-top:2em}";

/// The whole page.
pub fn page(results: &Results, figures: &[(String, String)]) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>landfish cross-validation report</title><style>{STYLE}</style></head><body>\n"
    );
    h.push_str("<h1>landfish: reduced model against full physics</h1>\n");
    let _ = writeln!(
        h,
        "<p>Every built-in scenario run on every engine and measured against <code>analytic-adaptive</code> \
         (the paper's reduced equations (8), DOP853 at rtol = atol = 1e-12). Errors are absolute: J_LT in kg·m/s, \
         J_RW in kg·m²/s, θ and φ in rad, x and y in m; slip in m/s.</p>\n<p class=\"provenance\">Made by {}.</p>",
        escape(&results.provenance.line())
    );
    summary_section(&mut h, results);
    gates_section(&mut h, results);
    claims_section(&mut h, &results.claims);
    if !results.power.is_empty() {
        power_section(&mut h, &results.power);
    }
    calibration_section(&mut h, &results.calibration);
    fits_section(&mut h, &results.fits);
    for c in &results.comparisons {
        scenario_section(&mut h, c, figures);
    }
    convergence_section(&mut h, &results.studies, figures);
    super::sweeps::sections(&mut h, &results.sweeps, figures);
    super::settings::section(&mut h, &results.settings, figures);
    h.push_str("</body></html>\n");
    h
}

/// What a reader takes in first: how many runs and checks, judged and not
/// judged, each engine's verdict line where it does not simply agree, and
/// which claims fail where.
fn summary_section(h: &mut String, results: &Results) {
    let runs: Vec<(&str, &EngineOutcome)> = results
        .comparisons
        .iter()
        .flat_map(|c| c.engines.iter().map(move |e| (c.scenario.name.as_str(), e)))
        .collect();
    let binding = Counts::of(
        runs.iter()
            .flat_map(|(_, e)| e.gates.iter().filter(|g| g.binding())),
    );
    let figures = Counts::of(
        runs.iter()
            .flat_map(|(_, e)| e.gates.iter().filter(|g| !g.binding())),
    );
    let not_agreeing: Vec<String> = runs
        .iter()
        .filter(|(_, e)| e.verdict() != Verdict::Agrees)
        .map(|(s, e)| compare::verdict::line(e, s))
        .collect();
    let mut failing_claims: Vec<(&str, &str, Vec<&str>)> = Vec::new();
    for (engine, verdicts) in &results.claims {
        for v in verdicts.iter().filter(|v| !v.holds) {
            match failing_claims.iter_mut().find(|(id, _, _)| *id == v.id) {
                Some((_, _, engines)) => engines.push(engine),
                None => failing_claims.push((v.id, v.claim, vec![engine])),
            }
        }
    }
    h.push_str("<h2 id=\"summary\">Summary</h2>\n<ul>\n");
    let _ = writeln!(
        h,
        "<li><strong>{} runs</strong> of {} scenarios; correctness checks: <strong>{} of {} judged pass</strong>, {} not judged; accuracy at this dt (figures, not held): {} of {} within what the engine states, {} not judged.</li>",
        runs.len(),
        results.comparisons.len(),
        binding.passed,
        binding.judged,
        binding.not_judged,
        figures.passed,
        figures.judged,
        figures.not_judged,
    );
    if not_agreeing.is_empty() {
        h.push_str("<li class=\"pass\">Every engine's landfish is the paper's on every scenario, as far as its judged checks tell.</li>\n");
    } else {
        for line in &not_agreeing {
            let _ = writeln!(h, "<li class=\"fail\">{}</li>", escape(line));
        }
    }
    if failing_claims.is_empty() {
        h.push_str(
            "<li class=\"pass\">Every claim of the paper checked holds on every engine.</li>\n",
        );
    } else {
        for (_, claim, engines) in &failing_claims {
            let _ = writeln!(
                h,
                "<li class=\"fail\">Does not hold: {} (on {}).</li>",
                escape(claim),
                escape(&engines.join(", "))
            );
        }
    }
    h.push_str("</ul>\n");
}

fn gates_section(h: &mut String, results: &Results) {
    h.push_str("<h2>Gates</h2>\n<p>Each engine states its measured accuracy in its own crate; one policy \
                (<code>compare/src/gates.rs</code>) turns it into limits. Closed-loop agreement limits are scaled by the \
                scenario's measured amplification A of a change of θ0. Correctness checks (model error and shadow \
                windows extrapolated to dt → 0 from the engine's own runs at dt, dt/2, dt/4; in closed loop those runs \
                are restarted at the reference's state every window, so that the loop cannot part them, and the \
                outcomes of whole runs are not judged) decide the verdict; the accuracy figures at this dt are held against what the engine states of itself but \
                decide nothing. A check that cannot be made (outside the asymptotic range, a limit beyond the \
                range the reference sweeps) is <em>not judged</em>, never counted as a pass.</p>\n<table><tr><th>scenario</th>");
    let engines: Vec<String> = results
        .comparisons
        .first()
        .map(|c| c.engines.iter().map(|e| e.engine.clone()).collect())
        .unwrap_or_default();
    for e in &engines {
        let _ = write!(h, "<th>{}</th>", escape(e));
    }
    h.push_str("</tr>\n");
    for c in &results.comparisons {
        let _ = write!(h, "<tr><td>{}</td>", escape(&c.scenario.name));
        for e in &c.engines {
            h.push_str(&gate_cell(e));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
}

fn gate_cell(e: &EngineOutcome) -> String {
    if let Some(reason) = &e.failure {
        return format!("<td class=\"fail\">run failed: {}</td>", escape(reason));
    }
    if e.gates.is_empty() {
        return "<td class=\"none\">no check</td>".to_string();
    }
    let lines: Vec<String> = e
        .gates
        .iter()
        .map(|g| {
            let family = if g.binding() {
                ""
            } else {
                " (accuracy at this dt, not held)"
            };
            match g.not_judged() {
                Some(reason) => format!(
                    "{}: not judged ({}){family}",
                    escape(g.quantity().label()),
                    escape(reason)
                ),
                None => format!(
                    "{} {:.2e} {} {:.1e}{family}",
                    escape(g.quantity().label()),
                    g.value(),
                    if g.exceeded() { "&gt;" } else { "≤" },
                    g.limit(),
                ),
            }
        })
        .collect();
    let verdict = e.verdict();
    let (class, mark) = match verdict {
        Verdict::Agrees => ("pass", "✓"),
        Verdict::Inconclusive => ("none", "?"),
        Verdict::Disagrees | Verdict::RunFailed => ("fail", "✗"),
    };
    // One mark and the decisive number; the checks themselves one click
    // away. The decisive check: the first binding one failing, else the
    // binding one judged closest to its limit.
    let binding: Vec<&GateResult> = e.gates.iter().filter(|g| g.binding()).collect();
    let counts = Counts::of(binding.iter().copied());
    let decisive = compare::verdict::decisive(&e.gates);
    let headline = match decisive {
        Some(g) => format!(
            "{mark} {}/{} judged · {} at {:.2} of its limit",
            counts.passed,
            counts.judged,
            escape(g.quantity().label()),
            g.ratio()
        ),
        None => format!("{mark} {}", counts.phrase()),
    };
    format!(
        "<td class=\"{class}\"><details><summary>{headline}</summary>{}</details></td>",
        lines.join("<br>")
    )
}

/// The stored calibration study's tables, as `landfish calibrate` wrote
/// them, each with the provenance of the run that made it.
fn calibration_section(h: &mut String, studies: &[super::StoredStudy]) {
    h.push_str("<h2 id=\"calibration\">Calibration</h2>\n");
    if studies.is_empty() {
        h.push_str("<p class=\"none\">No stored calibration study: <code>cargo xtask calibrate</code> makes one \
                    (<code>landfish calibrate</code>, see docs/verdicts.md); the report reads it, it does not run it.</p>\n");
        return;
    }
    h.push_str("<p>False alarms and detection on random scenarios of the paper's family, read from the stored \
                study (<code>landfish calibrate</code>): the validation seeds are never used to choose a number.</p>\n");
    for s in studies {
        let _ = writeln!(
            h,
            "<h3>{} set</h3>\n<p class=\"provenance\">Made by {}.</p>\n<pre>{}</pre>",
            escape(&s.set),
            escape(&s.provenance),
            escape(&s.table)
        );
    }
}

/// Which landfish each engine is: the stored fits' identified combinations
/// at dt → 0, with their intervals and what the runs cannot see.
fn fits_section(h: &mut String, fits: &[super::fits::StoredFit]) {
    h.push_str("<h2 id=\"fits\">Which landfish each engine is</h2>\n");
    if fits.is_empty() {
        h.push_str("<p class=\"none\">No stored fits: <code>cargo xtask fit</code> makes them \
                    (<code>landfish fit</code> per engine on the open-loop built-ins, see docs/fit.md); the report \
                    reads them, it does not run them.</p>\n");
        return;
    }
    h.push_str("<p>The combinations of parameters each run identifies (docs/fit.md's table), as factors over the \
                paper's values at dt → 0 with their 95 % intervals (an asterisk: not extrapolated, the finest \
                step's), read from the stored fits (<code>landfish fit --json</code>).</p>\n\
                <table><tr><th>scenario</th><th>engine</th><th>identified</th><th>unseen</th><th>residual</th></tr>\n");
    for f in fits {
        let identified: Vec<String> = f
            .coefficients
            .iter()
            .map(|c| {
                let i = c
                    .interval
                    .map_or("-".to_string(), |[lo, hi]| format!("[{lo:.6}, {hi:.6}]"));
                format!(
                    "{}: {:.6}{} {i}",
                    escape(&c.name),
                    c.factor,
                    if c.extrapolated { "" } else { "*" }
                )
            })
            .collect();
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&f.scenario),
            escape(&f.subject),
            identified.join("<br>"),
            f.unseen
                .iter()
                .map(|u| escape(u))
                .collect::<Vec<_>>()
                .join("<br>"),
            escape(&f.remaining)
        );
    }
    h.push_str("</table>\n");
    if let Some(first) = fits.first() {
        let _ = writeln!(
            h,
            "<p class=\"provenance\">Made by {}.</p>",
            escape(&first.provenance)
        );
    }
}

fn power_section(h: &mut String, power: &[compare::power::Power]) {
    h.push_str("<h2>Detection power</h2>\n<p>Per scenario, engine and parameter, the smallest relative error of \
                the parameter (the worse of both signs) with which the engine fails some binding check: how wrong a \
                landfish must be before this comparison says so. Searched from 0.01 % to 50 %; 0.010 % means caught \
                at the smallest error tried, with nothing seen to pass below it (<code>compare/src/power.rs</code>). \
                Undefined where the unmutated engine does not agree.</p>\n<table><tr><th>scenario</th><th>engine</th>");
    for p in compare::mutant::Param::ALL {
        let _ = write!(h, "<th>{}</th>", p.name());
    }
    h.push_str("</tr>\n");
    for r in power {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td>",
            escape(&r.scenario),
            escape(&r.engine)
        );
        if let Some(why) = &r.undefined {
            let _ = write!(
                h,
                "<td class=\"none\" colspan=\"{}\">undefined: {}</td>",
                compare::mutant::Param::ALL.len(),
                escape(why)
            );
        }
        for p in &r.params {
            let cell = if p.undetectable {
                "<td class=\"none\">undetectable</td>".to_string()
            } else {
                let sep = p
                    .not_separable_from
                    .map_or(String::new(), |o| format!(" (not separable from {o})"));
                match p.threshold {
                    Some(t) => format!("<td>{:.3} %{sep}</td>", 100.0 * t),
                    None => format!("<td class=\"fail\">&gt; 50 %{sep}</td>"),
                }
            };
            h.push_str(&cell);
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
}

fn claims_section(h: &mut String, claims: &[(String, Vec<claims::Verdict>)]) {
    h.push_str("<h2>The paper's claims</h2>\n<p>Each claim checked on each engine with the numbers it rests on \
                (<code>compare/src/claims.rs</code>). A claim that does not hold is a finding.</p>\n");
    h.push_str("<table><tr><th>claim</th><th>section</th>");
    for (engine, _) in claims {
        let _ = write!(h, "<th>{}</th>", escape(engine));
    }
    h.push_str("</tr>\n");
    let Some((_, first)) = claims.first() else {
        h.push_str("</table>\n");
        return;
    };
    for (i, v) in first.iter().enumerate() {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td>",
            escape(v.claim),
            escape(v.section)
        );
        for (_, verdicts) in claims {
            let v = &verdicts[i];
            let (class, word) = if v.holds {
                ("pass", "holds")
            } else {
                ("fail", "does not hold")
            };
            let _ = write!(
                h,
                "<td class=\"{class}\"><details><summary><b>{word}</b></summary>{}</details></td>",
                escape(&v.evidence)
            );
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
}

fn scenario_section(h: &mut String, c: &Comparison, figures: &[(String, String)]) {
    let s = &c.scenario;
    let name = escape(&s.name);
    let _ = write!(
        h,
        "<h2 id=\"{name}\">{name}</h2>\n<p>Control <code>{}</code>, {} s at dt = {} s; θ0 = {}, φ0 = {}, α0 = {}, J_LT0 = {}, J_RW0 = {}.",
        s.control.kind(),
        s.duration,
        s.dt,
        s.initial.theta,
        s.initial.phi,
        s.initial.alpha,
        s.initial.j_lt,
        s.initial.j_rw
    );
    if let Some(a) = c.amplification {
        let _ = write!(
            h,
            " Closed loop: a change of θ0 grows {a:.3e}-fold over the run."
        );
    }
    h.push_str("</p>\n");
    metrics_table(h, c);
    for (kind, caption) in FIGURE_CAPTIONS {
        let _ = writeln!(
            h,
            "<figure>{}<figcaption>{caption}</figcaption></figure>",
            figure(figures, &format!("{}-{kind}", s.name))
        );
    }
}

/// Each scenario figure and the sentence under it: what to look for.
const FIGURE_CAPTIONS: [(&str, &str); 7] = [
    ("animation", "The landfish on every engine in its colour, 12 s for the whole run (wheel, tail and head, over each engine's path): watch where the engines part. A viewer that does not animate shows the end of the run."),
    ("trajectory", "The tail's path on every engine, the landfish drawn from the reference at evenly spaced times: where the paths part, an engine has drifted."),
    ("j_lt", "The forward momentum J_LT on every engine: the reduced model's main state, where an engine's model error shows first."),
    ("j_rw", "The rotational momentum J_RW on every engine."),
    ("tau", "The hinge torque each engine applied (the reduced model's is the one it needs): the servos' start-up transients and any lag show here."),
    ("error", "Each engine's difference from the reference over time, on a log scale: first-order engines grow with time; a jump marks a switch or a transient."),
    ("shadow", "The error within each shadow window, the reference restarted from the engine's own state: the engine's error without the closed loop's amplification."),
];

fn metrics_table(h: &mut String, c: &Comparison) {
    h.push_str("<table><tr><th>engine</th><th>max |ΔJ_LT|</th><th>max |ΔJ_RW|</th><th>max |Δθ|</th><th>max |Δx|</th>\
                <th>max |Δy|</th><th>RMS |ΔJ_LT|</th><th>final |ΔJ_LT|</th><th>shadow window max</th><th>model error (dt → 0)</th><th>max slip</th><th>max hinge error</th><th>ΔT/T0</th>\
                <th>max |Δτ| / max |τ|</th><th>work–energy residual / max T</th>\
                <th>final θ</th><th>settling (s)</th><th>wall (s)</th><th>steps/s</th></tr>\n");
    for e in &c.engines {
        let _ = write!(h, "<tr><td>{}</td>", escape(&e.engine));
        match &e.metrics {
            Some(m) => {
                let q = &m.max_abs_error;
                let cells = [
                    sci(Some(q.j_lt)),
                    sci(Some(q.j_rw)),
                    sci(Some(q.theta)),
                    sci(Some(q.x)),
                    sci(Some(q.y)),
                    sci(Some(m.rms_error.j_lt)),
                    sci(Some(m.final_error.j_lt)),
                    sci(m.shadow.map(|s| s.max)),
                    match &e.refinement {
                        Some(r) => r
                            .trajectory
                            .model_error
                            .map_or_else(|| "not asymptotic".to_string(), |v| sci(Some(v))),
                        None => "-".to_string(),
                    },
                    sci(Some(m.lateral_slip.max)),
                    sci(Some(m.hinge_error.max)),
                    sci(m.energy_drift),
                    sci(m.torque.map(|t| t.relative())),
                    sci(m.work_energy.map(|w| w.relative())),
                    m.outcomes
                        .map_or("-".to_string(), |o| format!("{:.4}", o.final_heading)),
                    m.outcomes
                        .and_then(|o| o.settling_time)
                        .map_or("-".to_string(), |t| format!("{t:.2}")),
                    format!("{:.3}", m.wall_time),
                    format!("{:.2e}", m.steps_per_second),
                ];
                for cell in cells {
                    let _ = write!(h, "<td>{cell}</td>");
                }
            }
            None => {
                let _ = write!(
                    h,
                    "<td colspan=\"18\" class=\"fail\">run failed: {}</td>",
                    escape(e.failure.as_deref().unwrap_or(""))
                );
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
}

fn convergence_section(
    h: &mut String,
    studies: &[(String, Vec<Study>)],
    figures: &[(String, String)],
) {
    let dts = compare::convergence::DEFAULT_DTS;
    let _ = write!(
        h,
        "<h2>Convergence and speed–accuracy</h2>\n<p>Each engine at dt = {:e} … {:e} s against the reference \
         (its runs at the scenario's dt, dt/2 and dt/4 are its comparison's, where the comparison made them). ",
        dts[0],
        dts[dts.len() - 1]
    );
    h.push_str("The order is fitted over the points that still converge; an engine \"stops converging\" where halving dt \
                shrinks its error by less than √2. Cost is wall time per simulated second on the machine above, timed while the report's other runs share its cores.</p>\n");
    for (name, list) in studies {
        let _ = write!(h, "<h3>{}</h3>\n<table><tr><th>engine</th><th>fitted order</th><th>stops converging below</th>", escape(name));
        if let Some(s) = list.first() {
            for p in &s.points {
                let _ = write!(h, "<th>dt = {:e}</th>", p.dt);
            }
        }
        h.push_str("</tr>\n");
        for s in list {
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{}</td>",
                escape(&s.engine),
                s.fitted_order
                    .map_or("-".to_string(), |o| format!("{o:.2}")),
                s.floor_dt.map_or("-".to_string(), |d| format!(
                    "{d:e} (error {})",
                    sci(s.floor_error)
                ))
            );
            for p in &s.points {
                let _ = write!(
                    h,
                    "<td>{}</td>",
                    p.failure.as_ref().map_or(sci(p.error), |f| escape(f))
                );
            }
            h.push_str("</tr>\n");
        }
        h.push_str("</table>\n");
        for (kind, caption) in [
            ("convergence", "Error against dt on log axes: a slope of 1 is first order; where a line flattens, the engine has reached its floor."),
            ("speed-accuracy", "Error against wall time per simulated second: lower and further left is better."),
        ] {
            let _ = writeln!(
                h,
                "<figure>{}<figcaption>{caption}</figcaption></figure>",
                figure(figures, &format!("{name}-{kind}"))
            );
        }
    }
}
