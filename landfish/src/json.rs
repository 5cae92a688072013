//! JSON forms of comparison results.

use serde_json::{json, Map, Value};

use compare::gates::Kind;
use compare::Comparison;

/// `{"name": …, "kind": …, "engines": {"<engine>": {metrics…, "gates_passed": …}}}`.
pub fn scenario_value(c: &Comparison) -> Value {
    let mut engines = Map::new();
    for e in &c.engines {
        engines.insert(
            e.engine.clone(),
            serde_json::to_value(e).expect("metrics serialize"),
        );
    }
    json!({
        "name": c.scenario.name,
        "kind": Kind::of(&c.scenario),
        "duration": c.scenario.duration,
        "dt": c.scenario.dt,
        "amplification": c.amplification,
        "engines": engines,
    })
}

/// One comparison as pretty JSON text.
pub fn comparison(c: &Comparison) -> String {
    serde_json::to_string_pretty(&scenario_value(c)).expect("JSON values serialize")
}
