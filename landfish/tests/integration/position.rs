//! Position agreement in open loop, in units that carry over: max |Δx|,
//! |Δy| over the reference's path length L times dt·Ω (Ω the largest
//! |θ̇| + |α| + |v|/a). On random open-loop scenarios every engine stays
//! within the limit its accuracy states.

use compare::comparison::{self, Settings};
use compare::gates::Quantity;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::common::random_scenario;

#[test]
fn every_engine_meets_its_position_limit_on_random_open_loop_scenarios() {
    let mut rng = ChaCha8Rng::seed_from_u64(55);
    let settings = Settings {
        refine: false,
        ..Settings::default()
    };
    let mut beyond = Vec::new();
    for i in 0..16 {
        let mut s = random_scenario(&mut rng, i % 2);
        s.name = format!("{}-{i}", s.name);
        s.duration = 10.0;
        let engines = landfish::engines::selected(None).expect("the built-in engines");
        let c =
            comparison::run(&s, &engines, &settings).unwrap_or_else(|e| panic!("{}: {e}", s.name));
        for e in &c.engines {
            let g = e
                .gates
                .iter()
                .find(|g| g.quantity() == Quantity::PositionError)
                .unwrap_or_else(|| panic!("{} {}: no position gate", s.name, e.engine));
            println!(
                "{} {}: position {:.3e} (limit {})",
                s.name,
                e.engine,
                g.value(),
                g.limit()
            );
            if g.exceeded() {
                beyond.push(format!("{} {}: {:.3e}", s.name, e.engine, g.value()));
            }
        }
    }
    assert!(beyond.is_empty(), "beyond the stated limits: {beyond:#?}");
}
