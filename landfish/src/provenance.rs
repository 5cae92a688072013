//! What produced a result: carried by `metrics.json`, every `--json`
//! output, the report's header and a sweep's `provenance.json`, so that a
//! figure can be cited with what made it. Everything else in those outputs
//! is deterministic (wall times apart); this record is what differs
//! between two otherwise identical runs.

use serde::Serialize;

/// The version of the JSON outputs' layout (`metrics.json`, `cells.json`,
/// the `--json` outputs); raised when a field changes meaning or goes.
pub const SCHEMA_VERSION: u32 = 2;

/// The build, the libraries, the machine and the time of one run.
#[derive(Debug, Clone, Serialize)]
pub struct Provenance {
    pub landfish: &'static str,
    /// The git commit the binary was built from, "unknown" outside a
    /// checkout.
    pub git_commit: &'static str,
    /// Whether tracked files differed from that commit at build time
    /// ("true", "false", or "unknown").
    pub git_dirty: &'static str,
    pub rapier2d: &'static str,
    pub mujoco_rs: &'static str,
    /// The MuJoCo library actually loaded.
    pub mujoco_library: String,
    pub rustc: &'static str,
    pub target: &'static str,
    pub cpu: String,
    pub threads: usize,
    /// When the run started, UTC (RFC 3339).
    pub time: String,
}

impl Provenance {
    /// This process's record, taken now.
    pub fn now() -> Provenance {
        Provenance {
            landfish: env!("CARGO_PKG_VERSION"),
            git_commit: env!("LANDFISH_GIT_COMMIT"),
            git_dirty: env!("LANDFISH_GIT_DIRTY"),
            rapier2d: env!("LANDFISH_RAPIER2D"),
            mujoco_rs: env!("LANDFISH_MUJOCO_RS"),
            mujoco_library: mujoco_model::library_version(),
            rustc: env!("LANDFISH_RUSTC"),
            target: env!("LANDFISH_TARGET"),
            cpu: cpu_model(),
            threads: std::thread::available_parallelism().map_or(1, usize::from),
            time: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
        }
    }

    /// One line for the report's header.
    pub fn line(&self) -> String {
        let commit: String = self.git_commit.chars().take(12).collect();
        let dirty = match self.git_dirty {
            "true" => ", with uncommitted changes",
            "false" => "",
            _ => ", work tree unknown",
        };
        format!(
            "landfish {} (commit {commit}{dirty}), rapier2d {}, mujoco-rs {}, MuJoCo {} loaded, {}, {}; run {} on {} ({} threads)",
            self.landfish,
            self.rapier2d,
            self.mujoco_rs,
            self.mujoco_library,
            self.rustc,
            self.target,
            self.time,
            self.cpu,
            self.threads
        )
    }

    pub fn value(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("provenance serializes")
    }
}

/// The CPU's model name from /proc/cpuinfo, "unknown" where there is none.
fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|text| {
            text.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".to_string())
}
