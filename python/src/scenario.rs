//! `landfish.Scenario`: a scenario a notebook can edit, `sc.params.b = 1.2`
//! or `sc["control.stages.1.k"] = 2.0`, kept as the scenario's TOML
//! document so that every key the file format has is an attribute, named as
//! in the file ([`models::keys`] paths).
//!
//! An edit must name an existing key and keep the scenario readable by its
//! schema, else it is refused at once; the rules between fields (a sample a
//! whole number of steps, positive masses) are checked when the scenario is
//! used, or by `validate()`, so that fields that depend on each other can be
//! changed one at a time.

use models::{keys, Scenario};
use pyo3::exceptions::{PyAttributeError, PyIndexError, PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use pyo3::IntoPyObjectExt;
use serde::Deserialize;
use toml::Value;

use crate::errors;

/// A landfish scenario: parameters, initial state, control and timing.
/// Attributes are the scenario file's keys; tables and arrays come back
/// as views that edit this scenario.
#[pyclass(name = "Scenario", module = "landfish")]
pub struct PyScenario {
    /// The scenario as its TOML document; always readable as a
    /// [`Scenario`], not always valid.
    doc: Value,
}

impl PyScenario {
    pub fn new(scenario: &Scenario) -> PyScenario {
        PyScenario {
            doc: Value::try_from(scenario).expect("a scenario always serializes"),
        }
    }

    /// The scenario, validated.
    pub fn scenario(&self) -> PyResult<Scenario> {
        let scenario = read(&self.doc).map_err(errors::input)?;
        scenario
            .validate()
            .map_err(|e| errors::input(e.to_string()))?;
        Ok(scenario)
    }

    /// The value at `key`: a scalar, or a [`Section`] view of a table or
    /// array. A missing key is `missing`'s error (AttributeError for an
    /// attribute, KeyError for an item).
    fn get(slf: &Bound<'_, Self>, key: &str, missing: fn(String) -> PyErr) -> PyResult<Py<PyAny>> {
        let py = slf.py();
        let this = slf.try_borrow()?;
        let value = keys::get(&this.doc, key).ok_or_else(|| missing(keys::not_a_key(key)))?;
        match value {
            Value::Table(_) | Value::Array(_) => Section {
                owner: slf.clone().unbind(),
                path: key.to_string(),
            }
            .into_py_any(py),
            scalar => scalar_to_py(py, scalar),
        }
    }

    /// Sets `key` of the scenario `owner` to the Python `value`. The value
    /// is converted before the scenario is borrowed for writing, since it
    /// may be a view of the same scenario (`sc.params = sc.params`).
    fn set(
        owner: &Bound<'_, Self>,
        key: &str,
        value: &Bound<'_, PyAny>,
        missing: fn(String) -> PyErr,
    ) -> PyResult<()> {
        let new = from_py(value, key)?;
        let mut this = owner.try_borrow_mut()?;
        let mut doc = this.doc.clone();
        let node = keys::get_mut(&mut doc, key).ok_or_else(|| missing(keys::not_a_key(key)))?;
        *node = new;
        let scenario = read(&doc).map_err(|reason| errors::input(format!("{key}: {reason}")))?;
        // Kept as the schema writes it: Python's 2 becomes the float 2.0
        // wherever it stands, so equal scenarios compare equal.
        this.doc = Value::try_from(&scenario).expect("a scenario always serializes");
        Ok(())
    }

    /// The keys directly under `key` ("" for the top), for `dir()`.
    fn children(&self, key: &str) -> Vec<String> {
        let node = if key.is_empty() {
            Some(&self.doc)
        } else {
            keys::get(&self.doc, key)
        };
        match node {
            Some(Value::Table(t)) => t.keys().cloned().collect(),
            _ => Vec::new(),
        }
    }

    fn toml_of(&self, key: &str) -> String {
        match keys::get(&self.doc, key) {
            Some(Value::Table(t)) => toml::to_string(t).unwrap_or_default(),
            Some(other) => other.to_string(),
            None => String::new(),
        }
    }
}

/// The document read by the scenario schema; the schema's message where it
/// cannot be.
fn read(doc: &Value) -> Result<Scenario, String> {
    Scenario::deserialize(doc.clone()).map_err(|e: toml::de::Error| e.message().to_string())
}

#[pymethods]
impl PyScenario {
    /// A scenario from TOML text (the file format `landfish.load` reads).
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<PyScenario> {
        Scenario::from_toml(text, "scenario")
            .map(|s| PyScenario::new(&s))
            .map_err(|e| errors::input(e.to_string()))
    }

    /// The scenario as TOML text, the file format; raises InputError if it
    /// is not valid.
    fn to_toml(&self) -> PyResult<String> {
        Ok(self.scenario()?.to_toml())
    }

    /// Raises InputError, naming the field, if the scenario cannot run.
    fn validate(&self) -> PyResult<()> {
        self.scenario().map(|_| ())
    }

    /// An independent copy.
    fn copy(&self) -> PyScenario {
        PyScenario {
            doc: self.doc.clone(),
        }
    }

    fn __getattr__(slf: &Bound<'_, Self>, name: &str) -> PyResult<Py<PyAny>> {
        PyScenario::get(slf, name, PyAttributeError::new_err)
    }

    fn __setattr__(slf: &Bound<'_, Self>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        PyScenario::set(slf, name, value, PyAttributeError::new_err)
    }

    /// `sc["params.b"]`: a dotted key, as a sweep's axes name them.
    fn __getitem__(slf: &Bound<'_, Self>, key: &str) -> PyResult<Py<PyAny>> {
        PyScenario::get(slf, key, PyKeyError::new_err)
    }

    fn __setitem__(slf: &Bound<'_, Self>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        PyScenario::set(slf, key, value, PyKeyError::new_err)
    }

    fn __dir__(&self) -> Vec<String> {
        let mut names = self.children("");
        names.extend(
            ["from_toml", "to_toml", "validate", "copy"]
                .iter()
                .map(|s| s.to_string()),
        );
        names
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyScenario>()
            .ok()
            .and_then(|o| o.try_borrow().ok().map(|o| o.doc == self.doc))
            .unwrap_or(false)
    }

    fn __repr__(&self) -> String {
        let name = keys::get(&self.doc, "name")
            .and_then(Value::as_str)
            .unwrap_or("?");
        format!("<landfish.Scenario {name:?}>")
    }
}

/// A table or array of a scenario (`sc.params`, `sc.control.stages`): its
/// attributes and items read and edit that scenario.
#[pyclass(name = "Section", module = "landfish")]
pub struct Section {
    owner: Py<PyScenario>,
    path: String,
}

impl Section {
    fn key(&self, name: &str) -> String {
        format!("{}.{name}", self.path)
    }

    /// The node this section views, as a copy (None if it is gone).
    fn node(&self, py: Python<'_>) -> PyResult<Option<Value>> {
        let owner = self.owner.bind(py).try_borrow()?;
        Ok(keys::get(&owner.doc, &self.path).cloned())
    }

    /// The dotted key of an item: a name in a table, an int (negative from
    /// the end) in an array.
    fn item_key(&self, py: Python<'_>, index: &Bound<'_, PyAny>) -> PyResult<String> {
        if let Some(Value::Table(_)) = self.node(py)? {
            let name: String = index.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{}: a table's items are named by strings",
                    self.path
                ))
            })?;
            return Ok(self.key(&name));
        }
        let i: isize = index.extract().map_err(|_| {
            PyTypeError::new_err(format!("{}: an array's index is an int", self.path))
        })?;
        let len = self.__len__(py)? as isize;
        let at = if i < 0 { i + len } else { i };
        if !(0..len).contains(&at) {
            return Err(PyIndexError::new_err(format!(
                "{}: index {i} is out of range (it has {len})",
                self.path
            )));
        }
        Ok(self.key(&at.to_string()))
    }
}

