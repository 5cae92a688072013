//! Engine-agnostic measurement of landfish engines against the reference.
//!
//! Input: scenarios, runs (whole [`models::Trajectory`]s or sample streams
//! through [`difference::Differences`]), and engines as [`models::Engine`]
//! trait objects with the [`models::Accuracy`] each states of itself.
//! Output: typed results with their own error type, [`CompareError`].
//!
//! This crate knows no engine but the reference ([`mod@reference`], the
//! analytic model's DOP853 path), and nothing of any front end: no command
//! line, no files, no exit codes.
//!
//! - [`difference`]: how far a run is from the reference, sample by sample;
//! - [`amplification`]: how much a closed loop magnifies a small difference;
//! - [`metrics`]: one engine's run against the reference, with its own
//!   diagnostics (slip, hinge error, energy drift, outcomes);
//! - [`gates`]: the checks, correctness and accuracy at this dt, and the
//!   one policy that turns an engine's measured accuracy into limits
//!   ("settled" is [`models::Settle`]'s, one rule for the gates, the claims
//!   and the sweeps); [`verdict`]: what they say of an engine, and the one
//!   line that states it; [`like`]: the limits a trajectory made
//!   elsewhere is judged by when it is judged like an engine, that engine's
//!   own figures on the scenario at twice the step;
//! - [`scales`]: the rates and lengths limits are stated in, so that they
//!   carry over between scenarios;
//! - [`comparison`]: one scenario on several engines, measured and judged;
//!   [`store`]: where it keeps the runs, in memory or, for long runs, in a
//!   temporary file read back in passes, so that memory does not grow with
//!   a run's length;
//! - [`shadow`]: shadow windows, the reference restarted from the engine's
//!   own state every W seconds, so that closed-loop errors are amplified
//!   only over W;
//! - [`torque`]: the hinge torque against the torque the reduced model
//!   needs, and the work–energy balance: instantaneous checks no feedback
//!   amplifies;
//! - [`mutant`]: engines run with deliberately wrong parameters, to
//!   measure what the comparison can detect;
//! - [`extrapolation`]: model error apart from step error (Richardson from
//!   dt, dt/2, dt/4);
//! - [`gait`]: what a periodic gait does per cycle; [`figures`]: the
//!   figures a sweep cell's run is summed up by, and their errors against
//!   the reference's;
//! - [`power`]: the smallest parameter error each engine's gates detect;
//!   [`calibration`]: false alarms and detection on random scenarios of
//!   the paper's family, with their confidence bounds;
//! - [`fit`]: which landfish a run is: the reduced model's parameters that
//!   explain it, what the run can identify, and what they leave unexplained;
//! - [`convergence`]: error against dt, observed order and floor;
//! - [`claims`]: the paper's qualitative claims, judged on one engine's
//!   runs; [`series`]: the small statistics they use.

pub mod amplification;
pub mod borrowed;
pub mod calibration;
pub mod claims;
pub mod comparison;
pub mod convergence;
pub mod difference;
pub mod error;
pub mod extrapolation;
pub mod figures;
pub mod fit;
pub mod gait;
pub mod gates;
pub mod like;
pub mod metrics;
pub mod mutant;
pub mod power;
pub mod reference;
pub mod restarted;
pub mod scales;
pub mod series;
pub mod shadow;
pub mod store;
pub mod torque;
pub mod verdict;

pub use comparison::{Comparison, EngineUnderTest, Settings, Steps};
pub use error::CompareError;
pub use gates::Policy;
pub use store::Storage;
pub use verdict::Verdict;
