//! The analytic landfish: the paper's reduced equations (8) in the
//! nonholonomic momenta J_LT, J_RW, with x, y, θ reconstructed.
//!
//! Two integrators implement [`models::Engine`]:
//! - [`Rk4Engine`] (`analytic`): fixed-step RK4 at the scenario's dt, for
//!   lock-step comparison with the physics engines;
//! - [`AdaptiveEngine`] (`analytic-adaptive`): DOP853 at rtol = atol = 1e-12,
//!   the reference every other engine is measured against.

pub mod adaptive;
pub mod reduced;
pub mod rk4;

pub use adaptive::{AdaptiveEngine, REFERENCE_TOLERANCE};
pub use reduced::ReducedSystem;
pub use rk4::{Rk4Engine, RK4_ACCURACY};
