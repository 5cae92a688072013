//! Two-step switch times on the step grid, against the reference: any
//! valid scenario whose stages end at whole numbers of steps must run on
//! the DOP853 reference to its end. (Segment boundaries once came from
//! accumulated floating-point time, and ordinary times such as 0.35 s
//! stopped the solver with "step size underflow".)
//!
//! The input gives the step of each switch (two bytes each, on a grid of
//! dt = 1e-3 s, up to 4 s), the gains and the targets; the run lasts half a
//! second past the last switch, sampled at every 10 steps.

#![no_main]

use analytic::AdaptiveEngine;
use libfuzzer_sys::fuzz_target;
use models::{Control, Engine, Scenario, Stage, Until};

fuzz_target!(|data: &[u8]| {
    let Some(scenario) = scenario(data) else {
        return;
    };
    if scenario.validate().is_err() {
        return;
    }
    if let Err(e) = models::run(&AdaptiveEngine::default() as &dyn Engine, &scenario) {
        panic!("the reference failed on a valid scenario: {e}\n{}", scenario.to_toml());
    }
});

fn scenario(data: &[u8]) -> Option<Scenario> {
    let dt = 1e-3;
    let mut steps: Vec<u64> = data
        .chunks_exact(2)
        .take(4)
        .map(|c| u64::from(u16::from_le_bytes([c[0], c[1]])) % 4000 + 1)
        .collect();
    steps.sort_unstable();
    steps.dedup();
    if steps.is_empty() {
        return None;
    }
    let byte = |i: usize| f64::from(*data.get(8 + i).unwrap_or(&0));
    let mut stages: Vec<Stage> = steps
        .iter()
        .enumerate()
        .map(|(i, &n)| Stage {
            k: 1.0 + byte(2 * i) / 25.5,
            theta_d: byte(2 * i + 1) / 255.0 - 0.5,
            // The grid time as a user writes it: n·dt rounded to the
            // decimals of dt, not the accumulated sum.
            until: Some(Until::At((n as f64 * dt * 1000.0).round() / 1000.0)),
            deadline: None,
        })
        .collect();
    stages.push(Stage {
        k: 1.0,
        theta_d: 0.0,
        until: None,
        deadline: None,
    });
    let mut s = models::builtin("two-step-20s")?;
    s.name = "fuzz".to_string();
    s.control = Control::TwoStep { stages };
    s.duration = (*steps.last()? as f64 + 500.0) * dt;
    s.duration = (s.duration * 1000.0).round() / 1000.0;
    s.sample = 10.0 * dt;
    Some(s)
}
