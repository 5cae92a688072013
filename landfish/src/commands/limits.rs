//! `landfish limits`: every figure each engine states of its own accuracy
//! and every constant of the one policy that turns them into limits, as a
//! Markdown page. `docs/limits.md` is this command's output, committed; a
//! test holds the two equal, so that a page quoting a limit can point there
//! instead of copying it.

use std::fmt::Write;

use compare::gates::{
    EXTRAPOLATION_MARGIN, EXTRAPOLATION_RESOLUTION, OUTCOME_MARGIN, WINDOW_RESOLUTION,
};
use models::{Accuracy, Measured};

use crate::engines::{Role, ENGINES};
use crate::error::CliError;

pub fn print() -> Result<(), CliError> {
    crate::output::to_stdout(page().as_bytes())
}

/// The page: one table per engine, then the policy's constants.
pub fn page() -> String {
    let mut out = String::from(
        "# Limits and stated accuracies\n\n\
         Written by `landfish limits > docs/limits.md` from the code; a test \
         fails when this page and the code differ. How the figures become \
         checks: [verdicts.md](verdicts.md).\n",
    );
    for entry in ENGINES {
        let Role::Compared(accuracy) = entry.role else {
            continue;
        };
        let _ = write!(out, "\n## {}\n\n", entry.name);
        out.push_str("| figure | limit | basis |\n|---|---|---|\n");
        for (figure, measured) in figures(&accuracy) {
            let _ = writeln!(
                out,
                "| {figure} | {} | {} |",
                number(measured.limit),
                measured.basis.replace('|', "\\|")
            );
        }
        let _ = writeln!(
            out,
            "\nStated at dt = {}; order of convergence: {}; reports the reduced model's own torque: {}.",
            accuracy
                .stated_dt
                .map_or("any step".to_string(), |dt| dt.to_string()),
            accuracy
                .convergence
                .map_or("none (at rounding level)".to_string(), |c| c.order.to_string()),
            if accuracy.own_torque { "yes" } else { "no" }
        );
    }
    out.push_str("\n## The policy's constants\n\n| constant | value | where |\n|---|---|---|\n");
    let settle = models::Settle::DEFAULT;
    let constants: [(&str, String, &str); 10] = [
        (
            "EXTRAPOLATION_MARGIN",
            number(EXTRAPOLATION_MARGIN),
            "compare/src/gates.rs",
        ),
        (
            "EXTRAPOLATION_RESOLUTION",
            number(EXTRAPOLATION_RESOLUTION),
            "compare/src/gates.rs",
        ),
        (
            "WINDOW_RESOLUTION",
            number(WINDOW_RESOLUTION),
            "compare/src/gates.rs",
        ),
        (
            "OUTCOME_MARGIN",
            number(OUTCOME_MARGIN),
            "compare/src/gates.rs",
        ),
        (
            "STEADY_RATIO",
            number(compare::extrapolation::STEADY_RATIO),
            "compare/src/extrapolation.rs",
        ),
        (
            "DEFAULT_WINDOW (s)",
            number(compare::shadow::DEFAULT_WINDOW),
            "compare/src/shadow.rs",
        ),
        (
            "SERVO_SETTLING (s)",
            number(compare::torque::SERVO_SETTLING),
            "compare/src/torque.rs",
        ),
        (
            "Settle::DEFAULT band (rad)",
            number(settle.band),
            "models/src/settle.rs",
        ),
        (
            "Settle::DEFAULT rate (rad/s)",
            number(settle.rate),
            "models/src/settle.rs",
        ),
        (
            "Settle::DEFAULT hold (s)",
            number(settle.hold),
            "models/src/settle.rs",
        ),
    ];
    for (name, value, at) in constants {
        let _ = writeln!(out, "| `{name}` | {value} | `{at}` |");
    }
    out
}

/// An accuracy's figures in table order, those it states.
fn figures(a: &Accuracy) -> Vec<(&'static str, Measured)> {
    [
        ("agreement (absolute)", Some(a.agreement)),
        ("relative agreement", a.agreement_relative),
        ("position", a.position),
        ("lateral slip", a.slip_relative),
        ("hinge error (rad)", a.hinge_error),
        ("torque", a.torque),
        ("work–energy residual", a.work_energy),
        ("model error", a.convergence.map(|c| c.model_error)),
    ]
    .into_iter()
    .filter_map(|(name, m)| m.map(|m| (name, m)))
    .collect()
}

/// A number as the docs write it: 1e-12, 1.2e-5 below a thousandth.
fn number(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}
