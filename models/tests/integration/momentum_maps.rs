//! Property tests of the momentum maps (eq. 5 and its inverse).

use models::{Momenta, Params, State};
use proptest::prelude::*;

fn params() -> impl Strategy<Value = Params> {
    (
        0.1..10.0,
        0.1..10.0,
        0.05..5.0,
        0.05..5.0,
        0.1..5.0,
        0.1..5.0,
    )
        .prop_map(|(m_t, m_h, i_t, i_h, a, b)| Params {
            m_t,
            m_h,
            i_t,
            i_h,
            a,
            b,
        })
}

fn angle() -> impl Strategy<Value = f64> {
    -10.0..10.0f64
}

/// Relative agreement for quantities of size `scale`: the maps are a few
/// dozen floating-point operations on values up to ~1e3 (masses × lengths ×
/// velocities), so a few hundred ulps.
fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale.max(1.0)
}

proptest! {
    #[test]
    fn velocities_from_momenta_give_the_momenta_back(
        p in params(), theta in angle(), phi in angle(), alpha in -5.0..5.0f64,
        j_lt in -10.0..10.0f64, j_rw in -10.0..10.0f64,
    ) {
        let j = Momenta { j_lt, j_rw };
        let v = p.tail_velocity(j, theta, phi, alpha);
        let s = State { t: 0.0, x: 0.0, y: 0.0, theta, phi, alpha,
                        x_dot: v.x_dot, y_dot: v.y_dot, theta_dot: v.theta_dot };
        let back = p.momenta(&s);
        let scale = 1.0 + j_lt.abs() + j_rw.abs() + alpha.abs() * (p.m_h * p.b * (p.a + p.b) + p.i_h);
        prop_assert!(close(back.j_lt, j_lt, scale), "J_LT {} -> {}", j_lt, back.j_lt);
        prop_assert!(close(back.j_rw, j_rw, scale), "J_RW {} -> {}", j_rw, back.j_rw);
        // The inverse lands on the constraint surface (eq. 2).
        prop_assert!(s.lateral_slip(&p).abs() <= 1e-12 * (1.0 + v.x_dot.abs() + v.y_dot.abs() + p.a * v.theta_dot.abs()));
    }

    #[test]
    fn momenta_from_velocities_give_the_velocities_back(
        p in params(), theta in angle(), phi in angle(), alpha in -5.0..5.0f64,
        forward in -5.0..5.0f64, theta_dot in -5.0..5.0f64,
    ) {
        // A velocity on the constraint surface: lateral velocity of T is a·θ̇.
        let (st, ct) = theta.sin_cos();
        let w = p.a * theta_dot;
        let s = State { t: 0.0, x: 0.0, y: 0.0, theta, phi, alpha,
                        x_dot: forward * ct - w * st, y_dot: forward * st + w * ct, theta_dot };
        let v = p.tail_velocity(p.momenta(&s), theta, phi, alpha);
        let scale = 1.0 + forward.abs() + w.abs() + theta_dot.abs();
        prop_assert!(close(v.x_dot, s.x_dot, scale * 10.0));
        prop_assert!(close(v.y_dot, s.y_dot, scale * 10.0));
        prop_assert!(close(v.theta_dot, s.theta_dot, scale * 10.0));
    }

    #[test]
    fn denominator_is_positive(p in params(), phi in angle()) {
        prop_assert!(p.d(phi) > 0.0);
    }

    #[test]
    fn kinetic_energy_is_nonnegative(p in params(), theta in angle(), phi in angle(),
        alpha in -5.0..5.0f64, j_lt in -10.0..10.0f64, j_rw in -10.0..10.0f64) {
        let v = p.tail_velocity(Momenta { j_lt, j_rw }, theta, phi, alpha);
        let s = State { t: 0.0, x: 0.0, y: 0.0, theta, phi, alpha,
                        x_dot: v.x_dot, y_dot: v.y_dot, theta_dot: v.theta_dot };
        prop_assert!(s.kinetic_energy(&p) >= 0.0);
    }
}
