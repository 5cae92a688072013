//! Temporary files and staging directories this process is writing, removed
//! if it is interrupted (SIGINT, SIGTERM, SIGHUP), so that an interrupted
//! `run --out` or `report` leaves nothing behind. (A SIGKILL cannot be
//! caught; a killed report's staging directory is swept by the next report
//! into the same target.)

use std::path::{Path, PathBuf};
use std::sync::{Mutex, Once};

static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static INSTALL: Once = Once::new();

/// Removes `path` (a file or a directory) if the process is interrupted
/// before [`forget`] is called for it.
pub fn register(path: &Path) {
    INSTALL.call_once(|| {
        // The handler runs on its own thread; failing to install it (another
        // handler already set) only loses the clean-up.
        let _ = ctrlc::set_handler(|| {
            remove_all();
            // 128 + SIGINT, as shells report an interrupted command.
            std::process::exit(130);
        });
    });
    PENDING
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(path.to_path_buf());
}

/// `path` is finished or gone: it is no longer removed on interruption.
pub fn forget(path: &Path) {
    PENDING
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .retain(|p| p != path);
}

fn remove_all() {
    let pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
    for p in pending.iter() {
        if p.is_dir() {
            let _ = std::fs::remove_dir_all(p);
        } else {
            let _ = std::fs::remove_file(p);
        }
    }
}
