//! The landfish (paper, Sections 2–6) simulated by rapier2d in double
//! precision, as a cross-check of the analytic model: two engines
//! implementing [`models::Engine`].
//!
//! - [`RapierEngine`] (`rapier`): the two links as a rapier multibody in
//!   reduced coordinates (x, y, θ, φ) — see [`multibody`];
//! - [`RapierImpulseEngine`] (`rapier-impulse`): the two links as free rigid
//!   bodies joined by an impulse revolute joint — see [`impulse`].
//!
//! In both, the no-slip wheel is a joint that rapier solves (see [`wheel`]),
//! gravity is off (the simulation plane is the ground), and the hinge follows
//! the scenario's controller, evaluated every step on rapier's own state and
//! integrated by the harness (see [`hinge`]); rapier's hinge tracks the
//! commanded angle through a velocity motor. No constraint force is
//! computed outside rapier. Initial velocities come from the scenario's
//! momenta through [`models::Params::tail_velocity`], and rapier's bodies are
//! read back into [`models::State`] (x, y, θ of the tail at T, φ of the head
//! relative to the tail, and their rates).

pub mod hinge;
pub mod impulse;
pub mod model;
pub mod multibody;
pub mod wheel;

pub use impulse::{ImpulseSimulation, RapierImpulseEngine};
pub use model::SolverSettings;
pub use multibody::{MultibodyFixes, MultibodyRoot, RapierEngine};
