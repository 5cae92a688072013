//! One output row of a run, and its columns: a record that every module
//! reading or writing runs shares, depending on nothing but the state and
//! the momenta it holds.

use crate::momentum::Momenta;
use crate::state::State;

/// One output row: the state, its momenta and the engine's diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub state: State,
    pub momenta: Momenta,
    /// Lateral velocity of the wheel's contact point (m/s).
    pub lateral_slip: f64,
    /// Kinetic energy (J).
    pub kinetic_energy: f64,
    /// Hinge torque the engine applied (N·m), from [`crate::Simulation::hinge_torque`].
    pub tau: Option<f64>,
    /// φ_engine − φ_commanded (rad).
    pub hinge_error: f64,
}

impl Sample {
    /// The fields' names in the order of [`Sample::values`]: the CSV's
    /// columns, and the order a run is kept in on disk.
    pub const FIELDS: [&'static str; 15] = [
        "t",
        "x",
        "y",
        "theta",
        "phi",
        "alpha",
        "j_lt",
        "j_rw",
        "x_dot",
        "y_dot",
        "theta_dot",
        "lateral_slip",
        "kinetic_energy",
        "tau",
        "hinge_error",
    ];

    /// The sample's values in [`Sample::FIELDS`] order; a missing τ is NaN
    /// (a run never holds a non-finite τ: [`crate::check_limits`]).
    pub fn values(&self) -> [f64; 15] {
        let st = &self.state;
        [
            st.t,
            st.x,
            st.y,
            st.theta,
            st.phi,
            st.alpha,
            self.momenta.j_lt,
            self.momenta.j_rw,
            st.x_dot,
            st.y_dot,
            st.theta_dot,
            self.lateral_slip,
            self.kinetic_energy,
            self.tau.unwrap_or(f64::NAN),
            self.hinge_error,
        ]
    }

    /// The sample whose [`Sample::values`] are `v`.
    pub fn from_values(v: [f64; 15]) -> Sample {
        Sample {
            state: State {
                t: v[0],
                x: v[1],
                y: v[2],
                theta: v[3],
                phi: v[4],
                alpha: v[5],
                x_dot: v[8],
                y_dot: v[9],
                theta_dot: v[10],
            },
            momenta: Momenta {
                j_lt: v[6],
                j_rw: v[7],
            },
            lateral_slip: v[11],
            kinetic_energy: v[12],
            tau: Some(v[13]).filter(|tau| !tau.is_nan()),
            hinge_error: v[14],
        }
    }
}
