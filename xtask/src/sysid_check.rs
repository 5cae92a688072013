//! `cargo xtask test-sysid`: `landfish fit` held against MuJoCo's own
//! identification, `mujoco.sysid`, on one trajectory neither made. The
//! exported MJCF of the open-loop `sine` gets its head body's mass × 1.05
//! in the XML, the official `mujoco` package replays it under the exported
//! ctrl trace, and `mujoco.sysid` identifies the head mass of the unedited
//! file from the run's qpos and qvel (xtask/python/mujoco_sysid.py). Then
//! `landfish fit --trajectory` fits the same CSV three ways: m_h alone, all
//! parameters with τ, all without. What is asserted:
//!
//! - `--params m_h`: m_h's factor within [`EDIT`] ± [`M_H_TOLERANCE`];
//! - `--params all`, with τ and with `--no-torque`: every identified
//!   combination of docs/fit.md's table is listed, and each one's 95 %
//!   interval holds its truth, the combination at the scenario's parameters
//!   with m_h × [`EDIT`] over the combination at the scenario's; without τ
//!   the common mass scale is named unseen;
//! - `mujoco.sysid`: the head mass's factor within [`EDIT`] ±
//!   [`M_H_TOLERANCE`].
//!
//! `mujoco.sysid`'s own interval is reported and not asserted: on this
//! noise-free run it does not hold the truth (docs/results.md).
//!
//! The edit is the reduced model's m_h × 1.05 exactly: the head's inertial
//! keeps its position (b) and its inertia about its centre (i_h).

use std::fs;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use serde_json::Value;

/// The scenario (open loop, so MuJoCo's replay of the exported ctrl trace
/// is the scenario's control) and the head mass's factor written into its
/// MJCF.
const SCENARIO: &str = "sine";
const EDIT: f64 = 1.05;
/// How close a head-mass estimate must come to [`EDIT`].
const M_H_TOLERANCE: f64 = 0.002;

/// The reduced model's parameters, in the order the fit names them.
#[derive(Debug, Clone, Copy)]
struct Params {
    m_t: f64,
    m_h: f64,
    i_t: f64,
    i_h: f64,
    a: f64,
    b: f64,
}

impl Params {
    /// An identified combination by the name `landfish fit` gives it
    /// (docs/fit.md's table for a moving head); `None` for one this check
    /// has no formula for.
    fn combination(&self, name: &str) -> Option<f64> {
        let mass = self.m_t + self.m_h;
        let coupling = self.m_h * self.b;
        let head = self.i_h + self.m_h * self.b * self.b;
        Some(match name {
            "a" => self.a,
            "M" => mass,
            "m_h·b" => coupling,
            "i_h + m_h·b²" => head,
            "i_t" => self.i_t,
            "m_h·b/M" => coupling / mass,
            "(i_h + m_h·b²)/M" => head / mass,
            "i_t/M" => self.i_t / mass,
            _ => return None,
        })
    }
}

/// The combinations docs/fit.md's table says a moving head identifies,
/// with τ and without.
const WITH_TORQUE: [&str; 5] = ["a", "M", "m_h·b", "i_h + m_h·b²", "i_t"];
const WITHOUT_TORQUE: [&str; 4] = ["a", "m_h·b/M", "(i_h + m_h·b²)/M", "i_t/M"];

