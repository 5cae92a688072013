//! The exported MJCF: deterministic, self-contained, loadable from disk by
//! plain MuJoCo, and the same model the engine runs.

use compare::difference::Differences;
use models::{Params, Sample, Simulation};
use mujoco_model::{export_mjcf, MujocoSimulation, ACCURACY};
use mujoco_rs::mujoco_c::_mjtObjBase;
use mujoco_rs::prelude::{MjData, MjModel};

use crate::common::{builtin, reference};

#[test]
fn export_is_byte_deterministic() {
    for name in models::builtin_names() {
        let s = builtin(name);
        let first = export_mjcf(&s).unwrap();
        let second = export_mjcf(&s.clone()).unwrap();
        assert_eq!(first, second, "{name}: two exports differ");
    }
    // And it depends on the input: a different initial heading changes it.
    let s = builtin("locked");
    let mut t = s.clone();
    t.initial.theta += 1e-9;
    assert_ne!(export_mjcf(&s).unwrap(), export_mjcf(&t).unwrap());
}

fn load_from_disk(text: &str) -> (tempfile::TempDir, MjModel) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("landfish.xml");
    std::fs::write(&path, text).unwrap();
    let model = MjModel::from_xml(&path).unwrap();
    (dir, model)
}

#[test]
fn the_file_names_the_joints_actuators_and_keyframe() {
    let (_dir, model) = load_from_disk(&export_mjcf(&builtin("sine")).unwrap());
    for joint in ["x", "y", "theta", "phi", "wheel_z", "wheel_spin"] {
        assert!(
            model.name_to_id(_mjtObjBase::mjOBJ_JOINT, joint).is_some(),
            "{joint}"
        );
    }
    for actuator in ["phi_servo", "alpha_servo"] {
        assert!(
            model
                .name_to_id(_mjtObjBase::mjOBJ_ACTUATOR, actuator)
                .is_some(),
            "{actuator}"
        );
    }
    assert!(model
        .name_to_id(_mjtObjBase::mjOBJ_KEY, "initial")
        .is_some());
}

/// The planar mass matrix of (x, y, θ, φ) from the Lagrangian (1), with
/// ψ = θ + φ: the wheel's compensation must leave it exactly so.
fn planar_mass_matrix(p: &Params, theta: f64, phi: f64) -> [[f64; 4]; 4] {
    let m = p.total_mass();
    let (s, c) = (theta + phi).sin_cos();
    let mb = p.m_h * p.b;
    let ih = p.i_h + p.m_h * p.b * p.b;
    [
        [m, 0.0, -mb * s, -mb * s],
        [0.0, m, mb * c, mb * c],
        [-mb * s, mb * c, p.i_t + ih, ih],
        [-mb * s, mb * c, ih, ih],
    ]
}

#[test]
fn the_mass_matrix_is_the_papers_exactly() {
    for name in models::builtin_names() {
        let s = builtin(name);
        let (_dir, model) = load_from_disk(&export_mjcf(&s).unwrap());
        let nv = model.ffi().nv as usize;
        let mut data = MjData::new(&model);
        data.reset_keyframe(0).unwrap();
        data.forward();
        let mut full = vec![0.0; nv * nv];
        data.full_m(&mut full).unwrap();
        let expected = planar_mass_matrix(&s.params, s.initial.theta, s.initial.phi);
        for i in 0..nv {
            for j in 0..nv {
                let got = full[i * nv + j];
                let want = if i < 4 && j < 4 {
                    expected[i][j]
                } else if i < 4 || j < 4 {
                    0.0 // the wheel's dofs do not couple to the planar ones
                } else {
                    continue;
                };
                // Rounding of the compensation arithmetic: a few ulps of the
                // largest entry.
                assert!(
                    (got - want).abs() <= 1e-13,
                    "{name}: M[{i}][{j}] = {got}, want {want}"
                );
            }
        }
    }
}

#[test]
fn a_run_from_the_file_matches_the_in_process_run() {
    // sine exercises the servos' ctrl every step.
    let mut s = builtin("sine");
    s.duration = 5.0;
    let text = export_mjcf(&s).unwrap();
    let (_dir, from_disk) = load_from_disk(&text);
    let in_process = MjModel::from_xml_string(&text).unwrap();
    let mut a = MujocoSimulation::new(&s, from_disk, &Default::default()).unwrap();
    let mut b = MujocoSimulation::new(&s, in_process, &Default::default()).unwrap();
    // The engine's own path (mujoco_model::MujocoEngine) builds the same text.
    let engine = mujoco_model::MujocoEngine::default();
    let mut c = models::Engine::start(&engine, &s).unwrap();
    for _ in 0..50 {
        a.advance(100).unwrap();
        b.advance(100).unwrap();
        c.advance(100).unwrap();
        assert_eq!(a.state(), b.state(), "file vs string");
        assert_eq!(a.state(), c.state(), "file vs engine");
    }
}

/// Stock MuJoCo, no harness: load the file, reset to `initial`, step. The
/// head is held by the keyframe's ctrl alone, and the run still matches the
/// reference within the stated open-loop accuracy: measured max |ΔJ_LT|,
/// |ΔJ_RW|, |Δθ| 5.96e-5, the harness's own run's value (the harness adds
/// nothing with the head locked: its ctrl stays at φ0, α0 = 0).
#[test]
fn stock_mujoco_reproduces_locked_from_the_file_alone() {
    let s = builtin("locked");
    let (_dir, model) = load_from_disk(&export_mjcf(&s).unwrap());
    let key = model.name_to_id(_mjtObjBase::mjOBJ_KEY, "initial").unwrap();
    let mut data = MjData::new(&model);
    data.reset_keyframe(key).unwrap();
    let r = reference(&s);
    // The file's timestep is the physics step: its opening comment says
    // how many of them a harness step takes.
    let per_sample = s.steps_per_sample() * u64::from(mujoco_model::Settings::default().substeps);
    let mut differences = Differences::default();
    let mut observe = |t: f64, data: &MjData<&MjModel>, reference: &Sample| {
        let q = data.qpos();
        let v = data.qvel();
        let state = models::State {
            t,
            x: q[0],
            y: q[1],
            theta: q[2],
            phi: q[3],
            alpha: v[3],
            x_dot: v[0],
            y_dot: v[1],
            theta_dot: v[2],
        };
        let sample = Sample {
            state,
            momenta: s.params.momenta(&state),
            lateral_slip: state.lateral_slip(&s.params),
            kinetic_energy: state.kinetic_energy(&s.params),
            tau: (t > 0.0).then(|| data.qfrc_actuator()[3]),
            hinge_error: state.phi - s.initial.phi,
        };
        differences.push(&sample, reference);
    };
    observe(0.0, &data, &r.samples[0]);
    for sample in &r.samples[1..] {
        for _ in 0..per_sample {
            data.step();
        }
        observe(sample.state.t, &data, sample);
    }
    let worst = differences.momentum_heading();
    println!("stock MuJoCo, locked: {:?}", differences.summary().max);
    assert!(
        worst <= ACCURACY.agreement.limit,
        "max difference {worst:e}"
    );
}
