//! A settings map's cells: one engine, under the settings its name states,
//! on one scenario, measured by the comparison's own code
//! ([`compare::comparison::Context::judge`]): its run at dt, its runs at
//! dt/2 and dt/4, the model error extrapolated from them and the
//! model-error check that judges it. Nothing here measures anything
//! `compare` does not; it picks what a map of settings needs.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use compare::comparison::{Context, EngineOutcome, EngineUnderTest, Settings, Steps};
use compare::gates::Quantity;
use compare::Storage;
use models::{Cell, Engine, EngineError, Params, Recorded, Scenario, Simulation, State, Switch};

use super::cells::{Row, SettingsFigures, Status, CREEP_FALLS};

/// One scenario's context, made by the first cell that needs it; a failed
/// reference run is kept as its message, for every cell of the scenario.
type Shared = Arc<OnceLock<Result<Context, String>>>;

/// The comparison's contexts (the reference's run and what the checks
/// need of it) by scenario, made once for every engine of a scenario.
#[derive(Default)]
pub struct Contexts {
    by_scenario: Mutex<HashMap<String, Shared>>,
}

impl Contexts {
    /// The context of `scenario`, by its contents: every cell has a name
    /// of its own, which changes nothing that is measured.
    fn get(&self, scenario: &Scenario) -> Shared {
        let key = Scenario {
            name: String::new(),
            ..scenario.clone()
        }
        .to_toml();
        let mut map = self.by_scenario.lock().unwrap_or_else(|e| e.into_inner());
        map.entry(key).or_default().clone()
    }
}

/// How a settings map compares: the comparison's defaults but for the
/// refinement, which is over whole runs at dt/2 and dt/4 in closed loop too
/// (`compare --refinement halving`), the runs kept in memory so that their
/// creep can be read; `compare`'s default refines a closed loop over
/// restarted windows instead, so a closed-loop cell's model-error verdict
/// may differ from it.
/// A settings map measures each setting at the cell's own dt: a run that
/// diverges there is a diverged cell, not judged at a quarter of the step.
fn settings() -> Settings {
    Settings {
        refine: true,
        steps: Steps::Halving,
        storage: Storage::Memory,
        confirm: false,
        ..Settings::default()
    }
}

/// The one row of a settings map's cell: the engine `engine` (a name read
/// by `engines::under_test`, as its `flag` names it) on the cell's scenario.
pub fn run_cell(
    cell: &Cell,
    flag: &str,
    engine: &str,
    coordinates: Vec<serde_json::Value>,
    contexts: &Contexts,
) -> Row {
    let mut row = Row {
        cell: cell.index,
        engine: engine.to_string(),
        status: Status::Ok,
        detail: String::new(),
        coordinates,
        duration: 0.0,
        figures: None,
        errors: None,
        settings: None,
    };
    // Built for this cell, so that its CPU time is this cell's alone.
    let under_test = match crate::engines::under_test(flag, engine) {
        Ok(e) => e,
        Err(e) => {
            row.status = Status::Failed;
            row.detail = e.to_string();
            return row;
        }
    };
    row.engine = under_test.engine.name().to_string();
    let spent = Arc::new(Mutex::new(Vec::new()));
    let timed = EngineUnderTest {
        engine: Box::new(CpuTimed {
            inner: under_test.engine,
            spent: spent.clone(),
        }),
        accuracy: under_test.accuracy,
    };
    let context = contexts.get(&cell.scenario);
    let context = context
        .get_or_init(|| Context::new(&cell.scenario, Storage::Memory).map_err(|e| e.to_string()));
    let context = match context {
        Ok(c) => c,
        Err(e) => {
            row.status = Status::Failed;
            row.detail = format!("the reference: {e}");
            return row;
        }
    };
    match context.judge(&timed, &settings()) {
        Err(e) => {
            row.status = Status::Failed;
            row.detail = e.to_string();
        }
        Ok(outcome) => {
            let at_dt: f64 = spent
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .iter()
                .filter(|(dt, _)| *dt == cell.scenario.dt)
                .map(|(_, t)| t)
                .sum();
            match figures(&cell.scenario, &outcome, at_dt) {
                Ok(f) => {
                    row.duration = cell.scenario.duration;
                    row.settings = Some(f);
                }
                Err((status, detail)) => {
                    row.status = status;
                    row.detail = detail;
                }
            }
        }
    }
    row
}

/// The calling thread's CPU time (s).
fn thread_cpu() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid out-pointer; the call reads a clock and
    // changes nothing.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    if rc != 0 {
        return f64::NAN;
    }
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// An engine whose runs add up the CPU time of the thread that builds and
/// steps them, per dt: a run is built, stepped and read on one thread
/// (`models::run`).
struct CpuTimed {
    inner: Box<dyn Engine>,
    /// (dt, CPU s) of each run, added when the run is dropped.
    spent: Arc<Mutex<Vec<(f64, f64)>>>,
}

