//! The landfish harness as the Python module `landfish` (PyO3, built with
//! maturin), for notebooks beside MuJoCo's own bindings. It is glue over the
//! same crates the CLI uses, and computes nothing of its own: scenarios are
//! `models`' (edited through their TOML keys), runs go through the CLI's
//! engine registry, a comparison is `compare`'s and comes back as the JSON
//! `landfish compare --json` prints, and the MJCF and ctrl trace are
//! `mujoco_model`'s. Errors are the CLI's one-line messages, raised as
//! `landfish.InputError` or `landfish.RunError`. Every run, comparison and
//! export releases the GIL.
//!
//! Functions taking a scenario accept a `landfish.Scenario`, a
//! built-in's name or a path to a TOML file.

mod cancel;
mod errors;
mod result;
mod scenario;

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ::compare::{comparison, CompareError, EngineUnderTest, Settings};
use models::{EngineError, Scenario};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;

use landfish::commands::scenario_args::with_overrides;
use landfish::{engines, json, CliError};

use crate::result::PyRun;
use crate::scenario::{PyScenario, Section};

/// How often a run looks for Ctrl-C: reattaching to the interpreter can
/// wait for another Python thread's switch interval (5 ms), so it is done
/// by the clock, not per sample, and an interrupt is still felt at once.
const SIGNAL_CHECK_INTERVAL: Duration = Duration::from_millis(50);

/// A scenario argument: a `Scenario`, a built-in's name or a TOML path.
fn scenario_of(value: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    if let Ok(sc) = value.cast::<PyScenario>() {
        return sc.try_borrow()?.scenario();
    }
    let path: PathBuf = value.extract().map_err(|_| {
        errors::input(format!(
            "scenario: a {} is not a landfish.Scenario, a built-in's name or a path",
            value
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })?;
    Scenario::resolve(&path.to_string_lossy()).map_err(|e| errors::input(e.to_string()))
}

/// The built-in scenarios' names: the paper's figures, then the c1 < 0 case.
#[pyfunction(name = "scenarios")]
fn builtin_scenarios() -> Vec<&'static str> {
    models::builtin_names()
}

/// The engines' names, the reference (`analytic-adaptive`, DOP853) first.
#[pyfunction(name = "engines")]
fn engine_names() -> Vec<&'static str> {
    engines::names()
}

/// A scenario by built-in name or TOML path, to edit and run.
#[pyfunction]
fn load(path_or_name: &Bound<'_, PyAny>) -> PyResult<PyScenario> {
    scenario_of(path_or_name).map(|s| PyScenario::new(&s))
}

/// What stopped a run: the harness's error, or Ctrl-C.
enum Stop {
    Failed(CliError),
    Interrupted(PyErr),
}

impl From<EngineError> for Stop {
    fn from(e: EngineError) -> Self {
        Stop::Failed(e.into())
    }
}

/// Runs `scenario` on `engine` (a name from `engines()`, or a mutant
/// `ENGINE+PARAM*FACTOR`); `dt`, `duration` and `sample` (s) override the
/// scenario's. Returns a `Run` of NumPy arrays. The GIL is released while
/// the engine runs; Ctrl-C stops it when it runs on the main thread (where
/// Python delivers signals).
#[pyfunction(name = "run")]
#[pyo3(signature = (scenario, engine = "mujoco", dt = None, duration = None, sample = None))]
fn run_scenario(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    engine: &str,
    dt: Option<f64>,
    duration: Option<f64>,
    sample: Option<f64>,
) -> PyResult<PyRun> {
    let scenario =
        with_overrides(scenario_of(scenario)?, dt, duration, sample).map_err(errors::to_py)?;
    let engine_name = engine.to_string();
    let outcome = py.detach(|| -> Result<_, Stop> {
        let engine = engines::by_name("engine", &engine_name)
            .map_err(Stop::Failed)?
            .engine;
        let mut checked = Instant::now();
        models::run_until(engine.as_ref(), &scenario, |_| {
            if checked.elapsed() >= SIGNAL_CHECK_INTERVAL {
                Python::attach(|py| py.check_signals()).map_err(Stop::Interrupted)?;
                checked = Instant::now();
            }
            Ok(())
        })
    });
    match outcome {
        Ok(trajectory) => PyRun::new(py, &trajectory, scenario.dt),
        Err(Stop::Failed(e)) => Err(errors::to_py(e)),
        Err(Stop::Interrupted(e)) => Err(e),
    }
}

