//! Project chores, run as `cargo xtask <command>` from anywhere in the
//! workspace:
//! - `setup`: makes the workspace ready to build, test and run (fetches the
//!   MuJoCo runtime when it is missing);
//! - `test`: setup, then the checks CI runs, each timed: `cargo fmt
//!   --check`, clippy with warnings denied, `cargo doc` with warnings
//!   denied, every test of the workspace, that a second build compiles
//!   nothing in a fresh clone and in a copy without `.git` (`fresh-build`),
//!   and the Python package's tests (`python/` installed into
//!   `target/python-venv`, then pytest);
//! - `report`: setup, then the main job, the cross-validation report with
//!   every engine's detection power and the MJX export replayed in MJX
//!   beside MuJoCo (`--no-mjx` leaves that out);
//! - `calibrate [ARGS]`: setup, then the full calibration study (`landfish
//!   calibrate` on 60 calibration and 360 validation seeds) into
//!   `target/landfish-calibration/`, which the report reads;
//! - `fit`: setup, then `landfish fit` of each engine on each open-loop
//!   built-in into `target/landfish-fits/`, which the report reads;
//! - `measure NAME [ARGS]`: setup, then one of the lab measurements behind
//!   the documented numbers (the `landfish-lab` binary, run as a subprocess so
//!   that xtask itself compiles no engine);
//! - `results [--check] [--store INPUT=DIR]`: the tables of
//!   docs/results.md written from the stored runs in docs/results-data/
//!   (`--check` fails where the page differs; `--store` first copies a
//!   run's outputs in);
//! - `fuzz [SECONDS]`: each fuzz target (scenario parsing; two-step switch
//!   times against the reference) for SECONDS (default 60);
//! - `test-trajectory`: `landfish compare --trajectory` on a run of the
//!   exported MJCF in the official MuJoCo Python package (CI runs it);
//! - `test-sysid`: `landfish fit --trajectory` and `mujoco.sysid` on the
//!   official MuJoCo package's run of an MJCF whose head mass was edited
//!   (CI runs it);
//! - `test-mjx`: the `mjx` export replayed in MJX and judged the same way
//!   (CI runs it);
//! - `test-slurm`: the sweep's job-array script on a single-node Slurm
//!   started for the check (installs Debian's slurm-wlm and munge where
//!   missing: meant for CI and disposable machines; CI runs it);
//! - `test-browser`: a report opened in headless chromium at 1280 px and
//!   measured as rendered (installs Debian's chromium where missing; CI
//!   runs it);
//! - `test-python`: `test`'s Python stage alone, for work on the package;
//! - `test-fresh-build`: `test`'s `fresh-build` stage alone.

mod apt;
mod browser_check;
mod fresh_build;
mod fuzz;
mod mjx_check;
mod mujoco_runtime;
mod python_env;
mod python_package;
mod results;
mod slurm_check;
mod sysid_check;
mod trajectory_check;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

use anyhow::{bail, Context, Result};

const USAGE: &str =
    "usage: cargo xtask <setup | test | report | calibrate | fit | measure NAME | results [--check] | fuzz [SECONDS] | test-trajectory | test-sysid | test-mjx | test-slurm | test-browser | test-python | test-fresh-build> \
                     [args passed on to the command]";

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<()> {
    let mut args = std::env::args().skip(1);
    let command = args.next();
    let rest: Vec<String> = args.collect();
    let root = workspace_root();
    match command.as_deref() {
        Some("setup") => setup(&root),
        Some("test") => test(&root, &rest),
        Some("report") => report(&root, rest),
        Some("calibrate") => calibrate(&root, &rest),
        Some("fit") => fit(&root),
        Some("measure") => {
            if rest.is_empty() {
                bail!("measure: name a measurement; `cargo xtask measure help` lists them");
            }
            setup(&root)?;
            cargo(
                &root,
                &["run", "--release", "--bin", "landfish-lab", "--"],
                &rest,
            )
        }
        Some("results") => results::run(&root, &rest),
        Some("fuzz") => fuzz::run(&root, &rest),
        Some("test-mjx") => timed_check(&root, "test-mjx", mjx_check::run),
        Some("test-trajectory") => timed_check(&root, "test-trajectory", trajectory_check::run),
        Some("test-sysid") => timed_check(&root, "test-sysid", sysid_check::run),
        Some("test-slurm") => timed_check(&root, "test-slurm", slurm_check::run),
        Some("test-browser") => timed_check(&root, "test-browser", browser_check::run),
        Some("test-python") => timed_check(&root, "test-python", python_package::run),
        Some("test-fresh-build") => timed_check(&root, "test-fresh-build", fresh_build::run),
        Some(other) => bail!("unknown command `{other}`; {USAGE}"),
        None => bail!("{USAGE}"),
    }
}

