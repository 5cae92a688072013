//! Output files are written atomically: into a temporary file beside the
//! target, then renamed over it, so an interrupted run never leaves a
//! truncated file that looks complete.

use std::io::Write;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use crate::error::CliError;

/// A file that will appear at `path` only when [`AtomicFile::commit`] is
/// called. Creating it checks, before any work is done, that the target's
/// directory is writable.
pub struct AtomicFile {
    path: PathBuf,
    temp: NamedTempFile,
}

impl AtomicFile {
    pub fn create(path: &Path) -> Result<AtomicFile, CliError> {
        let cannot =
            |why: String| CliError::Input(format!("{}: cannot write: {why}", path.display()));
        if path.is_dir() {
            return Err(cannot("it is a directory".to_string()));
        }
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if !dir.is_dir() {
            return Err(cannot(format!("no directory {}", dir.display())));
        }
        let temp = temp_file_in(dir).map_err(|e| cannot(e.to_string()))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            temp,
        })
    }

    /// Writes `contents` and moves the file into place.
    pub fn commit(mut self, contents: &[u8]) -> Result<(), CliError> {
        let cannot =
            |why: String| CliError::Run(format!("{}: cannot write: {why}", self.path.display()));
        self.temp
            .write_all(contents)
            .and_then(|_| self.temp.as_file().sync_all())
            .map_err(|e| cannot(e.to_string()))?;
        let path = self.path.clone();
        self.temp
            .persist(&path)
            .map_err(|e| CliError::Run(format!("{}: cannot write: {}", path.display(), e.error)))?;
        Ok(())
    }
}

/// Writes `contents` to `path` atomically.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), CliError> {
    AtomicFile::create(path)?.commit(contents)
}

/// A temporary file in `dir`, readable by all like any file the user would
/// create (tempfile's default is owner-only, which would follow the rename).
fn temp_file_in(dir: &Path) -> std::io::Result<NamedTempFile> {
    let mut builder = tempfile::Builder::new();
    builder.prefix(".landfish-");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    builder.tempfile_in(dir)
}