pub fn run(root: &Path) -> Result<()> {
    let python = crate::python_env::ensure(root)?;
    crate::cargo(root, &["build", "--release", "--bin", "landfish"], &[])?;
    let landfish = root.join("target/release/landfish");
    let dir = root.join("target/sysid-check");
    fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let scenario = scenario_params(root)?;
    let truth = Params {
        m_h: scenario.m_h * EDIT,
        ..scenario
    };

    let result = dir.join("sysid.json");
    // A result left by an earlier run must not pass for this one's.
    if result.exists() {
        fs::remove_file(&result)
            .with_context(|| format!("cannot remove the stale {}", result.display()))?;
    }
    let start = Instant::now();
    let status = Command::new(&python)
        .arg(root.join("xtask/python/mujoco_sysid.py"))
        .arg("--landfish")
        .arg(&landfish)
        .arg("--dir")
        .arg(&dir)
        .args(["--factor", &EDIT.to_string(), "--result"])
        .arg(&result)
        .status()
        .context("cannot start the venv's python")?;
    if !status.success() {
        bail!("the MuJoCo run or mujoco.sysid's fit failed ({status})");
    }
    let python_seconds = start.elapsed().as_secs_f64();
    let sysid = read_json(&result)?;
    let trajectory = dir.join("edited.csv");

    let mut failures = Vec::new();
    let mut held = Vec::new();
    let mut report = String::new();
    let number = |v: &Value, key: &str| -> Result<f64> {
        v[key]
            .as_f64()
            .with_context(|| format!("{}: no number `{key}`", result.display()))
    };
    // The truths assume the exported head mass is the scenario's m_h.
    let file_mass = number(&sysid, "file_mass")?;
    if file_mass != scenario.m_h {
        bail!(
            "the exported MJCF's head mass is {file_mass}, the scenario's m_h {}: the edit is not m_h × {EDIT}",
            scenario.m_h
        );
    }
    let sysid_factor = number(&sysid, "factor")?;
    let sysid_interval = pair(&sysid["factor_interval"])
        .with_context(|| format!("{}: no `factor_interval`", result.display()))?;

    // landfish fit, three ways.
    let fits = [
        ("m_h, with τ", &["--params", "m_h"][..]),
        ("with τ", &["--params", "all"][..]),
        (
            "without τ, --no-torque",
            &["--params", "all", "--no-torque"][..],
        ),
    ];
    let mut rows = Vec::new();
    for (label, args) in fits {
        let start = Instant::now();
        let out = Command::new(&landfish)
            .args(["fit", "--scenario", SCENARIO, "--trajectory"])
            .arg(&trajectory)
            .args(args)
            .arg("--json")
            .output()
            .context("cannot start landfish")?;
        let wall = start.elapsed().as_secs_f64();
        if !out.status.success() {
            let stderr = String::from_utf8_lossy(&out.stderr);
            bail!(
                "`landfish fit {}` failed ({}): {}",
                args.join(" "),
                out.status,
                stderr.lines().last().unwrap_or("")
            );
        }
        let json: Value = serde_json::from_slice(&out.stdout)
            .with_context(|| format!("`landfish fit {}` printed no JSON", args.join(" ")))?;
        let fit = &json["fit"];
        let seconds = fit["seconds"].as_f64().unwrap_or(f64::NAN);
        rows.push((label, fit.clone(), seconds, wall));
    }

    // m_h alone.
    let m_h = &rows[0].1;
    let estimate = m_h["identification"]["estimates"]
        .as_array()
        .and_then(|e| e.iter().find(|e| e["param"] == "m_h"))
        .context("`landfish fit --params m_h` gave no estimate of m_h")?;
    let m_h_factor = estimate["factor"].as_f64().unwrap_or(f64::NAN);
    let m_h_interval = pair(&estimate["interval"]);
    check(
        &mut failures,
        &mut held,
        (m_h_factor - EDIT).abs() <= M_H_TOLERANCE,
        format!(
            "landfish fit --params m_h: factor {m_h_factor:.6} within {EDIT} ± {M_H_TOLERANCE}"
        ),
    );
    check(
        &mut failures,
        &mut held,
        (sysid_factor - EDIT).abs() <= M_H_TOLERANCE,
        format!("mujoco.sysid: head mass factor {sysid_factor:.6} within {EDIT} ± {M_H_TOLERANCE}"),
    );

    // All parameters: each combination's interval against its truth.
    let mut combination_rows = Vec::new();
    for ((label, fit, _, _), expected) in rows[1..]
        .iter()
        .zip([&WITH_TORQUE[..], &WITHOUT_TORQUE[..]])
    {
        let coefficients = fit["identification"]["coefficients"]
            .as_array()
            .cloned()
            .unwrap_or_default();
        let names: Vec<&str> = coefficients
            .iter()
            .filter_map(|c| c["name"].as_str())
            .collect();
        check(
            &mut failures,
            &mut held,
            names == expected,
            format!("landfish fit --params all ({label}): identifies {names:?}, the table says {expected:?}"),
        );
        for c in &coefficients {
            let name = c["name"].as_str().unwrap_or("?");
            let (Some(at_truth), Some(at_scenario)) =
                (truth.combination(name), scenario.combination(name))
            else {
                failures.push(format!("{label}: no truth for the combination `{name}`"));
                continue;
            };
            let true_factor = at_truth / at_scenario;
            let factor = c["factor"].as_f64().unwrap_or(f64::NAN);
            let interval = pair(&c["interval"]);
            let inside = interval.is_some_and(|[lo, hi]| lo <= true_factor && true_factor <= hi);
            check(
                &mut failures,
                &mut held,
                inside,
                format!(
                    "landfish fit --params all ({label}): {name} factor {factor:.6}, interval {}, truth {true_factor:.6}",
                    show_interval(interval)
                ),
            );
            combination_rows.push((*label, name.to_string(), factor, interval, true_factor));
        }
        let scale_unseen = fit["identification"]["unseen"]
            .as_array()
            .is_some_and(|u| u.iter().any(is_mass_scale));
        let want_unseen = expected == &WITHOUT_TORQUE[..];
        check(
            &mut failures,
            &mut held,
            scale_unseen == want_unseen,
            format!(
                "landfish fit --params all ({label}): the common mass scale {} unseen",
                if scale_unseen { "named" } else { "not named" }
            ),
        );
    }

    // mujoco.sysid's own interval: reported, not asserted (see the module
    // comment).
    let sysid_inside = sysid_interval[0] <= EDIT && EDIT <= sysid_interval[1];
    let sysid_note = format!(
        "mujoco.sysid: its own 95 % interval {} {} the truth {EDIT} (estimate off by {:.1e}, half-width {:.1e}): {}",
        show_interval12(Some(sysid_interval)),
        if sysid_inside { "holds" } else { "does not hold" },
        sysid_factor - EDIT,
        (sysid_interval[1] - sysid_interval[0]) / 2.0,
        if sysid_inside {
            "the target holds"
        } else {
            "TARGET NOT MET, reported and not asserted"
        }
    );

    // The side-by-side table docs/results.md quotes.
    report.push_str(&format!(
        "{SCENARIO}, head mass × {EDIT} in the MJCF, replayed in the official mujoco package (target/sysid-check/edited.csv)\n\n"
    ));
    report.push_str(
        "| method | estimate (factor of m_h) | 95 % interval | time |\n|---|---|---|---|\n",
    );
    report.push_str(&format!(
        "| mujoco.sysid (head mass, qpos + qvel of x, y, θ, φ; {} residuals) | {sysid_factor:.12} | {} | {:.1} s fit ({python_seconds:.1} s with export, edit and replay) |\n",
        sysid["residuals"],
        show_interval12(Some(sysid_interval)),
        number(&sysid, "seconds")?
    ));
    report.push_str(&format!(
        "| landfish fit --params m_h (with τ) | {m_h_factor:.6} | {} | {:.2} s fit ({:.2} s wall) |\n",
        show_interval(m_h_interval),
        rows[0].2,
        rows[0].3
    ));
    for (label, fit, seconds, wall) in &rows[1..] {
        let m_h_all = fit["identification"]["estimates"]
            .as_array()
            .and_then(|e| e.iter().find(|e| e["param"] == "m_h"));
        let (f, i) = m_h_all.map_or((f64::NAN, None), |e| {
            (
                e["factor"].as_f64().unwrap_or(f64::NAN),
                pair(&e["interval"]),
            )
        });
        report.push_str(&format!(
            "| landfish fit --params all ({label}; m_h with the unseen directions held) | {f:.6} | {} | {seconds:.2} s fit ({wall:.2} s wall) |\n",
            show_interval(i)
        ));
    }
    report.push_str("\n| landfish fit --params all | combination | factor | 95 % interval | truth |\n|---|---|---|---|---|\n");
    for (label, name, factor, interval, truth) in &combination_rows {
        report.push_str(&format!(
            "| {label} | {name} | {factor:.6} | {} | {truth:.6} |\n",
            show_interval(*interval)
        ));
    }
    println!("{report}");
    for line in &held {
        eprintln!("xtask: holds: {line}");
    }
    eprintln!("xtask: {sysid_note}");
    if !failures.is_empty() {
        bail!("{}", failures.join("; "));
    }
    Ok(())
}

