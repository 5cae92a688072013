//! The scales that make a limit carry over between scenarios: a
//! first-order engine's error over one step is its step times how fast the
//! landfish moves, so limits are stated in units of dt × a rate, and
//! positions relative to the distance travelled.

use models::{Params, State, Trajectory};

/// How fast the landfish's geometry changes at `state` (1/s): |θ̇| + |α| +
/// |v|/a, the links' turning rates and the wheel's contact point's travel
/// along the tail relative to its lever arm a. One step's worth of it is
/// the relative defect of a first-order engine's velocities and geometry.
pub fn motion_rate(params: &Params, state: &State) -> f64 {
    state.theta_dot.abs() + state.alpha.abs() + state.forward_speed().abs() / params.a
}

/// The distance T travels over `run` (m), summed between samples.
pub fn path_length(run: &Trajectory) -> f64 {
    run.samples
        .windows(2)
        .map(|w| (w[1].state.x - w[0].state.x).hypot(w[1].state.y - w[0].state.y))
        .sum()
}
