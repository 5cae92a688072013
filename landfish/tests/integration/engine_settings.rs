//! Engine settings in engine names (`mujoco[impratio=10]`,
//! `rapier[substeps=8]+m_h*1.02`): lists split at top-level commas, mutant
//! factors with exponents, one-line refusals, real runs that differ from
//! the defaults, the exported MJCF, and the file names a report makes of
//! such names.

use std::fs;

use crate::common::{landfish, stderr, stdout};

/// The engines of a `compare --json` document, by name.
fn engines_of(json: &str) -> Vec<String> {
    let v: serde_json::Value = serde_json::from_str(json).expect("compare --json parses");
    v["engines"]
        .as_object()
        .expect("an engines object")
        .keys()
        .cloned()
        .collect()
}

#[test]
fn lists_split_at_top_level_commas_and_factors_keep_their_exponents() {
    let o = landfish(&[
        "compare",
        "--scenario",
        "locked",
        "--duration",
        "0.2",
        "--no-refine",
        "--json",
        "--engines",
        "mujoco[cone=pyramidal, impratio=10.0],rapier+m_h*1e+0, analytic",
    ]);
    assert!(o.status.code().is_some_and(|c| c != 2), "{}", stderr(&o));
    let mut names = engines_of(&stdout(&o));
    names.sort();
    // The settings in canonical order and spelling; the factor as given.
    assert_eq!(
        names,
        [
            "analytic",
            "mujoco[impratio=10,cone=pyramidal]",
            "rapier+m_h*1e+0"
        ]
    );
}