fn check(failures: &mut Vec<String>, held: &mut Vec<String>, ok: bool, what: String) {
    if ok {
        held.push(what);
    } else {
        failures.push(format!("does not hold: {what}"));
    }
}

/// Whether an unseen direction is the common scale of the four masses and
/// inertias (equal weights on m_t, m_h, i_t, i_h and none elsewhere).
fn is_mass_scale(unseen: &Value) -> bool {
    let Some(weights) = unseen["weights"].as_array() else {
        return false;
    };
    let mut names: Vec<&str> = Vec::new();
    let mut values = Vec::new();
    for w in weights {
        let (Some(name), Some(value)) = (w[0].as_str(), w[1].as_f64()) else {
            return false;
        };
        if value.abs() > 1e-6 {
            names.push(name);
            values.push(value);
        }
    }
    names.sort_unstable();
    names == ["i_h", "i_t", "m_h", "m_t"]
        && values.iter().all(|v| (v - values[0]).abs() <= 1e-3)
        && unseen["derived"] == true
}

fn pair(v: &Value) -> Option<[f64; 2]> {
    Some([v.get(0)?.as_f64()?, v.get(1)?.as_f64()?])
}

fn show_interval(i: Option<[f64; 2]>) -> String {
    i.map_or("none".to_string(), |[lo, hi]| format!("[{lo:.6}, {hi:.6}]"))
}

fn show_interval12(i: Option<[f64; 2]>) -> String {
    i.map_or("none".to_string(), |[lo, hi]| {
        format!("[{lo:.12}, {hi:.12}]")
    })
}

fn read_json(path: &Path) -> Result<Value> {
    let text =
        fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))
}

/// The `[params]` of the scenario's TOML, read by hand: the file is the
/// built-in's, one `key = number` a line (xtask parses no TOML, as
/// trajectory_check does not).
fn scenario_params(root: &Path) -> Result<Params> {
    let path = root.join(format!("models/scenarios/{SCENARIO}.toml"));
    let text =
        fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut section = "";
    let mut values = std::collections::HashMap::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.starts_with('[') {
            section = line;
        } else if section == "[params]" {
            if let Some((key, value)) = line.split_once('=') {
                let value: f64 = value.trim().parse().with_context(|| {
                    format!("{}: `{}` is not a number", path.display(), key.trim())
                })?;
                values.insert(key.trim().to_string(), value);
            }
        }
    }
    let get = |key: &str| {
        values
            .get(key)
            .copied()
            .with_context(|| format!("{}: no params.{key}", path.display()))
    };
    Ok(Params {
        m_t: get("m_t")?,
        m_h: get("m_h")?,
        i_t: get("i_t")?,
        i_h: get("i_h")?,
        a: get("a")?,
        b: get("b")?,
    })
}
