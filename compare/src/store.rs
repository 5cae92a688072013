//! Where a comparison keeps the runs it measures.
//!
//! A comparison reads each run several times (differences, shadow windows,
//! outcomes, the torque check, the extrapolation), and holds several at once:
//! the reference, the engine's run and, for the model error, its runs at
//! dt/2 and dt/4. In memory a sample takes 128 bytes, so a comparison of a
//! 1e7-sample run would hold gigabytes. A run longer than [`MEMORY_SAMPLES`]
//! goes to an unlinked temporary file instead (in the system's temporary
//! directory, `TMPDIR`), written once as it is made and read back in passes
//! of [`CHUNK`] samples: memory no longer grows with the run's length, disk
//! takes [`SAMPLE_BYTES`] a sample and is freed when the run is dropped.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::os::unix::fs::FileExt;
use std::sync::{Arc, Mutex};

use models::{Engine, EngineError, Recorded, Sample, Scenario, Switch, Trajectory};

use crate::error::CompareError;

/// Where runs are kept.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Storage {
    /// Every run in memory, as a [`Trajectory`] (the report, which plots
    /// and writes them).
    Memory,
    /// Every run on disk (tests of the disk path).
    Disk,
    /// In memory up to [`MEMORY_SAMPLES`] samples, on disk above.
    Auto,
}

/// The longest run [`Storage::Auto`] keeps in memory: 25.6 MB a run, so
/// that a comparison of several engines with their refinements stays well
/// under 1 GB; every built-in is far shorter (at most 6,001 samples).
pub const MEMORY_SAMPLES: usize = 200_000;

/// The fields of a sample on disk, each an f64, in
/// [`Sample::FIELDS`] order (τ NaN where there is none).
const FIELDS: usize = Sample::FIELDS.len();
/// Bytes a sample takes on disk.
pub const SAMPLE_BYTES: usize = FIELDS * 8;
/// Samples read per pass of the file (480 kB).
pub const CHUNK: usize = 4096;

impl Storage {
    /// Whether a run of `scenario` goes to disk.
    pub fn on_disk(self, scenario: &Scenario) -> bool {
        match self {
            Storage::Memory => false,
            Storage::Disk => true,
            Storage::Auto => scenario.sample_count() > MEMORY_SAMPLES,
        }
    }
}

/// A run kept by the comparison.
#[derive(Debug, Clone)]
pub enum Kept {
    Memory(Trajectory),
    Disk(Arc<OnDisk>),
}

impl Kept {
    /// The run as a trajectory, where it is in memory.
    pub fn trajectory(&self) -> Option<&Trajectory> {
        match self {
            Kept::Memory(t) => Some(t),
            Kept::Disk(_) => None,
        }
    }

    /// The run as a trajectory, where it is in memory.
    pub fn into_trajectory(self) -> Option<Trajectory> {
        match self {
            Kept::Memory(t) => Some(t),
            Kept::Disk(_) => None,
        }
    }

    /// An error if reading the run back from disk failed since it was
    /// written: the passes that read it then saw fewer samples.
    pub fn check(&self) -> Result<(), CompareError> {
        match self {
            Kept::Memory(_) => Ok(()),
            Kept::Disk(d) => d.check(),
        }
    }
}

impl Recorded for Kept {
    fn samples(&self) -> Box<dyn Iterator<Item = Sample> + '_> {
        match self {
            Kept::Memory(t) => Recorded::samples(t),
            Kept::Disk(d) => d.samples(),
        }
    }

    fn len(&self) -> usize {
        match self {
            Kept::Memory(t) => t.samples.len(),
            Kept::Disk(d) => d.len,
        }
    }

    fn first(&self) -> Sample {
        match self {
            Kept::Memory(t) => t.samples[0],
            Kept::Disk(d) => d.first,
        }
    }

    fn last(&self) -> Sample {
        match self {
            Kept::Memory(t) => *t.last(),
            Kept::Disk(d) => d.last,
        }
    }

    fn switches(&self) -> &[Switch] {
        match self {
            Kept::Memory(t) => &t.switches,
            Kept::Disk(d) => &d.switches,
        }
    }
}

