//! The settings as MuJoCo reads them: `Settings::mujoco_defaults` is what
//! the library itself puts in place of every option the file leaves out,
//! and each setting the file writes is the one the compiled model holds.

use mujoco_model::compile::build;
use mujoco_model::{Cone, Settings, TimeConstant, INTEGRATORS};
use mujoco_rs::mujoco_c::{mjtCone, mjtIntegrator, mjtSolver};
use mujoco_rs::prelude::MjModel;

use crate::common::builtin;

/// A model that names none of the options: what MuJoCo 3.17.0 fills in.
const BARE: &str = r#"<mujoco>
  <worldbody>
    <geom name="ground" type="plane" size="1 1 1"/>
    <body><freejoint/><geom name="ball" type="sphere" size="0.1"/></body>
  </worldbody>
  <contact><pair geom1="ball" geom2="ground"/></contact>
</mujoco>"#;

#[test]
fn mujoco_defaults_are_what_mujoco_compiles_without_them() {
    let bare = MjModel::from_xml_string(BARE).unwrap();
    let opt = &bare.ffi().opt;
    let d = Settings::default().mujoco_defaults();
    assert_eq!(opt.impratio, d.impratio);
    assert_eq!(opt.tolerance, d.tolerance);
    assert_eq!(opt.noslip_tolerance, d.noslip_tolerance);
    assert_eq!(opt.iterations, d.iterations as i32);
    assert_eq!(opt.noslip_iterations, d.noslip_iterations as i32);
    assert_eq!(d.cone, Cone::Pyramidal);
    assert_eq!(opt.cone, mjtCone::mjCONE_PYRAMIDAL as i32);
    assert_eq!(d.integrator, "Euler");
    assert_eq!(opt.integrator, mjtIntegrator::mjINT_EULER as i32);
    // The file always names the Newton solver: MuJoCo's default too.
    assert_eq!(opt.solver, mjtSolver::mjSOL_NEWTON as i32);
    assert_eq!(d.timeconst, TimeConstant::Seconds(bare.pair_solref()[0][0]));
    assert_eq!(d.dampratio, bare.pair_solref()[0][1]);
    assert_eq!(d.solimp, bare.pair_solimp()[0]);
}

#[test]
fn the_compiled_model_holds_the_settings_written() {
    let s = builtin("locked");
    let expected = [
        mjtIntegrator::mjINT_EULER,
        mjtIntegrator::mjINT_IMPLICITFAST,
        mjtIntegrator::mjINT_RK4,
        mjtIntegrator::mjINT_IMPLICIT,
    ];
    for (name, integrator) in INTEGRATORS.iter().zip(expected) {
        let settings = Settings {
            integrator: name,
            cone: Cone::Pyramidal,
            impratio: 3.0,
            dampratio: 0.8,
            solimp: [0.95, 0.99, 0.001, 0.5, 2.0],
            ..Settings::default()
        };
        let built = build(&s, &settings).unwrap_or_else(|e| panic!("{name}: {e}"));
        let opt = &built.model.ffi().opt;
        assert_eq!(opt.integrator, integrator as i32, "{name}");
        assert_eq!(opt.cone, mjtCone::mjCONE_PYRAMIDAL as i32);
        assert_eq!(opt.impratio, 3.0);
        assert_eq!(built.model.pair_solref()[0][1], 0.8);
        assert_eq!(built.model.pair_solimp()[0], settings.solimp);
    }
}