#[pymethods]
impl Section {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        PyScenario::get(
            self.owner.bind(py),
            &self.key(name),
            PyAttributeError::new_err,
        )
    }

    fn __setattr__(&self, py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        PyScenario::set(
            self.owner.bind(py),
            &self.key(name),
            value,
            PyAttributeError::new_err,
        )
    }

    fn __getitem__(&self, py: Python<'_>, index: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let key = self.item_key(py, index)?;
        PyScenario::get(self.owner.bind(py), &key, PyKeyError::new_err)
    }

    fn __setitem__(
        &self,
        py: Python<'_>,
        index: &Bound<'_, PyAny>,
        value: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let key = self.item_key(py, index)?;
        PyScenario::set(self.owner.bind(py), &key, value, PyKeyError::new_err)
    }

    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        Ok(match self.node(py)? {
            Some(Value::Array(a)) => a.len(),
            Some(Value::Table(t)) => t.len(),
            _ => 0,
        })
    }

    /// A table's keys, as a dict's; an array's items.
    fn __iter__(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let items: Vec<Py<PyAny>> = match self.node(py)? {
            Some(Value::Table(t)) => t
                .keys()
                .map(|k| k.into_py_any(py))
                .collect::<PyResult<_>>()?,
            Some(Value::Array(a)) => (0..a.len())
                .map(|i| {
                    let key = self.key(&i.to_string());
                    PyScenario::get(self.owner.bind(py), &key, PyKeyError::new_err)
                })
                .collect::<PyResult<_>>()?,
            _ => Vec::new(),
        };
        Ok(PyList::new(py, items)?.try_iter()?.into_any().unbind())
    }

    /// A key of a table; an item of an array.
    fn __contains__(&self, py: Python<'_>, item: &Bound<'_, PyAny>) -> PyResult<bool> {
        match self.node(py)? {
            Some(Value::Table(t)) => Ok(item.extract::<String>().is_ok_and(|k| t.contains_key(&k))),
            Some(array @ Value::Array(_)) => to_py(py, &array)?.bind(py).contains(item),
            _ => Ok(false),
        }
    }

    /// A table's keys.
    fn keys(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        Ok(self.owner.bind(py).try_borrow()?.children(&self.path))
    }

    fn __dir__(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        let mut names = self.keys(py)?;
        names.extend(["keys", "to_python"].iter().map(|s| s.to_string()));
        Ok(names)
    }

    /// The section as a plain dict or list (a copy).
    fn to_python(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let value = self
            .node(py)?
            .ok_or_else(|| PyAttributeError::new_err(keys::not_a_key(&self.path)))?;
        to_py(py, &value)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let text = self.owner.bind(py).try_borrow()?.toml_of(&self.path);
        Ok(format!(
            "<landfish.Section {}>\n{}",
            self.path,
            text.trim_end()
        ))
    }
}

