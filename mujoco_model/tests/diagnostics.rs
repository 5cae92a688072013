//! Lateral slip at the wheel, hinge tracking error, and how the errors
//! behave as dt is refined. Bounds are the values measured at dt = 1e-3
//! (`cargo run --release -p mujoco_model --example measure`) with 25 %
//! headroom for platform rounding; a change to the model that makes the
//! wheel slide or the servo lag more than that fails here.

mod common;

use common::{agreement, builtin};

/// (scenario, measured max |slip| (m/s), measured max |φ − φ_c| (rad)).
const MEASURED: &[(&str, f64, f64)] = &[
    ("locked", 2.56e-5, 3.09e-8),
    ("sine", 2.22e-4, 1.81e-6),
    ("heading-k5", 1.08e-3, 1.56e-5),
    ("heading-k10", 2.15e-3, 3.11e-5),
    ("two-step", 3.14e-3, 5.05e-5),
    ("locked-c1-negative", 5.05e-5, 4.51e-7),
];
const HEADROOM: f64 = 1.25;

#[test]
fn slip_and_hinge_error_stay_at_their_measured_levels() {
    for (name, slip, hinge) in MEASURED {
        let a = agreement(&builtin(name));
        println!("{name}: slip {:.3e} m/s, hinge {:.3e} rad", a.slip, a.hinge);
        assert!(a.slip <= slip * HEADROOM, "{name}: slip {:e} m/s", a.slip);
        assert!(
            a.hinge <= hinge * HEADROOM,
            "{name}: hinge error {:e} rad",
            a.hinge
        );
    }
}

#[test]
fn every_builtin_has_measured_diagnostics() {
    for name in models::builtin_names() {
        assert!(
            MEASURED.iter().any(|(n, ..)| *n == name),
            "{name}: measure and add it"
        );
    }
}

/// Halving dt (with the contact's timeconst tied to 2·dt) halves the J and
/// θ differences and the slip: first order, MuJoCo's Euler step. The hinge
/// error falls fourfold: the servo's lag is second order. Measured ratios
/// dt = 1e-3 → 5e-4: locked 1.93 / 2.04 / 2.02 (J_LT / J_RW / θ), slip
/// 2.00, hinge 3.99; sine 2.00 / 2.00 / 2.01, slip 2.00, hinge 4.00. The
/// bands below accept first and second order and nothing else.
#[test]
fn errors_are_first_order_and_hinge_error_second_order_in_dt() {
    for name in ["locked", "sine"] {
        let coarse_s = builtin(name);
        let mut fine_s = coarse_s.clone();
        fine_s.dt /= 2.0;
        let coarse = agreement(&coarse_s);
        let fine = agreement(&fine_s);
        let ratios = [
            coarse.j_lt / fine.j_lt,
            coarse.j_rw / fine.j_rw,
            coarse.theta / fine.theta,
            coarse.slip / fine.slip,
        ];
        let hinge = coarse.hinge / fine.hinge;
        println!("{name}: ratios {ratios:?}, hinge {hinge}");
        for r in ratios {
            assert!(
                (1.8..2.2).contains(&r),
                "{name}: ratio {r} is not first order"
            );
        }
        assert!((3.6..4.4).contains(&hinge), "{name}: hinge ratio {hinge}");
    }
}
