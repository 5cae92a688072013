//! The parts both rapier variants share: the world (solver settings, gravity
//! off), the two links as rigid bodies, and reading rapier's bodies back into
//! [`models::State`].
//!
//! Frames and units (SI throughout: m, kg, kg·m², s, rad):
//! - the rapier plane is the ground plane; world axes are the axes of
//!   [`models::state`], angles counter-clockwise from world x;
//! - the tail body's origin and centre of mass are at T, its local x axis
//!   points along the heading θ, so the wheel's contact point is at local
//!   (−a, 0);
//! - the head body's origin and centre of mass are at H, its local x axis
//!   points from the hinge to H, so the hinge is at local (−b, 0) and the
//!   head's world angle is θ + φ.
//!
//! Neither link has a collider: the links pass through each other (paper,
//! Section 2) and nothing touches the ground but the wheel, which is a joint
//! (see [`crate::wheel`]). Mass properties are therefore given explicitly.

use models::{Params, State};
use rapier2d_f64::prelude::*;

/// Solver settings for one rapier step of the scenario's dt: rapier's own
/// defaults, 4 substeps of one PGS sweep each.
///
/// Kept at the defaults because they measured best among the settings
/// tried: one substep left 8× larger momentum errors (the multibody's
/// mass matrix and every body's position are then updated once per step
/// instead of four times), four PGS sweeps changed the open-loop errors by
/// less than 1.3×. The numbers, and how to reproduce them, are in
/// `docs/rapier-model.md`.
///
/// The substeps also shape the wheel's slip (see [`crate::wheel`]): the
/// anchor is placed once per step while each substep turns the lateral
/// axis, and of n substeps the last leaves a slip of about θ̇·v·dt·(n−2)/n,
/// half the single-substep value for n = 4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// rapier substeps per step (`IntegrationParameters::num_solver_iterations`).
    pub substeps: usize,
    /// PGS sweeps per substep (`IntegrationParameters::num_internal_pgs_iterations`).
    pub pgs_iterations: usize,
}

impl Default for SolverSettings {
    fn default() -> Self {
        let rapier = IntegrationParameters::default();
        SolverSettings {
            substeps: rapier.num_solver_iterations,
            pgs_iterations: rapier.num_internal_pgs_iterations,
        }
    }
}

/// A rapier world for the landfish: gravity off (the simulation plane is the
/// ground, gravity is normal to it and does no work), step `dt` (s).
pub(crate) fn world(dt: f64, settings: SolverSettings) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    let p = &mut world.integration_parameters;
    p.dt = dt;
    p.num_solver_iterations = settings.substeps;
    p.num_internal_pgs_iterations = settings.pgs_iterations;
    world
}

/// The tail: mass m_t and inertia I_t about T, at T = (x, y) with heading θ,
/// moving with (ẋ, ẏ, θ̇).
pub(crate) fn tail_body(params: &Params, s: &State) -> RigidBody {
    RigidBodyBuilder::dynamic()
        .pose(Pose::new(Vector::new(s.x, s.y), s.theta))
        .additional_mass_properties(MassProperties::new(Vector::ZERO, params.m_t, params.i_t))
        .linvel(Vector::new(s.x_dot, s.y_dot))
        .angvel(s.theta_dot)
        .can_sleep(false)
        .allow_fast_rotation(true)
        .build()
}

/// The head: mass m_h and inertia I_h about H = T + b(cos ψ, sin ψ), ψ = θ + φ,
/// moving rigidly with the tail plus the hinge rate α about T.
pub(crate) fn head_body(params: &Params, s: &State) -> RigidBody {
    let (hx, hy) = s.head_position(params);
    let psi = s.theta + s.phi;
    let psi_dot = s.theta_dot + s.alpha;
    // Velocity of H: Ṫ + ψ̇ × (H − T).
    let (sin_psi, cos_psi) = psi.sin_cos();
    let vx = s.x_dot - params.b * sin_psi * psi_dot;
    let vy = s.y_dot + params.b * cos_psi * psi_dot;
    RigidBodyBuilder::dynamic()
        .pose(Pose::new(Vector::new(hx, hy), psi))
        .additional_mass_properties(MassProperties::new(Vector::ZERO, params.m_h, params.i_h))
        .linvel(Vector::new(vx, vy))
        .angvel(psi_dot)
        .can_sleep(false)
        .allow_fast_rotation(true)
        .build()
}

/// The hinge at T as a joint frame pair: on the tail at its origin, on the
/// head at local (−b, 0); both frames aligned with their body, so the joint
/// angle is the head's angle relative to the tail, φ.
pub(crate) fn hinge_anchors(params: &Params) -> (Vector, Vector) {
    (Vector::ZERO, Vector::new(-params.b, 0.0))
}

/// Follows a wrapped angle (rapier reports rotations in (−π, π]) as a
/// continuous one: the state's angles are not wrapped, and the head of a
/// closed-loop run turns many times round.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Unwrapped {
    angle: f64,
}

impl Unwrapped {
    pub(crate) fn new(angle: f64) -> Self {
        Unwrapped { angle }
    }

    /// Moves to the representative of `wrapped` nearest the previous angle.
    /// Exact as long as the angle changes by less than π per update (at
    /// dt = 1e-3 that is 3000 rad/s).
    pub(crate) fn update(&mut self, wrapped: f64) -> f64 {
        let delta = wrapped - self.angle;
        let turns = (delta / std::f64::consts::TAU).round();
        self.angle += delta - turns * std::f64::consts::TAU;
        self.angle
    }

    pub(crate) fn get(&self) -> f64 {
        self.angle
    }
}

/// Time (s) after `steps` steps of `dt`, as a product so that long runs keep
/// the scenario's grid.
pub(crate) fn time_at(steps: u64, dt: f64) -> f64 {
    steps as f64 * dt
}

/// A failure of rapier's state, named for the report.
pub(crate) fn check_finite(engine: &str, s: &State) -> Result<(), models::EngineError> {
    match s.first_non_finite() {
        Some((quantity, value)) => Err(models::EngineError::Diverged {
            engine: engine.to_string(),
            t: s.t,
            quantity: quantity.to_string(),
            value,
        }),
        None => Ok(()),
    }
}
