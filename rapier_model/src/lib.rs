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
//!
//! The two variants are kept side by side because comparing them is itself
//! a result: reduced coordinates against maximal coordinates held together
//! by rapier's joint solver, with the same wheel and the same hinge command.
//! A plain multibody build fails (|ΔJ_LT| ≈ 2 on `locked`): rapier 0.36.1
//! drops a free 2D root's initial rotation on the first step and damps
//! multibody angular degrees of freedom by default; [`multibody`] works
//! around both.
//!
//! Measured at dt = 1e-3 (rapier's default 4 substeps × 1 PGS sweep), both
//! variants agree with the adaptive reference to ≤ 3e-4 in J_LT, J_RW and
//! θ over every open-loop built-in; the error is first order in dt, and the
//! wheel's largest lateral slip is at most dt·max|v|(|θ̇| + |α|)/2. The
//! bounds each variant states of itself are in [`accuracy`]; the model, the
//! two workarounds and every measured number, with the test or command
//! that reproduces it, are in `docs/rapier-model.md`.

pub mod accuracy;
pub mod hinge;
pub mod impulse;
pub mod model;
pub mod multibody;
pub mod torque;
pub mod wheel;

pub use accuracy::{IMPULSE_ACCURACY, MULTIBODY_ACCURACY};
pub use impulse::{ImpulseSimulation, RapierImpulseEngine};
pub use model::SolverSettings;
pub use multibody::{MultibodyFixes, MultibodyRoot, MultibodyWorld, RapierEngine};
pub use wheel::Wheel;
