//! Dotted keys into a scenario's TOML (`params.m_h`, `initial.theta`,
//! `control.stages.1.k`, `dt`): the one way a sweep's axes and the Python
//! package's attribute edits name a value of a scenario. A numeric part
//! indexes an array.

use toml::Value;

/// The value at the dotted `key` of `root`, if there is one.
pub fn get<'a>(root: &'a Value, key: &str) -> Option<&'a Value> {
    let mut node = root;
    for part in key.split('.') {
        node = match node {
            Value::Table(t) => t.get(part),
            Value::Array(a) => part.parse::<usize>().ok().and_then(|i| a.get(i)),
            _ => None,
        }?;
    }
    Some(node)
}

/// The value at the dotted `key` of `root`, to change in place.
pub fn get_mut<'a>(root: &'a mut Value, key: &str) -> Option<&'a mut Value> {
    let mut node = root;
    for part in key.split('.') {
        node = match node {
            Value::Table(t) => t.get_mut(part),
            Value::Array(a) => part.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
            _ => None,
        }?;
    }
    Some(node)
}

/// Sets the dotted `key` of `root` to `value`; the key must exist and the
/// value keep its type, except that a number stays a float where the
/// scenario has one (TOML's `2` is an integer, every scenario number a
/// float).
pub fn set(root: &mut Value, key: &str, value: Value) -> Result<(), String> {
    let node = get_mut(root, key).ok_or_else(|| not_a_key(key))?;
    *node = match (&*node, value) {
        (Value::Float(_), Value::Integer(i)) => Value::Float(i as f64),
        (Value::Float(_), v @ Value::Float(_)) => v,
        (Value::String(_), v @ Value::String(_)) => v,
        (old, v) => {
            return Err(format!(
                "`{key}` is a {} in the scenario; {v} is a {}",
                old.type_str(),
                v.type_str()
            ))
        }
    };
    Ok(())
}

/// The message for a key the scenario does not have.
pub fn not_a_key(key: &str) -> String {
    format!("`{key}` is not a key of the scenario")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Value {
        toml::from_str::<toml::Table>(
            "dt = 0.001\n[params]\nb = 1.0\n[control]\nkind = \"two_step\"\n\
             [[control.stages]]\nk = 10.0\n[[control.stages]]\nk = 1.0\n",
        )
        .map(Value::Table)
        .unwrap()
    }

    #[test]
    fn keys_reach_tables_and_array_items() {
        let d = doc();
        assert_eq!(get(&d, "params.b"), Some(&Value::Float(1.0)));
        assert_eq!(get(&d, "control.stages.1.k"), Some(&Value::Float(1.0)));
        assert_eq!(get(&d, "control.stages.2.k"), None);
        assert_eq!(get(&d, "params.q"), None);
        assert_eq!(get(&d, "dt.x"), None);
    }

    #[test]
    fn set_keeps_floats_floats_and_refuses_other_types() {
        let mut d = doc();
        set(&mut d, "control.stages.0.k", Value::Integer(2)).unwrap();
        assert_eq!(get(&d, "control.stages.0.k"), Some(&Value::Float(2.0)));
        let e = set(&mut d, "params.b", Value::String("x".into())).unwrap_err();
        assert_eq!(
            e,
            "`params.b` is a float in the scenario; \"x\" is a string"
        );
        assert_eq!(
            set(&mut d, "params.q", Value::Float(1.0)).unwrap_err(),
            "`params.q` is not a key of the scenario"
        );
    }
}
