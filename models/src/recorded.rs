//! A finished run's samples, wherever they are kept: in memory (a
//! [`Trajectory`]) or elsewhere, for runs too long to hold (the
//! comparison's store keeps those in a temporary file).

use crate::engine::Trajectory;
use crate::sample::Sample;
use crate::schedule::Switch;

/// A finished run: its samples in time order, read as often as needed.
pub trait Recorded: Sync {
    /// The samples, from t = 0 to the end.
    fn samples(&self) -> Box<dyn Iterator<Item = Sample> + '_>;
    /// How many samples there are (at least one: the t = 0 sample).
    fn len(&self) -> usize;
    /// Never true for a run, which has its t = 0 sample.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The t = 0 sample.
    fn first(&self) -> Sample;
    /// The sample at the end.
    fn last(&self) -> Sample;
    /// The two-step switches the run took (none for other controls).
    fn switches(&self) -> &[Switch];
}

impl Recorded for Trajectory {
    fn samples(&self) -> Box<dyn Iterator<Item = Sample> + '_> {
        Box::new(self.samples.iter().copied())
    }

    fn len(&self) -> usize {
        self.samples.len()
    }

    fn first(&self) -> Sample {
        self.samples[0]
    }

    fn last(&self) -> Sample {
        *Trajectory::last(self)
    }

    fn switches(&self) -> &[Switch] {
        &self.switches
    }
}
