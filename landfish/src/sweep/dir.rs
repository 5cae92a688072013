//! A sweep's output directory: the marker that makes it ours, the lock
//! that keeps a second sweep out, and the per-cell journal a resumed sweep
//! continues from.
//!
//! - `DIR/.landfish-sweep` (the marker) holds the sweep's [`Manifest`];
//!   a directory that is neither missing, empty nor marked is refused.
//! - `DIR/.landfish-sweep.lock` is `flock`ed while a sweep writes there.
//! - `DIR/journal.jsonl` gets one line per finished cell (all its rows),
//!   flushed to disk as the cell ends, so that a killed sweep loses at most
//!   the cells in flight. A half-written last line is dropped on resume.
//! - `cells.csv` and `cells.json` are written atomically at the end.

use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::os::fd::AsRawFd;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::cells::Row;
use crate::error::CliError;

pub const MARKER: &str = ".landfish-sweep";
const LOCK: &str = ".landfish-sweep.lock";
pub const JOURNAL: &str = "journal.jsonl";
/// What a finished sweep writes besides the marker and journal.
const OUTPUTS: [&str; 3] = ["cells.csv", "cells.json", "provenance.json"];

/// What a sweep directory holds: matched exactly by a resumed sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub program: String,
    pub identity: String,
    pub engines: Vec<String>,
    /// (I, N) of `--shard I/N`; `None` for a whole sweep.
    pub shard: Option<(usize, usize)>,
}

/// A sweep directory, checked and locked.
pub struct SweepDir {
    dir: PathBuf,
    journal: File,
    _lock: File,
}

impl SweepDir {
    /// Opens `dir` for `manifest`. Without `resume` whatever an earlier
    /// sweep left there is cleared (it is ours to replace); with it, the
    /// earlier sweep must be this one, and its journal's cells are kept.
    /// Returns the directory and the rows already done.
    pub fn open(
        dir: &Path,
        manifest: &Manifest,
        resume: bool,
    ) -> Result<(SweepDir, Vec<Vec<Row>>), CliError> {
        let bad = |why: String| CliError::Input(format!("{}: {why}", dir.display()));
        if dir.exists() && !dir.is_dir() {
            return Err(bad("--out must be a directory, and this is a file".into()));
        }
        fs::create_dir_all(dir).map_err(|e| bad(format!("cannot create it: {e}")))?;
        let names: Vec<String> = fs::read_dir(dir)
            .map_err(|e| bad(e.to_string()))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        let marked = names.iter().any(|n| n == MARKER);
        // What a sweep killed before it wrote its marker leaves: its lock
        // and the marker's temporary file. Not the user's.
        let foreign = names
            .iter()
            .any(|n| n != LOCK && !n.starts_with(".landfish-"));
        if foreign && !marked {
            return Err(bad(
                "is neither empty nor a landfish sweep: refusing to write over it".into(),
            ));
        }
        let lock = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(dir.join(LOCK))
            .map_err(|e| bad(format!("cannot write there: {e}")))?;
        // SAFETY: flock on a descriptor this function owns.
        if unsafe { libc::flock(lock.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) } != 0 {
            return Err(bad(
                "another landfish sweep is writing there; try again when it ends".into(),
            ));
        }
        let mut done = Vec::new();
        // A marker cut short (killed while it was written) is no sweep yet.
        let before: Option<Manifest> = if marked {
            fs::read(dir.join(MARKER))
                .ok()
                .and_then(|text| serde_json::from_slice(&text).ok())
        } else {
            None
        };
        let marked = before.is_some() || (marked && !resume);
        if let (Some(before), true) = (before.as_ref(), resume) {
            if *before != *manifest {
                return Err(bad(format!(
                    "holds a different sweep ({}); --resume continues only the same spec, engines and shard",
                    differs(before, manifest)
                )));
            }
            done = read_journal(&dir.join(JOURNAL)).map_err(bad)?;
        } else if marked {
            for name in OUTPUTS.iter().chain(&[JOURNAL]) {
                match fs::remove_file(dir.join(name)) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                        return Err(bad(format!("cannot replace {name}: {e}")))
                    }
                    _ => {}
                }
            }
        }
        let mut marker = serde_json::to_vec_pretty(manifest).expect("a manifest serializes");
        marker.push(b'\n');
        crate::output::write_atomic(&dir.join(MARKER), &marker)?;
        // Rewrite the journal with only whole lines, then append to it.
        let mut kept = Vec::new();
        for rows in &done {
            kept.extend(journal_line(rows));
        }
        crate::output::write_atomic(&dir.join(JOURNAL), &kept)?;
        let journal = OpenOptions::new()
            .append(true)
            .open(dir.join(JOURNAL))
            .map_err(|e| bad(format!("{JOURNAL}: {e}")))?;
        Ok((
            SweepDir {
                dir: dir.to_path_buf(),
                journal,
                _lock: lock,
            },
            done,
        ))
    }

    /// Records a finished cell's rows, on disk before this returns.
    pub fn record(&mut self, rows: &[Row]) -> Result<(), CliError> {
        let cannot =
            |e: std::io::Error| CliError::Run(format!("{}: {JOURNAL}: {e}", self.dir.display()));
        self.journal
            .write_all(&journal_line(rows))
            .map_err(cannot)?;
        self.journal.sync_data().map_err(cannot)
    }

    pub fn path(&self) -> &Path {
        &self.dir
    }
}

fn journal_line(rows: &[Row]) -> Vec<u8> {
    let mut line = serde_json::to_vec(rows).expect("rows serialize");
    line.push(b'\n');
    line
}

/// The journal's whole lines; a last line cut short by a kill is dropped,
/// anything else unreadable is an error.
fn read_journal(path: &Path) -> Result<Vec<Vec<Row>>, String> {
    let bytes = match fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(format!("{JOURNAL}: {e}")),
    };
    let whole = match bytes.iter().rposition(|b| *b == b'\n') {
        Some(end) => &bytes[..=end],
        None => &[][..],
    };
    whole
        .split(|b| *b == b'\n')
        .filter(|line| !line.is_empty())
        .enumerate()
        .map(|(i, line)| {
            serde_json::from_slice(line).map_err(|e| format!("{JOURNAL}: line {}: {e}", i + 1))
        })
        .collect()
}

fn differs(a: &Manifest, b: &Manifest) -> String {
    if a.identity != b.identity {
        format!("spec {} there, {} now", a.identity, b.identity)
    } else if a.engines != b.engines {
        format!(
            "engines {} there, {} now",
            a.engines.join(","),
            b.engines.join(",")
        )
    } else if a.shard != b.shard {
        let show =
            |s: Option<(usize, usize)>| s.map_or("none".to_string(), |(i, n)| format!("{i}/{n}"));
        format!("shard {} there, {} now", show(a.shard), show(b.shard))
    } else {
        format!("written by {}, this is {}", a.program, b.program)
    }
}

/// Reads a finished shard's manifest and `cells.json`.
pub fn read_finished(dir: &Path) -> Result<(Manifest, Vec<u8>), CliError> {
    let bad = |why: String| CliError::Input(format!("{}: {why}", dir.display()));
    let marker = fs::read(dir.join(MARKER))
        .map_err(|_| bad("not a landfish sweep directory (no marker)".into()))?;
    let manifest: Manifest = serde_json::from_slice(&marker)
        .map_err(|e| bad(format!("{MARKER}: not a sweep manifest: {e}")))?;
    let cells = fs::read(dir.join("cells.json")).map_err(|_| {
        bad("has no cells.json: the sweep there has not finished (--resume it)".into())
    })?;
    Ok((manifest, cells))
}