/// Measures `engines` (names, or None for every engine but the reference)
/// against the reference on `scenario`: the same metrics and gates as
/// `landfish compare --json` and the report's `metrics.json`, as a dict.
/// `window` is the shadow window (s); `refine=False` skips the runs at
/// dt/2 and dt/4 that separate model error from step error (in closed
/// loop, as `compare`'s default, made over windows restarted at the
/// reference's state);
/// `hold_accuracy=True` holds each engine to the accuracy it states at this
/// dt (`--hold-accuracy`). A verdict that is not "agrees" is a result
/// (each engine's `verdict` and `summary`), not an exception. The GIL
/// is released; Ctrl-C on the main thread stops the engines' runs at their
/// next sample and raises KeyboardInterrupt.
#[pyfunction(name = "compare")]
#[pyo3(signature = (scenario, engines = None, window = None, refine = true, hold_accuracy = false))]
fn compare_engines(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    engines: Option<Vec<String>>,
    window: Option<f64>,
    refine: bool,
    hold_accuracy: bool,
) -> PyResult<Py<PyAny>> {
    let scenario = scenario_of(scenario)?;
    if let Some(names) = &engines {
        if names.is_empty() {
            return Err(errors::input(
                "engines: the list is empty (None compares every engine but the reference)",
            ));
        }
        let is_list =
            |n: &str| landfish::engine_name::split_list(n).is_ok_and(|names| names.len() > 1);
        if let Some(name) = names.iter().find(|n| is_list(n)) {
            return Err(errors::input(format!(
                "engines: `{name}` is not an engine's name; give a list of names"
            )));
        }
    }
    let settings = Settings {
        window: window.unwrap_or(::compare::shadow::DEFAULT_WINDOW),
        refine,
        steps: ::compare::Steps::default(),
        storage: ::compare::Storage::Auto,
        policy: ::compare::Policy { hold_accuracy },
        ..Settings::default()
    };
    let cancel = Arc::new(AtomicBool::new(false));
    let under_test: Vec<EngineUnderTest> =
        engines::selected_names("engines", &engines.unwrap_or_default())
            .map_err(errors::to_py)?
            .into_iter()
            .map(|e| EngineUnderTest {
                engine: Box::new(cancel::Cancellable::new(e.engine, Arc::clone(&cancel))),
                accuracy: e.accuracy,
            })
            .collect();
    let outcome = watching_signals(py, &cancel, || {
        comparison::run(&scenario, &under_test, &settings)
    });
    let result = match outcome {
        (_, Some(interrupt)) => return Err(interrupt),
        (result, None) => result.map_err(|e| {
            errors::to_py(match e {
                CompareError::Window(reason) => CliError::Input(format!("window: {reason}")),
                other => other.into(),
            })
        })?,
    };
    let text = json::comparison(&result);
    let loads = py.import("json")?.getattr("loads")?;
    Ok(loads.call1((text,))?.unbind())
}

/// Runs `work` on a thread of its own while this one watches for Ctrl-C,
/// which Python delivers to the main thread only: on an interrupt `cancel`
/// is set (the engines wrapped in [`cancel::Cancellable`] stop at their
/// next sample) and the interrupt is returned beside the work's result.
fn watching_signals<T: Send>(
    py: Python<'_>,
    cancel: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> (T, Option<PyErr>) {
    py.detach(|| {
        std::thread::scope(|scope| {
            let (done, finished) = mpsc::channel();
            let worker = scope.spawn(move || {
                let result = work();
                // The receiver waits until this is sent.
                let _ = done.send(());
                result
            });
            let mut interrupt = None;
            while let Err(RecvTimeoutError::Timeout) = finished.recv_timeout(SIGNAL_CHECK_INTERVAL)
            {
                if interrupt.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        cancel.store(true, Ordering::Relaxed);
                        interrupt = Some(e);
                    }
                }
            }
            let result = worker
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            (result, interrupt)
        })
    })
}

