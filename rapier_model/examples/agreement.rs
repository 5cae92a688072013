//! Prints, for each built-in scenario and each rapier variant, the largest
//! deviations from the adaptive analytic reference over the whole run, the
//! largest lateral slip and hinge tracking error, the kinetic-energy drift
//! and the cost per step:
//!
//! ```text
//! cargo run --release -p rapier_model --example agreement [scenario...] [--dt DT]
//!     [--substeps N] [--pgs N] [--naive] [--chain] [--repeat N]
//! ```

use std::time::Instant;

use analytic::AdaptiveEngine;
use models::{run, Engine, Scenario};
use rapier_model::{MultibodyFixes, MultibodyRoot, RapierEngine, RapierImpulseEngine};

fn main() {
    let mut names: Vec<String> = Vec::new();
    let mut dt: Option<f64> = None;
    let mut naive = false;
    let mut chain = false;
    let mut repeat = 1;
    let mut pgs: Option<usize> = None;
    let mut substeps: Option<usize> = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--dt" => dt = Some(args.next().expect("--dt DT").parse().expect("a number")),
            "--pgs" => pgs = Some(args.next().expect("--pgs N").parse().expect("a count")),
            "--substeps" => {
                substeps = Some(args.next().expect("--substeps N").parse().expect("a count"))
            }
            "--naive" => naive = true,
            "--chain" => chain = true,
            "--repeat" => repeat = args.next().expect("--repeat N").parse().expect("a count"),
            _ => names.push(arg),
        }
    }
    if names.is_empty() {
        names = models::builtin_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    let mut multibody = RapierEngine::default();
    let mut impulse = RapierImpulseEngine::default();
    if naive {
        multibody.fixes = MultibodyFixes {
            seed_root_angle: false,
            zero_joint_damping: false,
        };
    }
    if chain {
        multibody.root = MultibodyRoot::GroundChain;
    }
    for settings in [&mut multibody.settings, &mut impulse.settings] {
        if let Some(p) = pgs {
            settings.pgs_iterations = p;
        }
        if let Some(s) = substeps {
            settings.substeps = s;
        }
    }
    println!(
        "{:<12} {:<15} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8}",
        "scenario", "engine", "dJ_LT", "dJ_RW", "dtheta", "slip", "hinge", "dKE", "us/step"
    );
    for name in &names {
        let mut scenario = Scenario::resolve(name).expect("a scenario");
        if let Some(dt) = dt {
            scenario.dt = dt;
        }
        let reference = run(&AdaptiveEngine::default(), &scenario).expect("reference runs");
        let engines: [&dyn Engine; 2] = [&multibody, &impulse];
        for engine in engines {
            // The fastest of `repeat` runs: the machine is shared, and the
            // minimum is the least disturbed measurement of the step cost.
            let mut elapsed = f64::INFINITY;
            let mut result = run(engine, &scenario);
            for i in 0..repeat {
                let start = Instant::now();
                let again = run(engine, &scenario);
                elapsed = elapsed.min(start.elapsed().as_secs_f64());
                if i == 0 {
                    result = again;
                }
            }
            let traj = match result {
                Ok(traj) => traj,
                Err(e) => {
                    println!("{name:<12} {:<15} failed: {e}", engine.name());
                    continue;
                }
            };
            let mut m = [0.0f64; 6];
            let ke0 = traj.samples[0].kinetic_energy;
            for (s, r) in traj.samples.iter().zip(&reference.samples) {
                m[0] = m[0].max((s.momenta.j_lt - r.momenta.j_lt).abs());
                m[1] = m[1].max((s.momenta.j_rw - r.momenta.j_rw).abs());
                m[2] = m[2].max((s.state.theta - r.state.theta).abs());
                m[3] = m[3].max(s.lateral_slip.abs());
                m[4] = m[4].max(s.hinge_error.abs());
                m[5] = m[5].max((s.kinetic_energy - ke0).abs());
            }
            let us = elapsed * 1e6 / scenario.steps() as f64;
            println!(
                "{name:<12} {:<15} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>8.2}",
                engine.name(),
                m[0], m[1], m[2], m[3], m[4], m[5], us
            );
        }
    }
}