#[test]
fn a_bad_setting_is_one_line_naming_the_key_and_the_engine_exit_2() {
    let cases: [(&[&str], &str, &str); 9] = [
        (&["--engine", "mujoco[foo=1]"], "foo", "mujoco"),
        (&["--engine", "mujoco[impratio=-1]"], "impratio", "mujoco"),
        (
            &["--engine", "mujoco[noslip_iterations=2.5]"],
            "noslip_iterations",
            "mujoco",
        ),
        (&["--engine", "mujoco[cone=round]"], "cone", "mujoco"),
        (
            &["--engine", "mujoco[impratio=1,impratio=2]"],
            "impratio",
            "mujoco",
        ),
        (
            &["--engine", "mujoco[timeconst=0.02,timeconst_steps=2]"],
            "timeconst_steps",
            "mujoco",
        ),
        (&["--engine", "rapier[impratio=1]"], "impratio", "rapier"),
        (
            &["--engine", "analytic[substeps=2]"],
            "substeps",
            "analytic",
        ),
        (
            &["--engine", "analytic-adaptive[substeps=2]"],
            "substeps",
            "analytic-adaptive",
        ),
    ];
    for (engine, key, name) in cases {
        let mut args = vec!["run", "--scenario", "locked", "--duration", "0.01"];
        args.extend_from_slice(engine);
        let o = landfish(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{engine:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{engine:?}: {err}");
        assert!(
            err.contains(&format!("`{key}`")),
            "{engine:?} names {key}: {err}"
        );
        assert!(
            err.contains(&format!("{name} ")) || err.contains(&format!("{name}'s")),
            "{engine:?} names {name}: {err}"
        );
        assert!(o.stdout.is_empty(), "{engine:?}: nothing written");
    }
    // The same refusal through every flag that takes a list of names.
    for command in ["compare", "converge", "power", "sweep"] {
        let mut args = vec![command];
        if command == "sweep" {
            args.extend(["--spec", "gaits-small", "--out", "/nonexistent/never-made"]);
        } else {
            args.extend(["--scenario", "locked"]);
        }
        args.extend(["--engines", "rapier,mujoco[impratio=0]"]);
        let o = landfish(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{command}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{command}: {err}");
        assert!(err.contains("mujoco's `impratio`"), "{command}: {err}");
    }
    let o = landfish(&[
        "compare",
        "--scenario",
        "locked",
        "--trajectory",
        "/nonexistent.csv",
        "--like",
        "rapier[pgs_iterations=0]",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("rapier's `pgs_iterations`"),
        "{}",
        stderr(&o)
    );
}

fn run_csv(engine: &str) -> String {
    let o = landfish(&[
        "run",
        "--scenario",
        "sine",
        "--duration",
        "1",
        "--engine",
        engine,
    ]);
    assert_eq!(o.status.code(), Some(0), "{engine}: {}", stderr(&o));
    stdout(&o)
}

#[test]
fn settings_change_the_run_and_mujocos_defaults_run() {
    let default = run_csv("mujoco");
    let pyramidal = run_csv("mujoco[cone=pyramidal]");
    assert_eq!(default.lines().count(), pyramidal.lines().count());
    assert_ne!(default, pyramidal, "the pyramidal cone is another model");
    // Asked for in full, today's defaults are the default run.
    assert_eq!(
        run_csv("mujoco[cone=elliptic,impratio=1,timeconst_steps=2]"),
        default
    );
    let defaults = run_csv("mujoco[defaults]");
    assert_ne!(defaults, default);
    let rows = defaults.lines().count();
    assert_eq!(rows, default.lines().count(), "the whole run, to the end");
}

#[test]
fn compare_runs_and_names_engines_with_settings_and_mutants() {
    let o = landfish(&[
        "compare",
        "--scenario",
        "locked",
        "--duration",
        "0.5",
        "--no-refine",
        "--engines",
        "mujoco[impratio=10],rapier[substeps=8]+m_h*1.02",
    ]);
    // Inconclusive without the refined runs, or a verdict: anything but
    // bad input or a failed run.
    assert!(matches!(o.status.code(), Some(0 | 3 | 4)), "{}", stderr(&o));
    let out = stdout(&o);
    for name in ["mujoco[impratio=10]", "rapier[substeps=8]+m_h*1.02"] {
        assert!(
            out.lines().any(|l| l.starts_with(name)),
            "{name} is a row of the table:\n{out}"
        );
    }
}

#[test]
fn the_exported_mjcf_holds_the_settings_and_the_same_bytes_twice() {
    let dir = tempfile::tempdir().unwrap();
    let export = |file: &str, engine: &str| {
        let path = dir.path().join(file);
        let o = landfish(&[
            "export-mjcf",
            "--scenario",
            "locked",
            "--engine",
            engine,
            "--out",
            path.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{engine}: {}", stderr(&o));
        fs::read_to_string(path).unwrap()
    };
    let name = "mujoco[cone=pyramidal,impratio=3]";
    let first = export("a.xml", name);
    assert_eq!(first, export("b.xml", name), "two exports differ");
    let option = first
        .lines()
        .find(|l| l.trim_start().starts_with("<option "))
        .expect("an <option>");
    assert!(option.contains("cone=\"pyramidal\""), "{option}");
    assert!(option.contains("impratio=\"3.0\""), "{option}");
    let default = export("c.xml", "mujoco");
    assert!(default.contains("cone=\"elliptic\" impratio=\"1.0\""));
    let defaults = export("d.xml", "mujoco[defaults]");
    assert!(defaults.contains("solref=\"0.02 1.0\" solimp=\"0.9 0.95 0.001 0.5 2.0\""));
    assert!(defaults.contains("noslip_iterations=\"0\""));
    for bad in ["rapier", "mujoco+m_h*1.02", "mujoco[cone=round]"] {
        let path = dir.path().join("bad.xml");
        let o = landfish(&[
            "export-mjcf",
            "--scenario",
            "locked",
            "--engine",
            bad,
            "--out",
            path.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        assert!(
            stderr(&o).starts_with("landfish: --engine:"),
            "{}",
            stderr(&o)
        );
        assert!(!path.exists(), "{bad}: no file");
    }
}

#[test]
fn a_report_names_the_files_of_such_engines_without_brackets_or_operators() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report");
    let o = landfish(&[
        "report",
        "--engines",
        "analytic,analytic+m_h*1e+0",
        "--out",
        report.to_str().unwrap(),
    ]);
    assert!(matches!(o.status.code(), Some(0 | 3 | 4)), "{}", stderr(&o));
    let runs = report.join("runs").join("locked");
    let mut files: Vec<String> = fs::read_dir(&runs)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "analytic-adaptive.csv",
            "analytic.csv",
            "analytic~pm_h~x1e~p0.csv"
        ]
    );
    // The name itself is kept where it is data: in metrics.json.
    let metrics = fs::read_to_string(report.join("metrics.json")).unwrap();
    assert!(metrics.contains("\"analytic+m_h*1e+0\""));
}

#[test]
fn a_sweep_runs_engines_with_settings_by_their_names() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("tiny.toml");
    fs::write(
        &spec,
        "name = \"tiny\"\nbase = \"sine\"\nset = { duration = 1.0 }\n\
         [[axes]]\nkey = \"params.m_h\"\nvalues = [1.5, 2.0]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = landfish(&[
        "sweep",
        "--spec",
        spec.to_str().unwrap(),
        "--engines",
        "mujoco[impratio=10,cone=pyramidal],rapier[pgs_iterations=2]",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = fs::read_to_string(out.join("cells.csv")).unwrap();
    // A name with a comma is one quoted CSV field.
    assert!(
        csv.contains("\"mujoco[impratio=10,cone=pyramidal]\""),
        "{csv}"
    );
    assert!(csv.contains(",rapier[pgs_iterations=2],"), "{csv}");
}

#[test]
fn a_trajectory_is_judged_like_an_engine_with_settings_shown_once() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("elsewhere.csv");
    let o = landfish(&[
        "run",
        "--engine",
        "mujoco",
        "--scenario",
        "locked",
        "--duration",
        "1",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = landfish(&[
        "compare",
        "--scenario",
        "locked",
        "--duration",
        "1",
        "--trajectory",
        csv.to_str().unwrap(),
        "--like",
        "mujoco[impratio=10.0]",
        "--engines",
        "mujoco[impratio=1e1]",
    ]);
    assert!(matches!(o.status.code(), Some(0 | 3 | 4)), "{}", stderr(&o));
    let out = stdout(&o);
    // The engine of --like and of --engines are one engine, one row.
    let rows = out
        .lines()
        .filter(|l| l.starts_with("mujoco[impratio=10] "))
        .count();
    assert_eq!(rows, 1, "{out}");
    assert!(out.lines().any(|l| l.starts_with("elsewhere ")), "{out}");
}
