//! `cargo xtask fuzz [SECONDS] [libFuzzer options]`: runs each fuzz target
//! for a bounded time, SECONDS each (60 by default): `scenario`
//! (fuzz/fuzz_targets/scenario.rs: parsing and validation) and
//! `two_step_times` (fuzz/fuzz_targets/two_step_times.rs: switch times on
//! the step grid against the reference).
//!
//! cargo-fuzz passes nightly-only flags to rustc; only the stable toolchain
//! is installed here, so the run sets `RUSTC_BOOTSTRAP=1`. cargo-fuzz is
//! installed from crates.io when missing. The corpus (fuzz/corpus/scenario,
//! not in git) is seeded from the built-in scenarios in models/scenarios,
//! and the TOML dictionary fuzz/scenario.dict gives the fuzzer the schema's
//! keys. The target is safe Rust, so it builds without a sanitizer: ASan
//! would find nothing more and halves the rate. Crashing inputs land in
//! fuzz/artifacts/scenario/ and the run fails.

use std::path::Path;
use std::process::Command;

use anyhow::{bail, Context, Result};

/// Each target, and whether it reads scenario text (its corpus is then
/// seeded from the built-in scenarios, and it gets the TOML dictionary).
const TARGETS: [(&str, bool); 2] = [("scenario", true), ("two_step_times", false)];
const DEFAULT_SECONDS: u64 = 60;

pub fn run(root: &Path, args: &[String]) -> Result<()> {
    let (seconds, extra) = match args.first() {
        Some(first) if !first.starts_with('-') => {
            let seconds = first
                .parse::<u64>()
                .ok()
                .filter(|s| *s > 0)
                .with_context(|| {
                    format!("SECONDS: `{first}` is not a whole number of seconds > 0")
                })?;
            (seconds, &args[1..])
        }
        _ => (DEFAULT_SECONDS, args),
    };
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    ensure_cargo_fuzz(&cargo)?;
    let fuzz_dir = root.join("fuzz");
    for (target, scenarios) in TARGETS {
        let corpus = fuzz_dir.join("corpus").join(target);
        std::fs::create_dir_all(&corpus)
            .with_context(|| format!("cannot create {}", corpus.display()))?;
        if scenarios {
            seed(&root.join("models").join("scenarios"), &corpus)?;
        }
        let mut command = Command::new(&cargo);
        command
            .args(["fuzz", "run", "--sanitizer", "none", target])
            .arg(&corpus)
            .arg("--")
            .arg(format!("-max_total_time={seconds}"))
            .arg("-timeout=10");
        if scenarios {
            command.arg(format!(
                "-dict={}",
                fuzz_dir.join("scenario.dict").display()
            ));
        }
        let status = command
            .args(extra)
            .env("RUSTC_BOOTSTRAP", "1")
            .current_dir(&fuzz_dir)
            .status()
            .with_context(|| format!("cannot start `{cargo} fuzz`"))?;
        if !status.success() {
            bail!(
                "fuzz target `{target}` failed ({status}); the input is in {}",
                fuzz_dir.join("artifacts").join(target).display()
            );
        }
    }
    Ok(())
}

/// Installs cargo-fuzz when `cargo fuzz` is not available.
fn ensure_cargo_fuzz(cargo: &str) -> Result<()> {
    let present = Command::new(cargo)
        .args(["fuzz", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if present {
        return Ok(());
    }
    eprintln!("xtask: installing cargo-fuzz");
    let status = Command::new(cargo)
        .args(["install", "cargo-fuzz", "--locked"])
        .status()
        .with_context(|| format!("cannot start `{cargo} install`"))?;
    if !status.success() {
        bail!("`cargo install cargo-fuzz` failed ({status})");
    }
    Ok(())
}

/// Copies every `*.toml` in `scenarios` into the corpus directory.
fn seed(scenarios: &Path, corpus: &Path) -> Result<()> {
    std::fs::create_dir_all(corpus)
        .with_context(|| format!("cannot create {}", corpus.display()))?;
    let entries = std::fs::read_dir(scenarios)
        .with_context(|| format!("cannot read {}", scenarios.display()))?;
    for entry in entries {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "toml") {
            let name = path.file_name().expect("a file has a name");
            let mut seed_name = std::ffi::OsString::from("seed-");
            seed_name.push(name);
            std::fs::copy(&path, corpus.join(seed_name))
                .with_context(|| format!("cannot copy {} into the corpus", path.display()))?;
        }
    }
    Ok(())
}