/// A run in an unlinked temporary file.
#[derive(Debug)]
pub struct OnDisk {
    file: File,
    len: usize,
    first: Sample,
    last: Sample,
    switches: Vec<Switch>,
    /// The first error reading the file back, if any.
    read_error: Mutex<Option<String>>,
}

impl OnDisk {
    fn samples(&self) -> Box<dyn Iterator<Item = Sample> + '_> {
        Box::new(Reader {
            run: self,
            next: 0,
            chunk: Vec::new(),
            at: 0,
            bytes: Vec::new(),
        })
    }

    fn check(&self) -> Result<(), CompareError> {
        let error = self.read_error.lock().unwrap_or_else(|e| e.into_inner());
        match error.as_ref() {
            None => Ok(()),
            Some(e) => Err(CompareError::Storage(format!(
                "reading a run back from its temporary file: {e}"
            ))),
        }
    }
}

/// Reads an [`OnDisk`] run back a chunk at a time; a read error ends the
/// samples early and is kept for [`Kept::check`].
struct Reader<'a> {
    run: &'a OnDisk,
    /// Index of the first sample not yet read from the file.
    next: usize,
    chunk: Vec<Sample>,
    at: usize,
    bytes: Vec<u8>,
}

impl Iterator for Reader<'_> {
    type Item = Sample;

    fn next(&mut self) -> Option<Sample> {
        if self.at == self.chunk.len() {
            let n = CHUNK.min(self.run.len - self.next);
            if n == 0 {
                return None;
            }
            self.bytes.resize(n * SAMPLE_BYTES, 0);
            let offset = (self.next * SAMPLE_BYTES) as u64;
            if let Err(e) = self.run.file.read_exact_at(&mut self.bytes, offset) {
                let mut error = self
                    .run
                    .read_error
                    .lock()
                    .unwrap_or_else(|e| e.into_inner());
                error.get_or_insert(e.to_string());
                self.next = self.run.len;
                return None;
            }
            self.chunk.clear();
            self.chunk
                .extend(self.bytes.chunks_exact(SAMPLE_BYTES).map(decode));
            self.next += n;
            self.at = 0;
        }
        self.at += 1;
        Some(self.chunk[self.at - 1])
    }
}

fn encode(s: &Sample, out: &mut impl Write) -> io::Result<()> {
    for f in s.values() {
        out.write_all(&f.to_le_bytes())?;
    }
    Ok(())
}

fn decode(bytes: &[u8]) -> Sample {
    let mut v = [0.0; FIELDS];
    for (f, b) in v.iter_mut().zip(bytes.chunks_exact(8)) {
        *f = f64::from_le_bytes(b.try_into().expect("a field is 8 bytes"));
    }
    Sample::from_values(v)
}

/// Why recording a run stopped.
enum Stop {
    Engine(EngineError),
    Io(io::Error),
}

impl From<EngineError> for Stop {
    fn from(e: EngineError) -> Self {
        Stop::Engine(e)
    }
}

