//! What a comparison says of one engine, derived from its checks: the
//! verdict and the one plain line that states it, the same in `compare`'s
//! output and the report's summary.

use serde::{Deserialize, Serialize};

use crate::comparison::EngineOutcome;
use crate::gates::{Family, GateResult};

/// One engine's verdict on one scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every binding check that could be made passed, and at least one was
    /// made: the engine's landfish is the paper's, as far as this run can
    /// tell.
    Agrees,
    /// A binding check failed: the engine's landfish is not the paper's (or
    /// not as accurate as it was held to be).
    Disagrees,
    /// No binding check could be made (no refinement, the extrapolations
    /// outside their asymptotic range, limits wider than what the reference
    /// sweeps): the run says nothing either way.
    Inconclusive,
    /// The run did not finish.
    RunFailed,
}

impl Verdict {
    /// The verdict of a run with these checks, or of a run that failed.
    pub fn of(gates: &[GateResult], failed: bool) -> Verdict {
        if failed {
            return Verdict::RunFailed;
        }
        let binding: Vec<&GateResult> = gates.iter().filter(|g| g.binding()).collect();
        if binding.iter().any(|g| g.exceeded()) {
            Verdict::Disagrees
        } else if binding.iter().any(|g| g.judged()) {
            Verdict::Agrees
        } else {
            Verdict::Inconclusive
        }
    }
}

impl EngineOutcome {
    /// What the run's checks say, derived from them. Defined here, beside
    /// [`Verdict::of`], so that `comparison` need not know verdicts.
    pub fn verdict(&self) -> Verdict {
        Verdict::of(&self.gates, self.failure.is_some())
    }
}

/// How many checks were judged and how many were not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Counts {
    pub judged: usize,
    pub passed: usize,
    pub not_judged: usize,
}

impl Counts {
    pub fn of<'a>(gates: impl IntoIterator<Item = &'a GateResult>) -> Counts {
        gates.into_iter().fold(Counts::default(), |c, g| Counts {
            judged: c.judged + usize::from(g.judged()),
            passed: c.passed + usize::from(g.passed() == Some(true)),
            not_judged: c.not_judged + usize::from(!g.judged()),
        })
    }

    /// "14 judged, 2 not judged".
    pub fn phrase(&self) -> String {
        format!("{} judged, {} not judged", self.judged, self.not_judged)
    }
}

/// The one line stating an engine's verdict on `scenario`, e.g. "rapier:
/// the paper's landfish on heading-k10 — 12 checks judged, closest: model
/// error at 0.43 of its limit; 2 not judged (not in the asymptotic range):
/// settling time, final heading", followed by its accuracy at this dt
/// where it exceeds what the engine states (not binding).
pub fn line(outcome: &EngineOutcome, scenario: &str) -> String {
    let name = &outcome.engine;
    if let Some(reason) = &outcome.failure {
        return format!("{name}: the run on {scenario} failed: {reason}");
    }
    let binding: Vec<&GateResult> = outcome.gates.iter().filter(|g| g.binding()).collect();
    let counts = Counts::of(binding.iter().copied());
    // Judged at a quarter of the step where the run at dt failed.
    let scenario = match &outcome.failed_at_dt {
        Some(f) => format!("{scenario} at dt/4 = {:.3e} s", f.judged_at),
        None => scenario.to_string(),
    };
    let head = match outcome.verdict() {
        Verdict::Agrees => format!("the paper's landfish on {scenario}"),
        Verdict::Disagrees => format!("NOT the paper's landfish on {scenario}"),
        Verdict::Inconclusive => {
            format!("inconclusive on {scenario}: no check that could fail was made")
        }
        Verdict::RunFailed => unreachable!("a failed run has a failure"),
    };
    let checks = if counts.judged == 1 {
        "check"
    } else {
        "checks"
    };
    let mut out = format!("{name}: {head} — {} {checks} judged", counts.judged);
    let failed: Vec<&&GateResult> = binding.iter().filter(|g| g.exceeded()).collect();
    if !failed.is_empty() {
        let list: Vec<String> = failed
            .iter()
            .map(|g| format!("{} at {:.2} of its limit", g.quantity().name(), g.ratio()))
            .collect();
        out.push_str(&format!(", failed: {}", list.join(", ")));
    } else if let Some(g) = decisive(&outcome.gates) {
        out.push_str(&format!(
            ", closest: {} at {:.2} of its limit",
            g.quantity().name(),
            g.ratio()
        ));
    }
    let not_judged: Vec<&&GateResult> = binding.iter().filter(|g| !g.judged()).collect();
    if !not_judged.is_empty() {
        // Grouped by reason, in table order.
        let mut groups: Vec<(&str, Vec<&str>)> = Vec::new();
        for g in &not_judged {
            let reason = short_reason(g.not_judged().unwrap_or(""));
            match groups.iter_mut().find(|(r, _)| *r == reason) {
                Some((_, names)) => names.push(g.quantity().name()),
                None => groups.push((reason, vec![g.quantity().name()])),
            }
        }
        let groups: Vec<String> = groups
            .iter()
            .map(|(reason, names)| format!("({reason}): {}", names.join(", ")))
            .collect();
        out.push_str(&format!(
            "; {} not judged {}",
            not_judged.len(),
            groups.join("; ")
        ));
    }
    let over: Vec<String> = outcome
        .gates
        .iter()
        .filter(|g| g.family() == Family::Accuracy && !g.binding() && g.exceeded())
        .map(|g| format!("{} at {:.2}", g.quantity().name(), g.ratio()))
        .collect();
    if let Some(f) = &outcome.failed_at_dt {
        out.push_str(&format!(
            "; its comparison at dt = {:.3e} s could not be made (its accuracy at that step, not held): {}",
            f.dt, f.failure
        ));
    }
    if !over.is_empty() {
        let at = if outcome.failed_at_dt.is_some() {
            "at dt/4"
        } else {
            "at this dt"
        };
        out.push_str(&format!(
            "; accuracy {at} beyond what it states (not held): {}",
            over.join(", ")
        ));
    }
    out
}

/// The binding check that decides the verdict: of those that failed, the
/// one furthest past its limit (a value that is not a number counts as
/// furthest); where none failed, the judged one nearest its limit.
pub fn decisive(gates: &[GateResult]) -> Option<&GateResult> {
    let largest = |keep: fn(&GateResult) -> bool| {
        gates
            .iter()
            .filter(|g| g.binding() && keep(g))
            .max_by(|a, b| a.ratio().total_cmp(&b.ratio()))
    };
    largest(GateResult::exceeded).or_else(|| largest(|g| g.judged() && g.ratio().is_finite()))
}

/// A not-judged reason's first clause, for grouping.
fn short_reason(reason: &str) -> &str {
    reason
        .split([':', '(', ';'])
        .next()
        .unwrap_or(reason)
        .trim()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reason_is_grouped_by_its_first_clause() {
        assert_eq!(
            short_reason("not in the asymptotic range: the differences fall by 1.2"),
            "not in the asymptotic range"
        );
        assert_eq!(
            short_reason("no runs at dt/2 and dt/4 (a trajectory made elsewhere)"),
            "no runs at dt/2 and dt/4"
        );
    }
}
