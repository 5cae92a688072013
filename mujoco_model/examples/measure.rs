//! Prints, for each scenario named on the command line (default: every
//! built-in), the MuJoCo engine's agreement with the analytic reference
//! (DOP853, rtol = atol = 1e-12) at the scenario's dt and at dt/2, dt/4,
//! with the lateral slip, hinge tracking error and step cost: the numbers
//! the tests' bounds and the README come from.
//!
//! `cargo run --release -p mujoco_model --example measure [-- locked sine ...]`

use std::time::Instant;

use analytic::AdaptiveEngine;
use models::{run, Scenario, Trajectory};
use mujoco_model::MujocoEngine;

fn main() {
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    if names.is_empty() {
        names = models::builtin_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    let refine: usize = std::env::var("REFINE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    println!("scenario dt max|dJ_LT| max|dJ_RW| max|dtheta| max|slip| max|hinge_err| us/step");
    for name in &names {
        let base = Scenario::resolve(name).expect("scenario");
        for k in 0..refine {
            let mut s = base.clone();
            s.dt = base.dt / f64::from(1 << k);
            let reference = run(&AdaptiveEngine::default(), &s).expect("reference");
            let start = Instant::now();
            let mj = run(&MujocoEngine::default(), &s).expect("mujoco");
            let us = start.elapsed().as_secs_f64() * 1e6 / s.steps() as f64;
            let d = compare(&mj, &reference);
            if std::env::var_os("TRACE").is_some() {
                for (x, y) in mj.samples.iter().zip(&reference.samples).step_by(50) {
                    println!(
                        "  t={:.2} slip={:.2e} dJ_LT={:.2e} dJ_RW={:.2e} dth={:.2e} herr={:.2e}",
                        x.state.t,
                        x.lateral_slip,
                        x.momenta.j_lt - y.momenta.j_lt,
                        x.momenta.j_rw - y.momenta.j_rw,
                        x.state.theta - y.state.theta,
                        x.hinge_error
                    );
                }
            }
            println!(
                "{name} {:e} {:.2e} {:.2e} {:.2e} {:.2e} {:.2e} {us:.2}",
                s.dt, d[0], d[1], d[2], d[3], d[4]
            );
        }
    }
}

fn compare(a: &Trajectory, r: &Trajectory) -> [f64; 5] {
    let mut m = [0.0f64; 5];
    for (x, y) in a.samples.iter().zip(&r.samples) {
        m[0] = m[0].max((x.momenta.j_lt - y.momenta.j_lt).abs());
        m[1] = m[1].max((x.momenta.j_rw - y.momenta.j_rw).abs());
        m[2] = m[2].max((x.state.theta - y.state.theta).abs());
        m[3] = m[3].max(x.lateral_slip.abs());
        m[4] = m[4].max(x.hinge_error.abs());
    }
    m
}
