//! Lateral slip at the wheel, hinge tracking error, and how the errors
//! behave as dt is refined, measured as the comparison measures them
//! (`compare::metrics`). Bounds are the values measured at dt = 1e-3
//! (`cargo test -p mujoco_model --release --test integration diagnostics --
//! --nocapture` prints them) with 25 % headroom for platform rounding; a
//! change to the model that makes the wheel slide or the servo lag more
//! than that fails here.

use crate::common::{builtin, measure, metrics_of, reference, run_on};

/// (scenario, measured max |slip| (m/s), measured max |φ − φ_c| (rad)), at
/// 4 MuJoCo steps a harness step (at one: slip 4×, hinge error 16× these).
const MEASURED: &[(&str, f64, f64)] = &[
    ("locked", 6.08e-6, 1.93e-9),
    ("sine", 5.29e-5, 1.13e-7),
    ("heading-k5", 2.57e-4, 9.85e-7),
    ("heading-k10", 5.13e-4, 1.97e-6),
    ("two-step", 7.47e-4, 3.16e-6),
    ("two-step-20s", 7.47e-4, 3.16e-6),
    ("locked-c1-negative", 1.20e-5, 2.25e-8),
];
const HEADROOM: f64 = 1.25;

#[test]
fn slip_and_hinge_error_stay_at_their_measured_levels() {
    for (name, slip, hinge) in MEASURED {
        let m = measure(&builtin(name));
        let (s, h) = (m.lateral_slip.max, m.hinge_error.max);
        println!("{name}: slip {s:.3e} m/s, hinge {h:.3e} rad");
        assert!(s <= slip * HEADROOM, "{name}: slip {s:e} m/s");
        assert!(h <= hinge * HEADROOM, "{name}: hinge error {h:e} rad");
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

/// Halving dt (with the contact's timeconst tied to 2 physics steps) halves
/// the J and θ differences and the slip: first order, MuJoCo's Euler step.
/// The hinge error falls fourfold: the servo's lag is second order.
/// Measured ratios dt = 1e-3 → 5e-4 at 4 MuJoCo steps a harness step: sine
/// J_LT / J_RW / θ in the band below, slip 2.00, hinge 4.00; locked slip
/// 2.00, hinge 4.00, but J 1.76 / 1.44 / 2.07, because there the step error
/// (6e-5) is no longer far above what does not fall with dt, MuJoCo's
/// model error of about 1.2e-5 (`ACCURACY`), so only slip and hinge are
/// asserted on locked. The bands accept first and second order and
/// nothing else.
#[test]
fn errors_are_first_order_and_hinge_error_second_order_in_dt() {
    for name in ["locked", "sine"] {
        let coarse_s = builtin(name);
        let mut fine_s = coarse_s.clone();
        fine_s.dt /= 2.0;
        let coarse = measure(&coarse_s);
        let fine = measure(&fine_s);
        let (c, f) = (coarse.max_abs_error, fine.max_abs_error);
        let j_ratios = [c.j_lt / f.j_lt, c.j_rw / f.j_rw, c.theta / f.theta];
        let slip = coarse.lateral_slip.max / fine.lateral_slip.max;
        let hinge = coarse.hinge_error.max / fine.hinge_error.max;
        println!("{name}: J, θ ratios {j_ratios:?}, slip {slip}, hinge {hinge}");
        let asserted: &[f64] = if name == "sine" { &j_ratios } else { &[] };
        for &r in asserted.iter().chain(&[slip]) {
            assert!(
                (1.8..2.2).contains(&r),
                "{name}: ratio {r} is not first order"
            );
        }
        assert!((3.6..4.4).contains(&hinge), "{name}: hinge ratio {hinge}");
    }
}

/// The wheel never leaves the ground, its load does not chatter, and its
/// friction stays far inside the cone (μ = 1), so the no-slip condition is
/// the contact's sticking regime throughout. Measured at dt = 1e-3, every
/// step: max |f_t|/f_n 2.4e-5 (locked), 5.2e-4 (sine), 5.8e-3 (heading-k5),
/// 1.16e-2 (heading-k10), 1.96e-2 (two-step), 1.9e-4 (locked-c1-negative);
/// f_n = 999.89 N constant to 6e-15 relative (the keyframe starts the
/// wheel at its loaded equilibrium; bound 1e-10).
#[test]
fn the_wheel_stays_in_contact_well_inside_its_friction_cone() {
    use models::Simulation;
    for name in models::builtin_names() {
        let s = builtin(name);
        let model = mujoco_model::compile::build(&s, &Default::default())
            .unwrap()
            .model;
        let mut sim = mujoco_model::MujocoSimulation::new(&s, model, &Default::default()).unwrap();
        let (mut worst_ratio, mut min_normal, mut max_normal) = (0.0f64, f64::INFINITY, 0.0f64);
        for _ in 0..s.steps() {
            sim.advance(1).unwrap();
            let data = sim.data();
            assert_eq!(
                data.ffi().ncon,
                1,
                "{name}: contact lost at t = {}",
                sim.state().t
            );
            let f = data.contact_force(0);
            worst_ratio = worst_ratio.max(f[1].hypot(f[2]) / f[0]);
            min_normal = min_normal.min(f[0]);
            max_normal = max_normal.max(f[0]);
        }
        println!("{name}: max |f_t|/f_n {worst_ratio:.3e}, f_n in [{min_normal}, {max_normal}] N");
        assert!(
            worst_ratio <= 1.96e-2 * HEADROOM,
            "{name}: |f_t|/f_n reached {worst_ratio}"
        );
        assert!(
            (max_normal - min_normal) <= 1e-10 * max_normal,
            "{name}: the normal load varied over [{min_normal}, {max_normal}] N"
        );
    }
}

/// What sets the ~3e-3 floor MuJoCo's defaults leave: the friction rows'
/// velocity stabilisation time constant, not dt (`docs/mujoco-model.md`,
/// *The friction time constant*). With MuJoCo's default timeconst 0.02 s
/// the locked run is off by ~3e-3 whatever dt; tied to 2·dt it is 10×
/// smaller. (At timeconst 0.02 s MuJoCo's default
/// solimp lets the 1000 N preload sink the wheel beyond half its radius, so
/// this comparison uses the stiffer d = 0.99–0.999, which at 2·dt gives the
/// same agreement as the default, 2.30e-4 against 2.15e-4.) Measured
/// max |ΔJ_LT| on locked: 3.14e-3 (dt = 1e-3) and 3.19e-3 (dt = 5e-4) at
/// 0.02 s, 2.30e-4 at 2·dt.
#[test]
fn the_floor_is_set_by_the_friction_timeconst_not_by_dt() {
    let run = |dt: f64, timeconst: f64| {
        let mut s = builtin("locked");
        s.dt = dt;
        let settings = mujoco_model::Settings {
            timeconst: mujoco_model::TimeConstant::Seconds(timeconst),
            solimp: [0.99, 0.999, 0.001, 0.5, 2.0],
            ..Default::default()
        };
        let engine = mujoco_model::MujocoEngine { settings };
        let run = run_on(&engine, &s);
        metrics_of(&s, &run, &reference(&s)).max_abs_error
    };
    let floor = run(1e-3, 0.02);
    let floor_half_dt = run(5e-4, 0.02);
    let tied = run(1e-3, 2e-3);
    println!("timeconst 0.02 s: {floor:?}\n  at dt/2: {floor_half_dt:?}\ntimeconst 2·dt: {tied:?}");
    // Halving dt leaves the floor (measured ratio 0.98)...
    let ratio = floor.j_lt / floor_half_dt.j_lt;
    assert!(
        (0.9..1.1).contains(&ratio),
        "halving dt changed the floor by {ratio}"
    );
    assert!(floor.j_lt > 2e-3, "floor {:e}", floor.j_lt);
    // ...the time constant sets it (measured 13.6x).
    assert!(
        floor.j_lt > 10.0 * tied.j_lt,
        "{:e} vs {:e}",
        floor.j_lt,
        tied.j_lt
    );
}
