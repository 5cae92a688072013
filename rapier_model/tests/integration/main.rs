//! The integration tests of rapier_model, in one test binary (one link of
//! rapier, the reference and `compare` instead of one per file):
//!
//! - [`open_loop`], [`closed_loop`]: agreement with the analytic reference,
//!   judged by `compare`'s gate policy from the accuracy each variant
//!   states of itself (`rapier_model::accuracy`);
//! - [`convergence`]: first order in dt;
//! - [`diagnostics`]: slip, hinge tracking, energy drift, the impulse
//!   hinge's separation;
//! - [`multibody_designs`]: the two multibody trees give the same run;
//! - [`mutants`]: the defaults pass every gate, 2 % parameter mutants fail;
//! - [`impulse_sweeps`]: rapier-impulse's error at one PGS sweep, which
//!   does not fall with dt;
//! - [`borrowed`]: a mutant's failure on its unmutated engine's refinement
//!   is one on its own;
//! - [`rapier_defects`]: reproductions of the two rapier 0.36.1 behaviours
//!   the multibody works around.
//!
//! `cargo test -p rapier_model --release NAME -- --nocapture` runs one test
//! and prints what it measures.

mod common;

mod borrowed;
mod closed_loop;
mod convergence;
mod diagnostics;
mod impulse_sweeps;
mod lyapunov;
mod multibody_designs;
mod mutants;
mod open_loop;
mod quarter_step;
mod rapier_defects;