/// The main job: the report with every engine's detection power and, beside
/// MuJoCo on `locked`, `sine` and `heading-k5`, the `mjx` export replayed in MJX
/// (`--no-mjx` leaves it out; so do trajectories of the user's own, since
/// one `--like`/`--tolerance` judges them all).
fn report(root: &Path, rest: Vec<String>) -> Result<()> {
    setup(root)?;
    let no_mjx = rest.iter().any(|a| a == "--no-mjx");
    let mut args: Vec<String> = rest.into_iter().filter(|a| a != "--no-mjx").collect();
    let judges_own = args.iter().any(|a| {
        ["--trajectory", "--like", "--tolerance"]
            .iter()
            .any(|flag| a == flag || a.starts_with(&format!("{flag}=")))
    });
    if judges_own {
        eprintln!("xtask: trajectories of your own are given: the MJX rows are left out");
    } else if !no_mjx {
        args.extend(mjx_check::report_args(root)?);
    }
    cargo(
        root,
        &[
            "run",
            "--release",
            "--bin",
            "landfish",
            "--",
            "report",
            "--power",
        ],
        &args,
    )
}

/// The seed sets of the full calibration study and their sizes: 60 of
/// each control kind to validate on, 10 of each to calibrate on.
const CALIBRATION_STUDY: [(&str, u64); 2] = [("calibration", 60), ("validation", 360)];

