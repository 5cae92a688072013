//! A hand-written page states no number for a limit that the code does
//! not hold. The code's limits are docs/limits.md, which is `landfish
//! limits`'s output (a test of the landfish crate fails when the two
//! differ); the hand-written pages are README.md, ARCHITECTURE.md and
//! docs/*.md, outside the tables `cargo xtask results` writes and outside
//! code blocks (a program's quoted output).
//!
//! **What is a stated limit.** A page is cut into sentences (a list item
//! or a table row starts a new one). In a sentence that names one of the
//! code's figures (agreement, position, lateral slip, hinge error, torque,
//! work–energy residual, model error), the numbers that follow "limit",
//! "bound", "target", "figure" or "accuracy" (with "of", "is", "are", "at",
//! "to", ":", "=", "<", "≤" or "(" between, and a list "X, Y and Z") are
//! limits stated for that figure: "MuJoCo's position limit is 0.4", "a slip
//! bound of 0.3". Each must be one the code states for that figure, on the
//! engines the sentence names (on any engine where it names none). A
//! policy constant counts only in a sentence that names it.
//!
//! A limit made on one run (the amplified 1e-3 × A, a gate's limit from the
//! run's own refinement) is quoted as the run's: "the run's limit", "its
//! limit on that run", "the check's limit" (the words a program's answer
//! uses for the limit its check made on the run), which this test leaves
//! alone, since the code states no number for it; so is a past limit, said
//! with "was" or "were", which the connectors above do not take.

use std::collections::BTreeMap;

use regex::Regex;

use crate::workspace;

/// The figure names of docs/limits.md's tables and the words by which the
/// pages name each.
const FIGURES: [(&str, &[&str]); 8] = [
    ("relative agreement", &["relative agreement"]),
    (
        "agreement (absolute)",
        &["agreement", "open-loop target", "open-loop bound"],
    ),
    ("position", &["position"]),
    ("lateral slip", &["slip"]),
    ("hinge error (rad)", &["hinge error", "hinge"]),
    ("torque", &["torque"]),
    ("work–energy residual", &["work–energy", "work-energy"]),
    ("model error", &["model error"]),
];

/// What docs/limits.md states: per engine and figure its limit, and the
/// policy's constants by name.
struct CodeLimits {
    by_engine: BTreeMap<String, BTreeMap<String, f64>>,
    constants: BTreeMap<String, f64>,
}

fn code_limits() -> CodeLimits {
    let page =
        std::fs::read_to_string(workspace::root().join("docs/limits.md")).expect("docs/limits.md");
    let mut by_engine: BTreeMap<String, BTreeMap<String, f64>> = BTreeMap::new();
    let mut constants = BTreeMap::new();
    let mut section = String::new();
    for line in page.lines() {
        if let Some(name) = line.strip_prefix("## ") {
            section = name.trim().to_string();
            continue;
        }
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // "| figure | limit | basis |" or "| `CONSTANT` | value | where |"
        if cells.len() < 4 {
            continue;
        }
        let Ok(value) = cells[2].parse::<f64>() else {
            continue;
        };
        if let Some(constant) = cells[1].strip_prefix('`') {
            let name = constant.split(['`', ' ']).next().unwrap_or(constant);
            constants.insert(name.to_lowercase(), value);
        } else {
            by_engine
                .entry(section.clone())
                .or_default()
                .insert(cells[1].to_string(), value);
        }
    }
    for engine in ["rapier", "rapier-impulse", "mujoco"] {
        let figures = by_engine.get(engine).map_or(0, BTreeMap::len);
        assert!(
            figures >= FIGURES.len(),
            "docs/limits.md states {figures} figures for {engine}, fewer than this test knows"
        );
    }
    assert!(!constants.is_empty(), "docs/limits.md lists no constant");
    CodeLimits {
        by_engine,
        constants,
    }
}

/// The engines a sentence names (lower case), `rapier` apart from
/// `rapier-impulse`.
fn engines_named(lower: &str) -> Vec<&'static str> {
    let mut named = Vec::new();
    if lower.contains("rapier-impulse") {
        named.push("rapier-impulse");
    }
    if lower.replace("rapier-impulse", "").contains("rapier") {
        named.push("rapier");
    }
    if lower.contains("mujoco") {
        named.push("mujoco");
    }
    if lower.contains("analytic") || lower.contains("rk4") {
        named.push("analytic");
    }
    named
}

/// The hand-written text of a page: without generated blocks and code
/// blocks, as sentences with their first line's number. A blank line, a
/// list item and a table row start a new sentence.
fn sentences(text: &str) -> Vec<(usize, String)> {
    let mut blocks = Vec::new();
    let mut current = String::new();
    let mut first = 0;
    let mut in_code = false;
    let mut in_generated = false;
    let item = Regex::new(r"^(?:[-*+]\s|\d+\.\s|\|)").unwrap();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if t.starts_with("<!-- results:") {
            in_generated = true;
        }
        if t.starts_with("<!-- end results:") {
            in_generated = false;
            continue;
        }
        if t.starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code || in_generated {
            continue;
        }
        if (t.is_empty() || item.is_match(t)) && !current.is_empty() {
            blocks.push((first, std::mem::take(&mut current)));
        }
        if t.is_empty() {
            continue;
        }
        if current.is_empty() {
            first = i + 1;
        }
        current.push_str(t);
        current.push(' ');
    }
    if !current.is_empty() {
        blocks.push((first, current));
    }
    let end = Regex::new(r"[.;]\s+(?:[A-Z(*`]|$)").unwrap();
    let mut out = Vec::new();
    for (line, block) in blocks {
        let mut start = 0;
        let mut cuts: Vec<usize> = end.find_iter(&block).map(|m| m.start() + 1).collect();
        cuts.push(block.len());
        for cut in cuts {
            out.push((line, block[start..cut].trim().to_string()));
            start = cut;
        }
    }
    out
}

