//! The CSV time series of a run.
//!
//! Columns: t (s), x, y (m), theta, phi (rad), alpha (rad/s), j_lt (kg·m/s),
//! j_rw (kg·m²/s), x_dot, y_dot (m/s), theta_dot (rad/s), lateral_slip (m/s),
//! kinetic_energy (J), tau (N·m), hinge_error (rad). Values carry 17
//! significant digits, enough to read every f64 back exactly. `tau` is the
//! hinge torque the engine applied over its last step; it is empty (a
//! missing value) at t = 0 for engines that apply torque per step.

use std::fmt::Write;

use models::{Sample, Trajectory};

/// The header line; outside tools rely on its first eight columns.
pub const HEADER: &str =
    "t,x,y,theta,phi,alpha,j_lt,j_rw,x_dot,y_dot,theta_dot,lateral_slip,kinetic_energy,tau,hinge_error";

/// The columns' names, in order: [`HEADER`]'s fields, and the names the
/// Python package's arrays go by ([`Sample::FIELDS`]).
pub const COLUMNS: [&str; 15] = Sample::FIELDS;

/// One sample's values in [`COLUMNS`] order; a missing `tau` is NaN.
pub fn values(s: &Sample) -> [f64; 15] {
    s.values()
}

/// The whole run as CSV text with a trailing newline.
pub fn to_csv(trajectory: &Trajectory) -> String {
    // About 15 columns of 24 characters per row.
    let mut out = String::with_capacity(HEADER.len() + 360 * trajectory.samples.len());
    out.push_str(HEADER);
    out.push('\n');
    for sample in &trajectory.samples {
        write_row(&mut out, sample);
    }
    out
}

/// Appends one sample as a CSV row (with its newline) to `out`.
pub fn write_row(out: &mut String, s: &Sample) {
    let values = values(s);
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        // Only `tau` is ever missing; an empty field is what CSV readers
        // take for a missing value.
        if !v.is_nan() {
            write!(out, "{v:.16e}").expect("writing to a String cannot fail");
        }
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_header_is_the_columns() {
        assert_eq!(HEADER, COLUMNS.join(","));
    }
}
