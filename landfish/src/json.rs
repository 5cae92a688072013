//! JSON forms of comparison results.

use serde_json::{json, Map, Value};

use compare::gates::Kind;
use compare::verdict::Counts;
use compare::Comparison;

/// `{"name": …, "kind": …, "engines": {"<engine>": {metrics…, "gates": …,
/// "verdict": …, "summary": …}}}`: the verdict and its line are derived
/// from the checks here, not stored beside them.
pub fn scenario_value(c: &Comparison) -> Value {
    let mut engines = Map::new();
    for e in &c.engines {
        let mut value = serde_json::to_value(e).expect("metrics serialize");
        if let Value::Object(fields) = &mut value {
            let binding = e.gates.iter().filter(|g| g.binding());
            fields.insert("verdict".into(), json!(e.verdict()));
            fields.insert("checks".into(), json!(Counts::of(binding)));
            fields.insert(
                "summary".into(),
                json!(compare::verdict::line(e, &c.scenario.name)),
            );
        }
        engines.insert(e.engine.clone(), value);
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

/// One comparison as pretty JSON text, with the provenance record.
pub fn comparison(c: &Comparison) -> String {
    pretty(stamped(scenario_value(c)))
}

/// `value` (an object) with `schema_version` and `provenance` first.
pub fn stamped(value: Value) -> Value {
    let mut out = Map::new();
    out.insert(
        "schema_version".into(),
        json!(crate::provenance::SCHEMA_VERSION),
    );
    out.insert(
        "provenance".into(),
        crate::provenance::Provenance::now().value(),
    );
    if let Value::Object(fields) = value {
        out.extend(fields);
    }
    Value::Object(out)
}

/// A list as `{"schema_version", "provenance", key: list}`.
pub fn stamped_list(key: &str, list: Value) -> Value {
    stamped(json!({ key: list }))
}

/// Pretty JSON text ending in a newline.
pub fn pretty(value: Value) -> String {
    serde_json::to_string_pretty(&value).expect("JSON values serialize") + "\n"
}