/// Which landfish a run is: the structure `landfish fit --json` prints, as
/// a dict. Give `engine` (a name, settings and mutants allowed: fitted at
/// dt, dt/2 and dt/4 and extrapolated unless `refine=False`) or
/// `trajectory` (a CSV of a run made elsewhere, named `name` or by its
/// file's stem). `params` is a list of parameter names (default: all six),
/// `window` the shooting window (s), `torque=False` leaves τ out,
/// `max_iterations` bounds each solve (beyond it: RunError). The GIL
/// is released; Ctrl-C stops the engine's runs at their next sample and
/// raises KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (scenario, engine = None, trajectory = None, name = None, params = None, window = None, torque = true, refine = true, max_iterations = ::compare::fit::DEFAULT_MAX_ITERATIONS as i64))]
#[allow(clippy::too_many_arguments)]
fn fit(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    engine: Option<&str>,
    trajectory: Option<PathBuf>,
    name: Option<String>,
    params: Option<Vec<String>>,
    window: Option<f64>,
    torque: bool,
    refine: bool,
    // Signed, so that a negative bound is the same InputError as 0, not
    // PyO3's OverflowError.
    max_iterations: i64,
) -> PyResult<Py<PyAny>> {
    use landfish::commands::fit as fit_command;
    let scenario = scenario_of(scenario)?;
    let options = ::compare::fit::Options {
        params: fit_command::params("params", &params.map_or("all".to_string(), |p| p.join(",")))
            .map_err(errors::to_py)?,
        window: window.unwrap_or(::compare::shadow::DEFAULT_WINDOW),
        torque,
        max_iterations: usize::try_from(max_iterations)
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| {
                errors::input(format!(
                    "max_iterations: {max_iterations} must be at least 1"
                ))
            })?,
    };
    let cancel = Arc::new(AtomicBool::new(false));
    let fitted = match (engine, trajectory) {
        (Some(engine), None) => {
            let e = engines::under_test("engine", engine).map_err(errors::to_py)?;
            let subject = e.engine.name().to_string();
            let engine = EngineUnderTest {
                engine: Box::new(cancel::Cancellable::new(e.engine, Arc::clone(&cancel))),
                accuracy: e.accuracy,
            };
            let (result, interrupt) = watching_signals(py, &cancel, || {
                fit_command::of_engine(&engine, &scenario, &options, refine)
            });
            if let Some(interrupt) = interrupt {
                return Err(interrupt);
            }
            (subject, result)
        }
        (None, Some(path)) => {
            let subject = name.unwrap_or_else(|| {
                path.file_stem().map_or("trajectory".to_string(), |s| {
                    s.to_string_lossy().into_owned()
                })
            });
            let result = py.detach(|| -> Result<_, CliError> {
                landfish::trajectory::check_name("name", &subject)?;
                let run = landfish::trajectory::read(&path, &subject, &scenario)?;
                Ok(fit_command::Outcome::Single(Box::new(::compare::fit::fit(
                    &scenario, &run, &options,
                )?)))
            });
            (subject, result)
        }
        _ => {
            return Err(errors::input(
                "fit: give engine= or trajectory=, one of them".to_string(),
            ))
        }
    };
    let (subject, result) = fitted;
    let text = result
        .map_err(|e| {
            errors::to_py(match e {
                CliError::Input(reason) => {
                    CliError::Input(reason.replacen("--window", "window", 1))
                }
                other => other,
            })
        })?
        .json(&subject);
    let loads = py.import("json")?.getattr("loads")?;
    Ok(loads.call1((text,))?.unbind())
}

fn target_of(target: &str) -> PyResult<mujoco_model::Target> {
    mujoco_model::Target::from_name(target)
        .map_err(|reason| errors::input(format!("target: {reason}")))
}

/// The MuJoCo settings of `engine` (`mujoco` or `mujoco[KEY=VALUE,…]`) for
/// `target`, as `landfish export-mjcf --engine … --target …` takes them.
fn export_settings(target: &str, engine: &str) -> PyResult<mujoco_model::Settings> {
    Ok(target_of(target)?
        .settings_from(engines::mujoco_settings("engine", engine).map_err(errors::to_py)?))
}

/// The scenario's standalone MJCF for `target` (`mujoco`, the engine's own
/// model, or `mjx`, without the noslip pass MJX lacks) with the settings of
/// `engine` (`mujoco[impratio=10]`, …), as the text `landfish export-mjcf`
/// writes.
#[pyfunction]
#[pyo3(signature = (scenario, target = "mujoco", engine = "mujoco"))]
fn export_mjcf(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    target: &str,
    engine: &str,
) -> PyResult<String> {
    let scenario = scenario_of(scenario)?;
    let settings = export_settings(target, engine)?;
    py.detach(|| mujoco_model::export_mjcf_with(&scenario, &settings))
        .map_err(|e| errors::input(e.to_string()))
}

/// The servos' ctrl (commanded φ, α) before each MuJoCo step of the
/// scenario's run on the `target` file with `engine`'s settings, an (n, 2)
/// array: what a replay of `export_mjcf(scenario, target, engine)` in
/// another simulator writes to `data.ctrl` before each `mj_step`, so the
/// controller runs once, here. In closed loop it is the command MuJoCo's
/// own states gave.
#[pyfunction]
#[pyo3(signature = (scenario, target = "mujoco", engine = "mujoco"))]
fn ctrl_trace<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    target: &str,
    engine: &str,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let scenario = scenario_of(scenario)?;
    let settings = export_settings(target, engine)?;
    let trace = py
        .detach(|| mujoco_model::ctrl_trace(&scenario, &settings))
        .map_err(|e| errors::to_py(e.into()))?;
    let rows = trace.len();
    let flat: Vec<f64> = trace.into_iter().flatten().collect();
    PyArray1::from_vec(py, flat).reshape([rows, 2])
}

/// The landfish harness: the paper's two-link vehicle with a no-slip wheel,
/// modelled analytically, in rapier and in MuJoCo, and measured against
/// the reduced equations.
// The classes borrow their state checked (`try_borrow`), but a scenario
// shared between threads is edited under the GIL: the module does not
// claim free-threaded support.
#[pymodule(gil_used = true)]
fn _landfish(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<PyScenario>()?;
    m.add_class::<Section>()?;
    m.add_class::<PyRun>()?;
    m.add_function(wrap_pyfunction!(builtin_scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(engine_names, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(compare_engines, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(export_mjcf, m)?)?;
    m.add_function(wrap_pyfunction!(ctrl_trace, m)?)?;
    Ok(())
}
