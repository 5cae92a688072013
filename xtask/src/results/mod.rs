//! `cargo xtask results`: the tables of docs/results.md written from the
//! stored runs in docs/results-data/, so that a measured number on that
//! page is the run's, not a copy that can drift from it.
//!
//! Each table sits between two markers,
//! `<!-- results:NAME … -->` and `<!-- end results:NAME -->`; what lies
//! between is this module's to write, with the command that made the run
//! and the run's provenance beside the table. The rest of the page is
//! hand-written and left as it is.
//!
//! - `cargo xtask results` rewrites every table from the stored inputs;
//! - `--check` writes nothing and fails, naming each table, where the page
//!   differs from what its generator writes (a test runs it);
//! - `--store INPUT=DIR` first copies a run's outputs from DIR into
//!   docs/results-data/ as INPUT (`report`: a report's directory;
//!   `calibration-set`, `validation-subset`, `validation-60`,
//!   `validation-set`, `validation-fresh`, `validation-fresh-360`,
//!   `validation-fresh-300`, `study-calibration`, `study-validation`:
//!   a calibration study's; `fits`:
//!   `cargo xtask fit`'s),
//!   then rewrites;
//! - `--docs DIR` works on DIR/results.md and DIR/results-data/ instead
//!   of the workspace's docs/.

mod blocks;
mod calibration;
mod fits;
mod provenance;
mod report;

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use blocks::Page;

/// A stored run: where its files live under results-data/, which of a
/// run's files are kept, and the command that makes it.
pub struct Input {
    pub name: &'static str,
    /// Files copied by `--store` (the directory's `*.json` where empty).
    pub files: &'static [&'static str],
    pub command: &'static str,
}

/// What a calibration study leaves that its table is written from.
const STUDY_FILES: &[&str] = &["calibration.json", "calibration.md"];

/// A calibration study's stored run, made by `command`.
const fn study(name: &'static str, command: &'static str) -> Input {
    Input {
        name,
        files: STUDY_FILES,
        command,
    }
}

const REPORT: Input = Input {
    name: "report",
    files: &["metrics.json"],
    command: "cargo xtask report",
};
/// The commands of the full study's two sets, as `cargo xtask calibrate`
/// runs them (`CALIBRATION_STUDY` in main.rs; a test holds the two equal).
pub const STUDY_COMMANDS: [&str; 2] = [
    "landfish calibrate --set calibration --count 60",
    "landfish calibrate --set validation --count 360",
];

const CALIBRATION_SET: Input = study("calibration-set", STUDY_COMMANDS[0]);
const VALIDATION_SUBSET: Input = study(
    "validation-subset",
    "landfish calibrate --set validation --count 24 --no-mutants",
);
const VALIDATION_60: Input = study(
    "validation-60",
    "landfish calibrate --set validation --count 60",
);
const VALIDATION_SET: Input = study("validation-set", STUDY_COMMANDS[1]);
const VALIDATION_FRESH: Input = study(
    "validation-fresh",
    "landfish calibrate --set validation --skip 360 --count 60",
);
const VALIDATION_FRESH_360: Input = study(
    "validation-fresh-360",
    "landfish calibrate --set validation --skip 420 --count 360",
);
const VALIDATION_FRESH_300: Input = study(
    "validation-fresh-300",
    "landfish calibrate --set validation --skip 780 --count 300",
);
/// The full study's calibration set, from one `cargo xtask calibrate`
/// with the validation set below (`calibration-set` and `validation-set`
/// are earlier runs of the same commands, kept for the pages that cite
/// them).
const STUDY_CALIBRATION: Input = study("study-calibration", STUDY_COMMANDS[0]);
/// The full study's validation set, from the same run as
/// [`STUDY_CALIBRATION`].
const STUDY_VALIDATION: Input = study("study-validation", STUDY_COMMANDS[1]);
const FITS: Input = Input {
    name: "fits",
    files: &[],
    command: "cargo xtask fit",
};

const INPUTS: [&Input; 11] = [
    &REPORT,
    &CALIBRATION_SET,
    &VALIDATION_SUBSET,
    &VALIDATION_60,
    &VALIDATION_SET,
    &VALIDATION_FRESH,
    &VALIDATION_FRESH_360,
    &VALIDATION_FRESH_300,
    &STUDY_CALIBRATION,
    &STUDY_VALIDATION,
    &FITS,
];

/// A generated table: its marker's name, the stored run it is written
/// from, and the function that writes it from that run's directory.
struct Table {
    name: &'static str,
    input: &'static Input,
    write: fn(&Path, &Input) -> Result<String>,
}

const TABLES: [Table; 14] = [
    Table {
        name: "agreement",
        input: &REPORT,
        write: report::agreement,
    },
    Table {
        name: "convergence",
        input: &REPORT,
        write: report::convergence,
    },
    Table {
        name: "power",
        input: &REPORT,
        write: report::power,
    },
    Table {
        name: "claims",
        input: &REPORT,
        write: report::claims,
    },
    Table {
        name: "calibration-set",
        input: &CALIBRATION_SET,
        write: calibration::table,
    },
    Table {
        name: "validation-subset",
        input: &VALIDATION_SUBSET,
        write: calibration::table,
    },
    Table {
        name: "validation-60",
        input: &VALIDATION_60,
        write: calibration::table,
    },
    Table {
        name: "validation-set",
        input: &VALIDATION_SET,
        write: calibration::table,
    },
    Table {
        name: "validation-fresh",
        input: &VALIDATION_FRESH,
        write: calibration::table,
    },
    Table {
        name: "validation-fresh-360",
        input: &VALIDATION_FRESH_360,
        write: calibration::table,
    },
    Table {
        name: "validation-fresh-300",
        input: &VALIDATION_FRESH_300,
        write: calibration::table,
    },
    Table {
        name: "study-calibration",
        input: &STUDY_CALIBRATION,
        write: calibration::table,
    },
    Table {
        name: "study-validation",
        input: &STUDY_VALIDATION,
        write: calibration::table,
    },
    Table {
        name: "fits",
        input: &FITS,
        write: fits::table,
    },
];