impl Engine for CpuTimed {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError> {
        let t0 = thread_cpu();
        let inner = self.inner.start(scenario)?;
        Ok(Box::new(CpuTimedRun {
            inner,
            dt: scenario.dt,
            cpu: thread_cpu() - t0,
            spent: self.spent.clone(),
        }))
    }

    fn model_params(&self, scenario: &Scenario) -> Params {
        self.inner.model_params(scenario)
    }
}

struct CpuTimedRun<'a> {
    inner: Box<dyn Simulation + 'a>,
    dt: f64,
    cpu: f64,
    spent: Arc<Mutex<Vec<(f64, f64)>>>,
}

impl CpuTimedRun<'_> {
    fn timed<T>(&mut self, f: impl FnOnce(&mut dyn Simulation) -> T) -> T {
        let t0 = thread_cpu();
        let out = f(self.inner.as_mut());
        self.cpu += thread_cpu() - t0;
        out
    }
}

impl Simulation for CpuTimedRun<'_> {
    fn advance(&mut self, steps: u64) -> Result<(), EngineError> {
        self.timed(|s| s.advance(steps))
    }
    fn state(&self) -> State {
        self.inner.state()
    }
    fn hinge_torque(&self) -> Option<f64> {
        self.inner.hinge_torque()
    }
    fn switches(&self) -> Vec<Switch> {
        self.inner.switches()
    }
    fn hinge_error(&self) -> f64 {
        self.inner.hinge_error()
    }
}

impl Drop for CpuTimedRun<'_> {
    fn drop(&mut self) {
        let mut spent = self.spent.lock().unwrap_or_else(|e| e.into_inner());
        spent.push((self.dt, self.cpu));
    }
}

/// RMS |lateral slip| (m/s) over a run.
fn creep(run: &dyn Recorded) -> f64 {
    let (sum, n) = run.samples().fold((0.0, 0usize), |(s, n), x| {
        (s + x.lateral_slip.powi(2), n + 1)
    });
    (sum / n.max(1) as f64).sqrt()
}

fn figures(
    scenario: &Scenario,
    outcome: &EngineOutcome,
    cpu_at_dt: f64,
) -> Result<SettingsFigures, (Status, String)> {
    if let Some(failure) = &outcome.failure {
        // `models::EngineError::Diverged` is the one source of this text.
        let status = if failure.contains(": diverged at t = ") {
            Status::Diverged
        } else {
            Status::Failed
        };
        return Err((status, failure.clone()));
    }
    let missing = |what: &str| {
        (
            Status::Failed,
            format!("no {what}: the engine states no convergence order"),
        )
    };
    let m = outcome.metrics.as_ref().ok_or_else(|| missing("metrics"))?;
    let r = outcome
        .refinement
        .as_ref()
        .ok_or_else(|| missing("refinement"))?;
    let (Some(at_dt), [half, quarter]) = (&outcome.trajectory, &outcome.finer[..]) else {
        return Err(missing("runs at dt/2 and dt/4"));
    };
    let creeps = [
        creep(at_dt),
        creep(&half.trajectory),
        creep(&quarter.trajectory),
    ];
    let check = outcome
        .gates
        .iter()
        .find(|g| g.quantity() == Quantity::ModelError);
    Ok(SettingsFigures {
        step_error: r.trajectory.step_error,
        model_error: r.trajectory.model_error,
        model_error_uncertainty: r.trajectory.uncertainty,
        refinement_ratio: r.trajectory.ratio,
        model_error_limit: check.map(|g| g.limit()).filter(|l| l.is_finite()),
        model_error_passed: check.and_then(|g| g.passed()),
        verdict: outcome.verdict(),
        creep: creeps,
        creep_falls: creeps[0] >= CREEP_FALLS * creeps[2],
        max_creep: m.lateral_slip.max,
        shadow: m.shadow.map(|s| s.max),
        cost: m.wall_time / scenario.duration,
        cpu_cost: cpu_at_dt / scenario.duration,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cells_of_one_scenario_share_its_context() {
        let sweep = models::Sweep::from_toml(
            r#"
            name = "shared"
            base = ["locked", "sine"]
            set = { duration = 0.5 }
            engines = ["rapier", "rapier[substeps=2]"]
            "#,
            "test",
        )
        .unwrap();
        let contexts = Contexts::default();
        for cell in &sweep.cells {
            let name = cell.engine.as_deref().unwrap();
            let row = run_cell(cell, "test", name, Vec::new(), &contexts);
            assert_eq!(row.status, Status::Ok, "{}", row.detail);
        }
        // Each cell's scenario has a name of its own; two scenarios, two
        // contexts.
        let map = contexts.by_scenario.lock().unwrap();
        assert_eq!(sweep.cells.len(), 4);
        assert_eq!(map.len(), 2);
    }
}
