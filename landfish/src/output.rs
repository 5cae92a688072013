//! Output files, written so that a user's file is never left half-written
//! and nothing that is not a file is ever replaced:
//! - a regular file or a new path: written to a temporary file beside the
//!   target, then renamed over it, so an interrupted run never leaves a
//!   truncated file that looks complete;
//! - a character device or a FIFO (`--out /dev/null`, `--out >(gzip …)`):
//!   written through, with no temporary file: renaming over it would
//!   replace the device node itself;
//! - a symbolic link: followed to its target, which is written as above;
//!   the link stays.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use crate::error::CliError;

/// A file that will appear at `path` only when [`AtomicFile::commit`] is
/// called. Creating it checks, before any work is done, that the target can
/// be written.
pub struct AtomicFile {
    path: PathBuf,
    sink: Sink,
}

enum Sink {
    /// A temporary file to rename over the target.
    Replace(NamedTempFile),
    /// A device or FIFO, opened for writing.
    Through(File),
}

impl AtomicFile {
    pub fn create(path: &Path) -> Result<AtomicFile, CliError> {
        let cannot =
            |why: String| CliError::Input(format!("{}: cannot write: {why}", path.display()));
        // A symbolic link is followed to what it points at.
        let target = match std::fs::symlink_metadata(path) {
            Ok(m) if m.file_type().is_symlink() => {
                resolve_link(path).map_err(|e| cannot(e.to_string()))?
            }
            _ => path.to_path_buf(),
        };
        if target.is_dir() {
            return Err(cannot("it is a directory".to_string()));
        }
        if let Ok(m) = std::fs::metadata(&target) {
            if !m.is_file() {
                let file = OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(|e| cannot(e.to_string()))?;
                return Ok(AtomicFile {
                    path: target,
                    sink: Sink::Through(file),
                });
            }
        }
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if !dir.is_dir() {
            return Err(cannot(format!("no directory {}", dir.display())));
        }
        let temp = temp_file_in(dir).map_err(|e| cannot(e.to_string()))?;
        crate::cleanup::register(temp.path());
        if !target.exists() {
            // A name the file system refuses (too long, a bad character)
            // would fail only at the final rename, after the whole run:
            // try it now, and leave nothing behind.
            OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&target)
                .map_err(|e| cannot(e.to_string()))?;
            std::fs::remove_file(&target).map_err(|e| cannot(e.to_string()))?;
        }
        Ok(AtomicFile {
            path: target,
            sink: Sink::Replace(temp),
        })
    }

    /// Writes `contents` and moves the file into place.
    pub fn commit(mut self, contents: &[u8]) -> Result<(), CliError> {
        self.write(contents)?;
        self.finish()
    }

    /// Appends `bytes`; nothing appears at the path before
    /// [`AtomicFile::finish`].
    pub fn write(&mut self, bytes: &[u8]) -> Result<(), CliError> {
        let result = match &mut self.sink {
            Sink::Through(file) => file.write_all(bytes),
            Sink::Replace(temp) => temp.write_all(bytes),
        };
        result.map_err(|e| self.cannot(e.to_string()))
    }

    /// Moves the written file into place.
    pub fn finish(self) -> Result<(), CliError> {
        let path = self.path.clone();
        let cannot =
            |why: String| CliError::Run(format!("{}: cannot write: {why}", path.display()));
        match self.sink {
            Sink::Through(mut file) => file.flush().map_err(|e| cannot(e.to_string())),
            Sink::Replace(temp) => {
                let temp_path = temp.path().to_path_buf();
                temp.as_file()
                    .sync_all()
                    .map_err(|e| cannot(e.to_string()))?;
                temp.persist(&path)
                    .map_err(|e| cannot(e.error.to_string()))?;
                crate::cleanup::forget(&temp_path);
                Ok(())
            }
        }
    }

    fn cannot(&self, why: String) -> CliError {
        CliError::Run(format!("{}: cannot write: {why}", self.path.display()))
    }
}

/// The path a symbolic link leads to (through any chain of links), whether
/// or not the final target exists yet.
fn resolve_link(link: &Path) -> std::io::Result<PathBuf> {
    let mut path = link.to_path_buf();
    // A bound on the chain, as the kernel has (40): a loop is an error.
    for _ in 0..40 {
        match std::fs::symlink_metadata(&path) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = std::fs::read_link(&path)?;
                path = match path.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                };
            }
            _ => return Ok(path),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

/// Writes `bytes` to standard output. A closed pipe (`| head`) is the
/// reader's choice and ends the output quietly, as Unix tools do; any other
/// failure (a full disk, a closed descriptor) is an error of the run.
pub fn to_stdout(bytes: &[u8]) -> Result<(), CliError> {
    check_stdout()?;
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(bytes).and_then(|_| stdout.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::Run(format!("standard output: {e}"))),
    }
}