pub fn run(root: &Path, args: &[String]) -> Result<()> {
    let mut check = false;
    let mut docs = root.join("docs");
    let mut stores = Vec::new();
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--check" => check = true,
            "--docs" => {
                docs = PathBuf::from(args.next().context("--docs needs a directory")?);
            }
            "--store" => {
                let spec = args.next().context("--store needs INPUT=DIR")?;
                let (name, dir) = spec
                    .split_once('=')
                    .with_context(|| format!("--store {spec}: give INPUT=DIR"))?;
                let input = INPUTS
                    .iter()
                    .find(|i| i.name == name)
                    .with_context(|| {
                        let names: Vec<_> = INPUTS.iter().map(|i| i.name).collect();
                        format!("--store {name}: no such input; one of {}", names.join(", "))
                    })?;
                stores.push((*input, PathBuf::from(dir)));
            }
            other => bail!("results: unknown argument `{other}`; results [--check] [--store INPUT=DIR] [--docs DIR]"),
        }
    }
    if check && !stores.is_empty() {
        bail!("results: --check writes nothing, so it takes no --store");
    }
    let data = docs.join("results-data");
    for (input, from) in &stores {
        store(input, from, &data.join(input.name))?;
    }
    let page_path = docs.join("results.md");
    let text = std::fs::read_to_string(&page_path)
        .with_context(|| format!("cannot read {}", page_path.display()))?;
    let mut page = Page::parse(&text).with_context(|| page_path.display().to_string())?;
    let names: Vec<_> = TABLES.iter().map(|t| t.name).collect();
    page.only(&names)
        .with_context(|| page_path.display().to_string())?;
    let mut stale = Vec::new();
    for table in &TABLES {
        let dir = data.join(table.input.name);
        let body = (table.write)(&dir, table.input)
            .with_context(|| format!("table `{}` from {}", table.name, dir.display()))?;
        if page.replace(table.name, &block_text(table, &body))? {
            stale.push(table.name);
        }
    }
    if check {
        if !stale.is_empty() {
            bail!(
                "{}: the tables {} differ from what `cargo xtask results` writes from {}: \
                 edit the stored run, not the table, and run it",
                page_path.display(),
                stale.join(", "),
                data.display()
            );
        }
        eprintln!(
            "xtask: every table of {} is its stored run's",
            page_path.display()
        );
        return Ok(());
    }
    std::fs::write(&page_path, page.text())
        .with_context(|| format!("cannot write {}", page_path.display()))?;
    eprintln!(
        "xtask: {} tables written into {} ({} changed)",
        TABLES.len(),
        page_path.display(),
        stale.len()
    );
    Ok(())
}

/// What goes between a table's markers: where it comes from, then the
/// table.
fn block_text(table: &Table, body: &str) -> String {
    format!(
        "<!-- results:{name} is written by `cargo xtask results` from docs/results-data/{input}/: \
         edit the run, not this text -->\n{body}<!-- end results:{name} -->",
        name = table.name,
        input = table.input.name,
    )
}

/// Copies the kept files of a run's output directory `from` into `to`,
/// replacing what was stored before only once every file is there and
/// each JSON file parses: a wrong DIR leaves the stored run as it was.
fn store(input: &Input, from: &Path, to: &Path) -> Result<()> {
    let files: Vec<PathBuf> = if input.files.is_empty() {
        let mut found: Vec<_> = std::fs::read_dir(from)
            .with_context(|| format!("--store {}: cannot read {}", input.name, from.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "json"))
            .collect();
        found.sort();
        found
    } else {
        input.files.iter().map(|f| from.join(f)).collect()
    };
    if files.is_empty() {
        bail!(
            "--store {}: {} holds no JSON output",
            input.name,
            from.display()
        );
    }
    for file in &files {
        if file.extension().is_some_and(|e| e == "json") {
            provenance::read_json(file).with_context(|| format!("--store {}", input.name))?;
        } else if !file.is_file() {
            bail!("--store {}: {} is missing", input.name, file.display());
        }
    }
    let parent = to.parent().context("a stored run has a parent directory")?;
    std::fs::create_dir_all(parent)
        .with_context(|| format!("cannot create {}", parent.display()))?;
    let staged = parent.join(format!(".{}.new", input.name));
    if staged.exists() {
        std::fs::remove_dir_all(&staged)
            .with_context(|| format!("cannot clear {}", staged.display()))?;
    }
    std::fs::create_dir_all(&staged)
        .with_context(|| format!("cannot create {}", staged.display()))?;
    for file in &files {
        let name = file.file_name().context("a file has a name")?;
        std::fs::copy(file, staged.join(name))
            .with_context(|| format!("--store {}: cannot copy {}", input.name, file.display()))?;
    }
    if to.exists() {
        std::fs::remove_dir_all(to).with_context(|| format!("cannot clear {}", to.display()))?;
    }
    std::fs::rename(&staged, to)
        .with_context(|| format!("cannot move {} to {}", staged.display(), to.display()))?;
    eprintln!(
        "xtask: stored {} file(s) of {} as {}",
        files.len(),
        from.display(),
        to.display()
    );
    Ok(())
}
