//! The landfish model shared by every engine: the single source of truth.
//!
//! The landfish (paper, Section 2) is two rigid links joined by a hinge at
//! the tail's centre of mass T, with a no-slip wheel a distance `a` behind T.
//! This crate owns
//! - [`Params`]: masses, inertias and lengths, with the derived M, I, c1, c2,
//!   N and D of eqs. (8)–(9);
//! - [`State`] and [`Momenta`]: configuration, velocities and the
//!   nonholonomic momenta J_LT, J_RW with the maps both ways (eq. 5);
//! - [`Params::hinge_torque`]: the hinge torque the model needs for a
//!   commanded α̇ (the φ-equation of the Lagrangian with the constraint);
//! - [`Control`]: the hinge controllers (locked, sine, heading, two-step);
//!   [`Schedule`]: which law governs which engine step (the one definition
//!   of a two-step switch); [`HingeCommand`]: the one integrator of the
//!   commanded hinge angle and rate for engines driven by a hinge command;
//! - [`Scenario`]: the TOML schema and the built-in scenarios;
//! - [`Sweep`]: a grid of scenarios over any of a scenario's keys (or a
//!   gait's amplitude and frequency), and the built-in sweeps;
//!   [`Settle`]: the one rule for when a closed loop has settled;
//! - [`keys`]: dotted keys into a scenario's TOML, for sweeps' axes and
//!   the Python package's edits;
//! - [`Engine`] and [`run`]: the interface every engine implements and the
//!   loop that samples it; [`Sample`]: one output row and its columns;
//!   [`Recorded`]: a finished run's samples wherever they are kept;
//!   [`Accuracy`]: what an engine states of its own measured accuracy, for
//!   the comparison to judge it by.
//!
//! Engines depend on this crate and on nothing of each other.

pub mod accuracy;
pub mod control;
pub mod engine;
pub mod error;
pub mod family;
pub mod hinge;
pub mod keys;
pub mod momentum;
pub mod params;
pub mod recorded;
mod resolve;
pub mod sample;
pub mod scenario;
pub mod schedule;
pub mod settle;
pub mod state;
pub mod sweep;
pub mod torque;

pub use accuracy::{Accuracy, Convergence, Measured, STATED_DT};
pub use control::{Control, Law, Stage, Until};
pub use engine::{
    check_limits, run, run_each, run_until, Engine, EngineError, Simulation, Trajectory,
    HINGE_LIMIT, SLIP_LIMIT,
};
pub use error::ModelError;
pub use hinge::{CommandStep, HingeCommand};
pub use momentum::{Momenta, TailVelocity};
pub use params::Params;
pub use recorded::Recorded;
pub use sample::Sample;
pub use scenario::{builtin, builtin_names, Initial, Scenario};
pub use schedule::{Schedule, Switch, SwitchCause};
pub use settle::{Settle, SettleClock};
pub use state::State;
pub use sweep::{Axis, Cell, Sweep};
pub use torque::sample_torque;