fn scalar_to_py(py: Python<'_>, value: &Value) -> PyResult<Py<PyAny>> {
    match value {
        Value::Float(f) => f.into_py_any(py),
        Value::Integer(i) => i.into_py_any(py),
        Value::String(s) => s.into_py_any(py),
        Value::Boolean(b) => b.into_py_any(py),
        Value::Datetime(d) => d.to_string().into_py_any(py),
        Value::Table(_) | Value::Array(_) => to_py(py, value),
    }
}

/// A TOML value as plain Python data.
fn to_py(py: Python<'_>, value: &Value) -> PyResult<Py<PyAny>> {
    match value {
        Value::Table(t) => {
            let dict = PyDict::new(py);
            for (k, v) in t {
                dict.set_item(k, to_py(py, v)?)?;
            }
            dict.into_py_any(py)
        }
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|v| to_py(py, v))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_py_any(py)
        }
        scalar => scalar_to_py(py, scalar),
    }
}

/// Python data as a TOML value; `key` names it in the error.
fn from_py(value: &Bound<'_, PyAny>, key: &str) -> PyResult<Value> {
    // bool before int: Python's True is an int.
    if value.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        let i: i64 = value
            .extract()
            .map_err(|_| errors::input(format!("{key}: {value} does not fit in 64 bits")))?;
        return Ok(Value::Integer(i));
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(Value::String(value.extract()?));
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in dict.iter() {
            let k: String = k
                .extract()
                .map_err(|_| errors::input(format!("{key}: a table's keys are strings")))?;
            let item = from_py(&v, &format!("{key}.{k}"))?;
            table.insert(k, item);
        }
        return Ok(Value::Table(table));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items = value
            .try_iter()?
            .enumerate()
            .map(|(i, v)| from_py(&v?, &format!("{key}.{i}")))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(Value::Array(items));
    }
    // A NumPy scalar, a Section or anything else that is a number.
    if let Ok(f) = value.extract::<f64>() {
        return Ok(Value::Float(f));
    }
    if let Ok(section) = value.cast::<Section>() {
        let plain = section.try_borrow()?.to_python(value.py())?;
        return from_py(plain.bind(value.py()), key);
    }
    Err(errors::input(format!(
        "{key}: a {} is not a scenario value (a number, string, bool, dict or list)",
        value.get_type().name()?
    )))
}