/// Each stated limit of `text` that the code does not hold, as
/// "line N: `sentence`: NUMBER is no limit …".
fn unheld(text: &str, limits: &CodeLimits) -> Vec<String> {
    const NUMBER: &str = r"\d+(?:\.\d+)?(?:e[-−+]?\d+)?";
    let claim = Regex::new(&format!(
        r"(?i)\b(?:limits?|bounds?|targets?|figure|accuracy)\s*(?:(?:of|is now|is|are|at|to)\s+)?[:=<≤(]?\s*({NUMBER}(?:\s*(?:,|and|or)\s*{NUMBER})*)\b"
    ))
    .unwrap();
    let number = Regex::new(NUMBER).unwrap();
    let mut found = Vec::new();
    for (line, sentence) in sentences(text) {
        let lower = sentence.to_lowercase();
        if ["run's limit", "on that run", "check's limit"]
            .iter()
            .any(|p| lower.contains(p))
        {
            continue;
        }
        let figures: Vec<&str> = FIGURES
            .iter()
            .filter(|(_, words)| words.iter().any(|w| lower.contains(w)))
            .map(|(figure, _)| *figure)
            .collect();
        if figures.is_empty() {
            continue;
        }
        let named = engines_named(&lower);
        let engines: Vec<&String> = limits
            .by_engine
            .keys()
            .filter(|e| named.is_empty() || named.contains(&e.as_str()))
            .collect();
        let constants: Vec<f64> = limits
            .constants
            .iter()
            .filter(|(name, _)| lower.contains(name.as_str()))
            .map(|(_, v)| *v)
            .collect();
        for c in claim.captures_iter(&sentence) {
            for n in number.find_iter(&c[1]) {
                let value: f64 = n.as_str().replace('−', "-").parse().expect("a number");
                let same = |v: &f64| (v - value).abs() <= 1e-12 * v.abs().max(value.abs());
                let held = constants.iter().any(same)
                    || engines.iter().any(|e| {
                        figures
                            .iter()
                            .filter_map(|f| limits.by_engine[*e].get(*f))
                            .any(same)
                    });
                if !held {
                    found.push(format!(
                        "line {line}: `{sentence}`: {} is no limit the code states for {} on {}",
                        n.as_str(),
                        figures.join(" or "),
                        if named.is_empty() {
                            "any engine".to_string()
                        } else {
                            named.join(" or ")
                        }
                    ));
                }
            }
        }
    }
    found
}

#[test]
fn no_hand_written_page_states_a_limit_the_code_does_not_hold() {
    let limits = code_limits();
    let root = workspace::root();
    let mut pages = vec![root.join("README.md"), root.join("ARCHITECTURE.md")];
    let mut docs: Vec<_> = std::fs::read_dir(root.join("docs"))
        .expect("docs/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "md") && !p.ends_with("limits.md"))
        .collect();
    docs.sort();
    pages.extend(docs);
    let mut report = String::new();
    for page in &pages {
        let text = std::fs::read_to_string(page).expect("a page");
        for line in unheld(&text, &limits) {
            report.push_str(&format!("{}: {line}\n", page.display()));
        }
    }
    assert!(
        report.is_empty(),
        "pages state limits the code does not hold (quote docs/limits.md, or say the limit is the run's):\n{report}"
    );
}

/// The rule catches the drifts it is for, every number of a list, and a
/// limit held by another engine or figure than the sentence's; it leaves
/// measured values, the code's own limits and a run's limits alone.
#[test]
fn a_limit_the_code_does_not_hold_is_found_and_a_measured_value_is_not() {
    let limits = code_limits();
    let caught = [
        ("MuJoCo's position figure 0.76 stands.", 1),
        ("Its position limits 1.2 and 1.5 were raised.", 2),
        ("The slip bound of 1.05 holds.", 1),
        ("The open-loop target is 1e-4 for the agreement.", 1),
        // 0.5 is rapier's position limit, not MuJoCo's.
        ("MuJoCo's position limit is 0.5.", 1),
        // 3 is a policy constant and a work–energy limit, not a torque limit.
        ("The torque limit = 3 on rapier.", 1),
        (
            "- The run's limit 0.367 holds.\n- The agreement bound 2e-3 holds.",
            1,
        ),
    ];
    for (text, n) in caught {
        let found = unheld(text, &limits);
        assert_eq!(found.len(), n, "{text}: {found:#?}");
    }
    let left = [
        "MuJoCo's position limit is 0.4.",
        "Rapier's slip, measured 0.500, against the limit 0.55.",
        "The median window's model error, 3.14e-3 against the run's limit of 9.3e-5.",
        "A limit of 5 minutes holds.",
        "Its position limit was 0.76 before the substeps.",
        "The outcomes' margin, OUTCOME_MARGIN, sets the position limit at 3.",
    ];
    for text in left {
        let found = unheld(text, &limits);
        assert!(found.is_empty(), "{text}: {found:#?}");
    }
}
