//! JSON forms of comparison results.

use serde_json::{json, Map, Value};

use crate::comparison::ScenarioComparison;

/// `{"name": …, "kind": …, "engines": {"<engine>": {metrics…, "gates_passed": …}}}`.
pub fn scenario_value(c: &ScenarioComparison) -> Value {
    let mut engines = Map::new();
    for e in &c.engines {
        engines.insert(
            e.engine.clone(),
            serde_json::to_value(e).expect("metrics serialize"),
        );
    }
    json!({
        "name": c.scenario.name,
        "kind": crate::gates::Kind::of(&c.scenario),
        "duration": c.scenario.duration,
        "dt": c.scenario.dt,
        "amplification": c.amplification,
        "engines": engines,
    })
}

/// One comparison as pretty JSON text.
pub fn comparison(c: &ScenarioComparison) -> String {
    serde_json::to_string_pretty(&scenario_value(c)).expect("JSON values serialize")
}