/// Fails if the program was started with standard output closed (`>&-`).
/// Rust's runtime reopens a closed descriptor 0–2 on `/dev/null` before
/// `main` (read–write), so writes would vanish and a run would exit 0 with
/// its rows lost; commands that write to standard output check first. A
/// shell's `> /dev/null` opens it write-only and is left alone; a
/// read–write `/dev/null` (Python's `subprocess.DEVNULL` opens one too)
/// cannot be told apart from a closed descriptor, so the message says how
/// to discard the output on purpose.
pub fn check_stdout() -> Result<(), CliError> {
    if stdout_was_closed() {
        return Err(CliError::Run(
            "standard output is closed (or /dev/null opened read-write): give --out FILE, or --out /dev/null to discard it".to_string(),
        ));
    }
    Ok(())
}

/// Descriptor 1 is closed, or is `/dev/null` opened read–write: what the
/// runtime puts in place of a closed one.
fn stdout_was_closed() -> bool {
    // SAFETY: fcntl and fstat on descriptor 1 read its state and change
    // nothing; `st` is a valid out-pointer.
    unsafe {
        let flags = libc::fcntl(1, libc::F_GETFL);
        if flags == -1 {
            return true;
        }
        let mut st: libc::stat = std::mem::zeroed();
        if libc::fstat(1, &mut st) != 0 {
            return true;
        }
        let dev_null = (st.st_mode & libc::S_IFMT) == libc::S_IFCHR
            && libc::major(st.st_rdev) == 1
            && libc::minor(st.st_rdev) == 3;
        dev_null && (flags & libc::O_ACCMODE) == libc::O_RDWR
    }
}

/// Writes `contents` to `path` atomically.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), CliError> {
    AtomicFile::create(path)?.commit(contents)
}

/// What every temporary output file's name starts with, before the PID of
/// the process writing it.
const TEMP_PREFIX: &str = ".landfish-";

/// A temporary file in `dir`, readable by all like any file the user would
/// create (tempfile's default is owner-only, which would follow the rename).
/// Its name carries this host's name and this process's PID
/// (`.landfish-HOST-PID-XXXXXX`), so that a later write into the same
/// directory on the same host can tell a file left by a killed process
/// (SIGKILL cannot be caught) from one being written now, and remove the
/// first ([`sweep_stale`]). A PID means nothing on another host, so on a
/// shared file system (a cluster's) other hosts' files are left alone.
fn temp_file_in(dir: &Path) -> std::io::Result<NamedTempFile> {
    sweep_stale(dir);
    let mut builder = tempfile::Builder::new();
    let prefix = format!("{TEMP_PREFIX}{}-{}-", host(), std::process::id());
    builder.prefix(&prefix);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    builder.tempfile_in(dir)
}

/// Removes this program's temporary files in `dir` whose writing process is
/// gone. Only names of the exact form `.landfish-HOST-PID-XXXXXX` with this
/// host's name and a PID that no longer runs here are touched; anything
/// else is left alone.
fn sweep_stale(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let here = host();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.strip_prefix(TEMP_PREFIX))
            .and_then(|rest| {
                // HOST may hold dashes: PID and the random part are the last two.
                let mut parts = rest.rsplitn(3, '-');
                let (random, pid, host) = (parts.next()?, parts.next()?, parts.next()?);
                let random_ok =
                    random.len() == 6 && random.chars().all(|c| c.is_ascii_alphanumeric());
                (random_ok && host == here).then_some(pid)
            })
            .and_then(|pid| pid.parse::<libc::pid_t>().ok())
            .filter(|pid| *pid > 0)
        else {
            continue;
        };
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file && !running(pid) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Whether a process with this PID exists (signal 0 checks, sends nothing).
fn running(pid: libc::pid_t) -> bool {
    // SAFETY: kill with signal 0 performs the permission and existence
    // checks only.
    let rc = unsafe { libc::kill(pid, 0) };
    rc == 0 || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

/// This host's name, with anything but letters, digits, `.` and `-` as `_`
/// so that it is a safe part of a file name.
fn host() -> String {
    let mut buffer = [0u8; 256];
    // SAFETY: gethostname writes at most `len` bytes into the buffer.
    let rc = unsafe { libc::gethostname(buffer.as_mut_ptr().cast(), buffer.len()) };
    let end = buffer.iter().position(|b| *b == 0).unwrap_or(buffer.len());
    let name = if rc == 0 { &buffer[..end] } else { b"unknown" };
    String::from_utf8_lossy(name)
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect()
}
