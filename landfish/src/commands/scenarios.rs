//! `landfish scenarios`: the built-ins, one line each.

use crate::error::CliError;

pub fn list() -> Result<(), CliError> {
    let mut out = String::new();
    for name in models::builtin_names() {
        let s = models::builtin(name).expect("listed built-ins exist");
        out.push_str(&format!(
            "{name:<12} {:<9} {:>5} s  dt = {}  {}\n",
            s.control.kind(),
            s.duration,
            s.dt,
            describe(&s)
        ));
    }
    crate::output::to_stdout(out.as_bytes())
}

fn describe(s: &models::Scenario) -> String {
    let i = &s.initial;
    format!(
        "theta0 = {}, phi0 = {}, alpha0 = {}, J_LT0 = {}, J_RW0 = {}",
        i.theta, i.phi, i.alpha, i.j_lt, i.j_rw
    )
}
