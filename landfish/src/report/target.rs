//! Where a report goes, so that a report directory is always one whole
//! report: the old one or the new one, never a mix, and never a directory
//! of the user's own files overwritten.
//!
//! - The target must be missing, empty, or a report this program wrote
//!   (it holds [`MARKER`]; a report written before the marker existed is
//!   recognised by its layout: nothing but `index.html`, `metrics.json`,
//!   `plots/` and `runs/`). Anything else is refused before any run.
//! - A lock beside the target (`flock` on `.NAME.landfish-lock`) makes a
//!   second report into the same directory refuse at once.
//! - The report is written into a fresh staging directory beside the target
//!   and swapped in at the end with one `renameat2(RENAME_EXCHANGE)`: a kill
//!   at any moment leaves the old report whole or the new one. Staging
//!   directories left by a killed report are removed by the next one.

use std::fs::{self, File, OpenOptions};
use std::os::fd::AsRawFd;
use std::path::{Path, PathBuf};

use crate::error::CliError;

/// The file that marks a directory as a report of this program.
pub const MARKER: &str = ".landfish-report";
/// What a report written before the marker existed contains.
const LEGACY_LAYOUT: [&str; 4] = ["index.html", "metrics.json", "plots", "runs"];

/// A report target checked and locked, with its staging directory.
pub struct Target {
    target: PathBuf,
    staging: PathBuf,
    /// Held open for the lock; released when dropped.
    _lock: File,
}

impl Target {
    /// Checks `target`, takes its lock and makes a staging directory.
    pub fn prepare(target: &Path) -> Result<Target, CliError> {
        let bad = |why: String| CliError::Input(format!("{}: {why}", target.display()));
        if target.exists() && !target.is_dir() {
            return Err(bad(
                "--out must be a directory, and this is a file".to_string()
            ));
        }
        if target.is_dir() && !is_ours(target).map_err(|e| bad(e.to_string()))? {
            return Err(bad(
                "is neither empty nor a landfish report: refusing to write over it".to_string(),
            ));
        }
        let name = target
            .file_name()
            .ok_or_else(|| bad("--out must name a directory".to_string()))?
            .to_string_lossy()
            .into_owned();
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent)
            .map_err(|e| bad(format!("cannot create {}: {e}", parent.display())))?;
        let lock_path = parent.join(format!(".{name}.landfish-lock"));
        let lock = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(|e| bad(format!("cannot write beside it: {e}")))?;
        // SAFETY: flock on a descriptor this function owns.
        if unsafe { libc::flock(lock.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) } != 0 {
            return Err(bad(
                "another landfish report is being written there; try again when it ends"
                    .to_string(),
            ));
        }
        let prefix = format!(".{name}.landfish-new-");
        sweep_stale(&parent, &prefix);
        let staging = tempfile::Builder::new()
            .prefix(&prefix)
            .tempdir_in(&parent)
            .map_err(|e| bad(format!("cannot write beside it: {e}")))?
            .keep();
        crate::cleanup::register(&staging);
        fs::write(staging.join(MARKER), "a landfish report\n")
            .map_err(|e| bad(format!("cannot write beside it: {e}")))?;
        Ok(Target {
            target: target.to_path_buf(),
            staging,
            _lock: lock,
        })
    }

    /// The directory to write the report into.
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// Swaps the finished report in for the old one (or moves it into
    /// place), then removes the old one.
    pub fn commit(self) -> Result<(), CliError> {
        let cannot = |e: std::io::Error| {
            CliError::Run(format!(
                "{}: cannot put the report in place: {e}",
                self.target.display()
            ))
        };
        if self.target.exists() {
            exchange(&self.staging, &self.target).map_err(cannot)?;
            // The staging path now holds the old report.
            fs::remove_dir_all(&self.staging).map_err(cannot)?;
        } else {
            fs::rename(&self.staging, &self.target).map_err(cannot)?;
        }
        crate::cleanup::forget(&self.staging);
        Ok(())
    }
}

impl Drop for Target {
    /// A report that did not finish leaves no staging directory.
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.staging);
    }
}

/// Empty, marked, or in the layout of an earlier report.
fn is_ours(dir: &Path) -> std::io::Result<bool> {
    let names: Vec<String> = fs::read_dir(dir)?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<Result<_, _>>()?;
    Ok(names.is_empty()
        || names.iter().any(|n| n == MARKER)
        || (names.iter().all(|n| LEGACY_LAYOUT.contains(&n.as_str()))
            && names.iter().any(|n| n == "index.html")
            && names.iter().any(|n| n == "metrics.json")))
}

/// Removes staging directories of earlier reports into the same target
/// that were killed before they finished (the lock is held, so none is in
/// use).
fn sweep_stale(parent: &Path, prefix: &str) {
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        if e.file_name().to_string_lossy().starts_with(prefix) {
            let _ = fs::remove_dir_all(e.path());
        }
    }
}

/// Swaps two paths in one step (Linux `renameat2` with `RENAME_EXCHANGE`).
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        CString::new(p.as_os_str().as_bytes())
            .map_err(|_| std::io::Error::other("a path with a NUL byte"))
    };
    let (a, b) = (c(a)?, c(b)?);
    // SAFETY: two valid NUL-terminated paths, relative to the working
    // directory.
    let rc = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if rc == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}
