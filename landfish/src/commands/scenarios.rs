//! `landfish scenarios`: the built-ins, one line each.

use crate::error::CliError;

pub fn list() -> Result<(), CliError> {
    for name in models::builtin_names() {
        let s = models::builtin(name).expect("listed built-ins exist");
        println!(
            "{name:<12} {:<9} {:>5} s  dt = {}  {}",
            s.control.kind(),
            s.duration,
            s.dt,
            describe(&s)
        );
    }
    Ok(())
}

fn describe(s: &models::Scenario) -> String {
    let i = &s.initial;
    format!(
        "theta0 = {}, phi0 = {}, alpha0 = {}, J_LT0 = {}, J_RW0 = {}",
        i.theta, i.phi, i.alpha, i.j_lt, i.j_rw
    )
}
