//! `landfish.Run`: one engine's run of a scenario as NumPy arrays, one per
//! column of `landfish run`'s CSV, with the same names and units
//! (`landfish::csv::COLUMNS`).

use models::{Switch, Trajectory};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyAttributeError, PyImportError, PyKeyError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::IntoPyObjectExt;

use landfish::csv::{values, COLUMNS};

/// A finished run: one NumPy array per column (`run.t`, `run.j_lt`,
/// `run["theta"]`), sampled every `sample` seconds and at the end. `tau`
/// is NaN where an engine applied no torque yet (t = 0).
#[pyclass(name = "Run", module = "landfish", frozen)]
pub struct PyRun {
    /// The engine that made it.
    #[pyo3(get)]
    engine: String,
    /// The scenario's name.
    #[pyo3(get)]
    scenario: String,
    /// One read-only array per column, in `COLUMNS` order.
    arrays: Vec<Py<PyArray1<f64>>>,
    samples: usize,
    /// Where a two-step controller switched: (stage, t in s, cause).
    switch_list: Vec<(usize, f64, String)>,
}

impl PyRun {
    pub fn new(py: Python<'_>, run: &Trajectory, dt: f64) -> PyResult<PyRun> {
        let mut columns: Vec<Vec<f64>> = (0..COLUMNS.len())
            .map(|_| Vec::with_capacity(run.samples.len()))
            .collect();
        for sample in &run.samples {
            for (column, v) in columns.iter_mut().zip(values(sample)) {
                column.push(v);
            }
        }
        let arrays = columns
            .into_iter()
            .map(|c| {
                let array = PyArray1::from_vec(py, c);
                // A result is what the engine computed: edits go to copies.
                array.readwrite().make_nonwriteable();
                array.unbind()
            })
            .collect();
        Ok(PyRun {
            engine: run.engine.clone(),
            scenario: run.scenario.clone(),
            arrays,
            samples: run.samples.len(),
            switch_list: run
                .switches
                .iter()
                .enumerate()
                .map(|(i, s): (usize, &Switch)| (i, s.time(dt), s.cause.describe().to_string()))
                .collect(),
        })
    }

    fn column(&self, py: Python<'_>, name: &str) -> Option<Py<PyArray1<f64>>> {
        COLUMNS
            .iter()
            .position(|c| *c == name)
            .map(|i| self.arrays[i].clone_ref(py))
    }
}

#[pymethods]
impl PyRun {
    /// The column names, in the CSV's order.
    #[getter]
    fn columns(&self) -> Vec<&'static str> {
        COLUMNS.to_vec()
    }

    /// Where each stage of a two-step controller ended: dicts with
    /// `stage`, `t` (s) and `cause`; empty for other controls.
    #[getter]
    fn switches(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        self.switch_list
            .iter()
            .map(|(stage, t, cause)| {
                let d = PyDict::new(py);
                d.set_item("stage", stage)?;
                d.set_item("t", t)?;
                d.set_item("cause", cause)?;
                d.into_py_any(py)
            })
            .collect()
    }

    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyArray1<f64>>> {
        self.column(py, name).ok_or_else(|| {
            PyAttributeError::new_err(format!(
                "a run has no column `{name}` (columns: {})",
                COLUMNS.join(", ")
            ))
        })
    }

    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyArray1<f64>>> {
        self.column(py, name).ok_or_else(|| {
            PyKeyError::new_err(format!(
                "a run has no column `{name}` (columns: {})",
                COLUMNS.join(", ")
            ))
        })
    }

    fn __len__(&self) -> usize {
        self.samples
    }

    fn __dir__(&self) -> Vec<String> {
        let mut names: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
        names.extend(
            [
                "engine",
                "scenario",
                "columns",
                "switches",
                "to_dict",
                "to_pandas",
            ]
            .iter()
            .map(|s| s.to_string()),
        );
        names
    }

    /// `{column: array}`.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyDict>> {
        let d = PyDict::new(py);
        for (name, array) in COLUMNS.iter().zip(&self.arrays) {
            d.set_item(name, array.clone_ref(py))?;
        }
        Ok(d.unbind())
    }

    /// A pandas DataFrame with one column per array (needs pandas).
    fn to_pandas(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let pandas = py
            .import("pandas")
            .map_err(|_| PyImportError::new_err("to_pandas needs pandas: pip install pandas"))?;
        let frame = pandas.getattr("DataFrame")?.call1((self.to_dict(py)?,))?;
        Ok(frame.unbind())
    }

    fn __repr__(&self) -> String {
        format!(
            "<landfish.Run {:?} on {}: {} samples>",
            self.scenario, self.engine, self.samples
        )
    }
}