/// The full calibration study, each set into
/// `target/landfish-calibration/SET/` (resumed where a run was cut short),
/// each timed; `rest` goes to `landfish calibrate` (e.g. `--shard I/N`).
fn calibrate(root: &Path, rest: &[String]) -> Result<()> {
    setup(root)?;
    for (set, count) in CALIBRATION_STUDY {
        let start = Instant::now();
        let out = root.join("target/landfish-calibration").join(set);
        let count = count.to_string();
        let out = out.display().to_string();
        cargo(
            root,
            &[
                "run",
                "--release",
                "--bin",
                "landfish",
                "--",
                "calibrate",
                "--set",
                set,
                "--count",
                &count,
                "--out",
                &out,
            ],
            rest,
        )?;
        eprintln!(
            "xtask: the {set} set took {:.0} s",
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// The engines and scenarios of the report's "which landfish each engine
/// is": every engine but the reference on each open-loop built-in, where
/// the fit needs no shooting through a feedback to be read.
const FITS: ([&str; 3], [&str; 3]) = (
    ["rapier", "rapier-impulse", "mujoco"],
    ["sine", "locked", "locked-c1-negative"],
);

/// `landfish fit --json` of each engine on each scenario of [`FITS`] into
/// `target/landfish-fits/SCENARIO-ENGINE.json`, timed.
fn fit(root: &Path) -> Result<()> {
    setup(root)?;
    let start = Instant::now();
    let dir = root.join("target/landfish-fits");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let (engines, scenarios) = FITS;
    for scenario in scenarios {
        for engine in engines {
            let out = dir
                .join(format!("{scenario}-{engine}.json"))
                .display()
                .to_string();
            cargo(
                root,
                &[
                    "run",
                    "--release",
                    "--bin",
                    "landfish",
                    "--",
                    "fit",
                    "--json",
                    "--scenario",
                    scenario,
                    "--engine",
                    engine,
                    "--out",
                    &out,
                ],
                &[],
            )?;
        }
    }
    eprintln!(
        "xtask: the fits took {:.0} s",
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Setup, then one of the checks CI runs after `test`, with its time.
fn timed_check(root: &Path, name: &str, check: fn(&Path) -> Result<()>) -> Result<()> {
    setup(root)?;
    let start = Instant::now();
    let result = check(root);
    eprintln!("xtask: {name} took {:.0} s", start.elapsed().as_secs_f64());
    result
}

fn setup(root: &Path) -> Result<()> {
    mujoco_runtime::ensure(root)
}

/// A checking stage: its name, cargo's arguments, extra environment.
type Stage<'a> = (&'a str, &'a [&'a str], &'a [(&'a str, &'a str)]);

/// The checks CI runs, in order of cost, each timed; every stage runs even
/// when an earlier one fails, so one run reports every problem. `extra`
/// goes to `cargo test`.
fn test(root: &Path, extra: &[String]) -> Result<()> {
    let total = Instant::now();
    if !stage("setup", || setup(root)) {
        bail!("setup failed: nothing else can build");
    }
    let stages: [Stage; 4] = [
        ("format", &["fmt", "--all", "--check"], &[]),
        (
            "clippy",
            &[
                "clippy",
                "--workspace",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ],
            &[],
        ),
        (
            "doc",
            &["doc", "--workspace", "--no-deps"],
            &[("RUSTDOCFLAGS", "-D warnings")],
        ),
        (
            "tests",
            &["test", "--workspace", "--release", "--no-fail-fast"],
            &[],
        ),
    ];
    let mut failed = Vec::new();
    for (name, args, env) in stages {
        let extra: &[String] = if name == "tests" { extra } else { &[] };
        if !stage(name, || cargo_with_env(root, args, extra, env)) {
            failed.push(name);
        }
    }
    if !stage("fresh-build", || fresh_build::run(root)) {
        failed.push("fresh-build");
    }
    if !stage("python", || python_package::run(root)) {
        failed.push("python");
    }
    eprintln!(
        "xtask: all stages took {:.0} s",
        total.elapsed().as_secs_f64()
    );
    if !failed.is_empty() {
        bail!("failed: {}", failed.join(", "));
    }
    Ok(())
}

/// Runs one stage, printing its time; whether it passed.
fn stage(name: &str, f: impl FnOnce() -> Result<()>) -> bool {
    eprintln!("xtask: stage `{name}`");
    let start = Instant::now();
    let result = f();
    let seconds = start.elapsed().as_secs_f64();
    match &result {
        Ok(()) => eprintln!("xtask: stage `{name}` passed in {seconds:.0} s"),
        Err(e) => eprintln!("xtask: stage `{name}` FAILED in {seconds:.0} s: {e:#}"),
    }
    result.is_ok()
}

/// The workspace root: xtask's own manifest directory's parent. `cargo run`
/// passes the manifest directory at run time; the compile-time one is only
/// the fallback, since it goes stale when the checkout is moved.
fn workspace_root() -> PathBuf {
    let manifest_dir = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    manifest_dir
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

fn cargo(root: &Path, args: &[&str], extra: &[String]) -> Result<()> {
    cargo_with_env(root, args, extra, &[])
}

fn cargo_with_env(
    root: &Path,
    args: &[&str],
    extra: &[String],
    env: &[(&str, &str)],
) -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let status = Command::new(&cargo)
        .args(args)
        .args(extra)
        .envs(env.iter().copied())
        .current_dir(root)
        .status()
        .with_context(|| format!("cannot start `{cargo}`"))?;
    if !status.success() {
        bail!("`cargo {}` failed ({status})", args.join(" "));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    /// The stored study's tables name the commands `cargo xtask calibrate`
    /// runs, so that a change of its sets cannot leave them naming others.
    #[test]
    fn the_stored_study_names_the_commands_the_study_runs() {
        let run: Vec<String> = super::CALIBRATION_STUDY
            .iter()
            .map(|(set, count)| format!("landfish calibrate --set {set} --count {count}"))
            .collect();
        assert_eq!(run, super::results::STUDY_COMMANDS);
    }
}
