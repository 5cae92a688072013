//! MuJoCo against rapier in closed loop at the default, equal physics step
//! (four physics steps a harness step on both): on random heading
//! scenarios MuJoCo's largest shadow-window error, what it does wrong over
//! one window with the feedback's amplification taken out, is within 2×
//! rapier's: the target the MuJoCo model is built to. (Measured on eight
//! random 10 s heading scenarios: 0.17–0.97× rapier's.)

use compare::comparison::{self, Settings};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::common::random_scenario;

/// The kind `random_scenario` draws for heading control.
const HEADING: usize = 2;

#[test]
fn mujocos_window_error_is_within_twice_rapiers_on_random_heading_scenarios() {
    let mut rng = ChaCha8Rng::seed_from_u64(1313);
    let engines = landfish::engines::selected(Some("rapier,mujoco")).expect("registry engines");
    let settings = Settings {
        refine: false,
        ..Settings::default()
    };
    let mut beyond = Vec::new();
    for i in 0..6 {
        let mut s = random_scenario(&mut rng, HEADING);
        s.name = format!("random-heading-{i}");
        s.duration = 10.0;
        let c = comparison::run(&s, &engines, &settings).expect("the reference runs");
        let window_max = |name: &str| {
            let e = c
                .engines
                .iter()
                .find(|e| e.engine == name)
                .expect("compared");
            let metrics = e
                .metrics
                .as_ref()
                .unwrap_or_else(|| panic!("{name} on {}: {:?}", s.name, e.failure));
            metrics
                .shadow
                .as_ref()
                .expect("shadow windows are measured")
                .max
        };
        let (rapier, mujoco) = (window_max("rapier"), window_max("mujoco"));
        println!(
            "{}: A = {:.3}, window error rapier {rapier:.3e}, mujoco {mujoco:.3e}, ratio {:.2}",
            s.name,
            c.amplification.unwrap_or(f64::NAN),
            mujoco / rapier
        );
        if mujoco > 2.0 * rapier {
            beyond.push(format!("{}: {mujoco:.3e} > 2 × {rapier:.3e}", s.name));
        }
    }
    assert!(beyond.is_empty(), "MuJoCo beyond 2× rapier: {beyond:#?}");
}