/// Runs `scenario` on `engine`, keeping the run as `storage` says. The
/// inner error is the engine's (a run that did not finish is an outcome);
/// the outer one the disk's.
pub fn record(
    engine: &dyn Engine,
    scenario: &Scenario,
    storage: Storage,
) -> Result<Result<Kept, EngineError>, CompareError> {
    if !storage.on_disk(scenario) {
        return Ok(models::run(engine, scenario).map(Kept::Memory));
    }
    let disk = |e: io::Error| {
        CompareError::Storage(format!(
            "keeping a run of {} on {} in a temporary file under {}: {e}",
            scenario.name,
            engine.name(),
            std::env::temp_dir().display()
        ))
    };
    let file = tempfile::tempfile().map_err(disk)?;
    let mut out = BufWriter::new(file.try_clone().map_err(disk)?);
    let (mut len, mut first, mut last) = (0usize, None, None);
    let switches = models::run_each(engine, scenario, |s: &Sample| -> Result<(), Stop> {
        encode(s, &mut out).map_err(Stop::Io)?;
        len += 1;
        first.get_or_insert(*s);
        last = Some(*s);
        Ok(())
    });
    let switches = match switches {
        Ok(switches) => switches,
        Err(Stop::Engine(e)) => return Ok(Err(e)),
        Err(Stop::Io(e)) => return Err(disk(e)),
    };
    out.flush().map_err(disk)?;
    drop(out);
    let (Some(first), Some(last)) = (first, last) else {
        unreachable!("a run has its t = 0 sample");
    };
    Ok(Ok(Kept::Disk(Arc::new(OnDisk {
        file,
        len,
        first,
        last,
        switches,
        read_error: Mutex::new(None),
    }))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_on_disk_reads_back_bit_for_bit() {
        // More samples than a chunk, and a run with τ and one without.
        let s = models::Scenario {
            duration: 12.0,
            sample: 1e-3,
            ..models::builtin("sine").unwrap()
        };
        let engine = analytic::Rk4Engine;
        let memory = models::run(&engine, &s).unwrap();
        let disk = record(&engine, &s, Storage::Disk).unwrap().unwrap();
        assert!(matches!(disk, Kept::Disk(_)));
        assert!(memory.samples.len() > 2 * CHUNK);
        assert_eq!(disk.len(), memory.samples.len());
        assert!(disk.samples().eq(memory.samples.iter().copied()));
        // Twice: every pass reads the whole run.
        assert_eq!(disk.samples().count(), memory.samples.len());
        assert_eq!(disk.last(), *memory.last());
        assert_eq!(disk.switches(), &memory.switches[..]);
        disk.check().unwrap();
        let without_tau = Sample {
            tau: None,
            ..memory.samples[1]
        };
        let mut bytes = Vec::new();
        encode(&without_tau, &mut bytes).unwrap();
        assert_eq!(decode(&bytes), without_tau);
    }

    #[test]
    fn a_comparison_on_disk_equals_one_in_memory() {
        // A settled two-step (switches from the run itself), with the runs
        // at dt/2 and dt/4 for the model error, on an engine that reports τ.
        let scenario = models::builtin("two-step").unwrap();
        let accuracy = models::Accuracy {
            convergence: Some(models::Convergence {
                order: 4,
                model_error: models::Measured::new(1e-9, "test"),
            }),
            ..analytic::RK4_ACCURACY
        };
        let engines = [crate::EngineUnderTest {
            engine: Box::new(analytic::Rk4Engine),
            accuracy,
        }];
        let at = |storage| {
            let settings = crate::Settings {
                storage,
                ..crate::Settings::default()
            };
            let mut c = crate::comparison::run(&scenario, &engines, &settings).unwrap();
            for e in &mut c.engines {
                let m = e.metrics.as_mut().unwrap();
                (m.wall_time, m.steps_per_second) = (0.0, 0.0);
            }
            c
        };
        let (memory, disk) = (at(Storage::Memory), at(Storage::Disk));
        assert!(matches!(disk.reference, Kept::Disk(_)));
        assert!(!memory.reference.switches().is_empty());
        assert_eq!(disk.amplification, memory.amplification);
        let (m, d) = (&memory.engines[0], &disk.engines[0]);
        assert!(m.refinement.is_some() && m.metrics.as_ref().unwrap().torque.is_some());
        assert!(m.trajectory.is_some() && d.trajectory.is_none());
        assert_eq!(d.metrics, m.metrics);
        assert_eq!(d.refinement, m.refinement);
        assert_eq!(d.gates, m.gates);
        assert_eq!(d.shadow, m.shadow);
    }

    #[test]
    fn auto_keeps_short_runs_in_memory() {
        let mut s = models::builtin("locked").unwrap();
        assert!(!Storage::Auto.on_disk(&s));
        s.duration = MEMORY_SAMPLES as f64 * s.sample;
        assert!(Storage::Auto.on_disk(&s));
        assert!(!Storage::Memory.on_disk(&s));
    }
}
