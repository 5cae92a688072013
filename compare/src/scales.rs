//! The scales that make a limit carry over between scenarios: a
//! first-order engine's error over one step is its step times how fast the
//! landfish moves, so limits are stated in units of dt × a rate, and
//! positions relative to the distance travelled.

use models::{Params, Recorded, Sample, State};

/// How fast the landfish's geometry changes at `state` (1/s): |θ̇| + |α| +
/// |v|/a, the links' turning rates and the wheel's contact point's travel
/// along the tail relative to its lever arm a. One step's worth of it is
/// the relative defect of a first-order engine's velocities and geometry.
pub fn motion_rate(params: &Params, state: &State) -> f64 {
    state.theta_dot.abs() + state.alpha.abs() + state.forward_speed().abs() / params.a
}

/// The distance T travels over `run` (m), summed between samples.
pub fn path_length(run: &dyn Recorded) -> f64 {
    let mut samples = run.samples();
    let Some(mut previous) = samples.next() else {
        return 0.0;
    };
    let mut length = 0.0;
    for s in samples {
        length += (s.state.x - previous.state.x).hypot(s.state.y - previous.state.y);
        previous = s;
    }
    length
}

/// The total variations of J_LT, J_RW and θ over `run` (Σ |Δq| between
/// samples): how far each travels, the agreement's counterpart of the path
/// length.
pub fn variation(run: &dyn Recorded) -> [f64; 3] {
    let q = |s: &Sample| [s.momenta.j_lt, s.momenta.j_rw, s.state.theta];
    let mut samples = run.samples();
    let Some(first) = samples.next() else {
        return [0.0; 3];
    };
    let (mut previous, mut total) = (q(&first), [0.0; 3]);
    for s in samples {
        let now = q(&s);
        for i in 0..3 {
            total[i] += (now[i] - previous[i]).abs();
        }
        previous = now;
    }
    total
}
