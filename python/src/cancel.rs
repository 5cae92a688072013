//! An engine a Python user's Ctrl-C can stop from another thread.
//!
//! A comparison runs its engines on rayon's threads, where Python delivers
//! no signal; the calling thread watches for Ctrl-C and raises the flag, and
//! each wrapped engine's run stops at its next sample. The reference's runs
//! are not wrapped: they are a small part of a comparison's time.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use models::{Engine, EngineError, Params, Scenario, Simulation, State, Switch};

/// `inner`, stopped with an error once `flag` is set.
pub struct Cancellable {
    inner: Box<dyn Engine>,
    flag: Arc<AtomicBool>,
}

impl Cancellable {
    pub fn new(inner: Box<dyn Engine>, flag: Arc<AtomicBool>) -> Cancellable {
        Cancellable { inner, flag }
    }
}

impl Engine for Cancellable {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn start(&self, scenario: &Scenario) -> Result<Box<dyn Simulation + '_>, EngineError> {
        Ok(Box::new(CancellableRun {
            engine: self.inner.name().to_string(),
            inner: self.inner.start(scenario)?,
            flag: Arc::clone(&self.flag),
        }))
    }

    fn model_params(&self, scenario: &Scenario) -> Params {
        self.inner.model_params(scenario)
    }
}

struct CancellableRun<'a> {
    engine: String,
    inner: Box<dyn Simulation + 'a>,
    flag: Arc<AtomicBool>,
}

impl Simulation for CancellableRun<'_> {
    fn advance(&mut self, steps: u64) -> Result<(), EngineError> {
        if self.flag.load(Ordering::Relaxed) {
            return Err(EngineError::Failed {
                engine: self.engine.clone(),
                reason: "interrupted".to_string(),
            });
        }
        self.inner.advance(steps)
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
