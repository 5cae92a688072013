//! How much the analytic closed loop amplifies a small change of θ0: runs the
//! adaptive reference from θ0 and from θ0 + δ and prints, at a few times,
//! the largest |ΔJ_LT|, |ΔJ_RW|, |Δθ| so far divided by δ.
//!
//! ```text
//! cargo run --release -p rapier_model --example sensitivity [scenario...] [--delta D]
//! ```

use analytic::AdaptiveEngine;
use models::{run, Scenario};

fn main() {
    let mut names: Vec<String> = Vec::new();
    let mut delta = 1e-6;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--delta" => delta = args.next().expect("--delta D").parse().expect("a number"),
            _ => names.push(arg),
        }
    }
    if names.is_empty() {
        names = models::builtin_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    for name in &names {
        let scenario = Scenario::resolve(name).expect("a scenario");
        let mut shifted = scenario.clone();
        shifted.initial.theta += delta;
        let a = run(&AdaptiveEngine::default(), &scenario).expect("runs");
        let b = run(&AdaptiveEngine::default(), &shifted).expect("runs");
        let mut m = [0.0f64; 3];
        let mut next_report = 5.0;
        for (sa, sb) in a.samples.iter().zip(&b.samples) {
            m[0] = m[0].max((sa.momenta.j_lt - sb.momenta.j_lt).abs());
            m[1] = m[1].max((sa.momenta.j_rw - sb.momenta.j_rw).abs());
            m[2] = m[2].max((sa.state.theta - sb.state.theta).abs());
            if sa.state.t >= next_report - 1e-9 {
                println!(
                    "{name:<12} t={:>5.1}  gain J_LT {:>9.3e}  J_RW {:>9.3e}  theta {:>9.3e}   |J_LT| {:>8.3} |J_RW| {:>8.3} alpha {:>8.3}",
                    sa.state.t,
                    m[0] / delta,
                    m[1] / delta,
                    m[2] / delta,
                    sa.momenta.j_lt,
                    sa.momenta.j_rw,
                    sa.state.alpha
                );
                next_report += 5.0;
            }
        }
    }
}
