//! A hand-written page states no number for a limit that the code does
//! not hold. The code's limits are docs/limits.md, which is `landfish
//! limits`'s output (a test of the landfish crate fails when the two
//! differ); the hand-written pages are README.md and docs/*.md, outside
//! the tables `cargo xtask results` writes and outside code blocks (a
//! program's quoted output).
//!
//! **What is a stated limit.** In a sentence that names one of the code's
//! figures (agreement, position, lateral slip, hinge error, torque,
//! work–energy residual, model error), a number that follows "limit",
//! "bound", "figure" or "accuracy" (with "of", "is", "at", ":" or "≤"
//! between) is a limit stated for that figure: "MuJoCo's position limit is
//! 0.4", "a slip bound of 0.3". It must be one the code states for that figure on some
//! engine, or one of the policy's constants. A limit made on one run (the
//! amplified 1e-3 × A, a gate's limit from the run's own refinement) is
//! quoted as the run's: "the run's limit", "its limit on that run", "the
//! check's limit" (the words a program's answer uses for the limit its
//! check made on the run), which this test leaves alone, since the code
//! states no number for it.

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

/// Every limit docs/limits.md states, per figure (over every engine), and
/// the policy's constants under "constant".
fn code_limits() -> BTreeMap<String, Vec<f64>> {
    let page =
        std::fs::read_to_string(workspace::root().join("docs/limits.md")).expect("docs/limits.md");
    let mut limits: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for line in page.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // "| figure | limit | basis |" or "| constant | value | where |"
        if cells.len() < 4 {
            continue;
        }
        let Ok(value) = cells[2].parse::<f64>() else {
            continue;
        };
        let key = if cells[1].starts_with('`') {
            "constant".to_string()
        } else {
            cells[1].to_string()
        };
        limits.entry(key).or_default().push(value);
    }
    assert!(
        limits.len() >= FIGURES.len(),
        "docs/limits.md lists fewer figures than this test knows: {:?}",
        limits.keys()
    );
    limits
}

/// The hand-written text of a page: without generated blocks and code
/// blocks, as paragraphs with their first line's number.
fn paragraphs(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut current = String::new();
    let mut first = 0;
    let mut in_code = false;
    let mut in_generated = false;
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
        if t.is_empty() {
            if !current.is_empty() {
                out.push((first, std::mem::take(&mut current)));
            }
            continue;
        }
        if current.is_empty() {
            first = i + 1;
        }
        current.push_str(t);
        current.push(' ');
    }
    if !current.is_empty() {
        out.push((first, current));
    }
    out
}

/// Each stated limit of `text` that the code does not hold, as
/// "line N: `sentence`: NUMBER is no limit of FIGURE".
fn unheld(text: &str, limits: &BTreeMap<String, Vec<f64>>) -> Vec<String> {
    let claim = Regex::new(
        r"(?i)\b(?:limits?|bound|figure|accuracy)\s+(?:(?:of|is|at|is now|to)\s+|:\s*|≤\s*)?(\d+(?:\.\d+)?(?:e[-−+]?\d+)?)\b",
    )
    .unwrap();
    let sentence_end = Regex::new(r"[.;]\s+(?:[A-Z(*`]|$)").unwrap();
    let mut found = Vec::new();
    for (line, paragraph) in paragraphs(text) {
        let mut start = 0;
        let mut ends: Vec<usize> = sentence_end
            .find_iter(&paragraph)
            .map(|m| m.start() + 1)
            .collect();
        ends.push(paragraph.len());
        for end in ends {
            let sentence = &paragraph[start..end];
            start = end;
            let lower = sentence.to_lowercase();
            if ["run's limit", "on that run", "check's limit"]
                .iter()
                .any(|p| lower.contains(p))
            {
                continue;
            }
            let named: Vec<&str> = FIGURES
                .iter()
                .filter(|(_, words)| words.iter().any(|w| lower.contains(w)))
                .map(|(figure, _)| *figure)
                .collect();
            if named.is_empty() {
                continue;
            }
            for c in claim.captures_iter(sentence) {
                let number: f64 = c[1].replace('−', "-").parse().expect("a number");
                let held = |values: Option<&Vec<f64>>| {
                    values
                        .into_iter()
                        .flatten()
                        .any(|v| (v - number).abs() <= 1e-12 * v.abs().max(number.abs()))
                };
                if held(limits.get("constant")) || named.iter().any(|f| held(limits.get(*f))) {
                    continue;
                }
                found.push(format!(
                    "line {line}: `{}`: {} is no limit the code states for {}",
                    sentence.trim(),
                    &c[1],
                    named.join(" or ")
                ));
            }
        }
    }
    found
}

#[test]
fn no_hand_written_page_states_a_limit_the_code_does_not_hold() {
    let limits = code_limits();
    let root = workspace::root();
    let mut pages = vec![root.join("README.md")];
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

/// The rule catches the drifts it is for, and leaves measured values and a
/// run's own limits alone.
#[test]
fn a_limit_the_code_does_not_hold_is_found_and_a_measured_value_is_not() {
    let limits = code_limits();
    let caught = [
        "MuJoCo's position figure 0.76 stands.",
        "Its position limits 1.2 and 1.5 were raised.",
        "The slip bound of 1.05 holds.",
        "The open-loop target is met: agreement limit 1e-4.",
    ];
    for text in caught {
        assert_eq!(unheld(text, &limits).len(), 1, "not caught: {text}");
    }
    let left = [
        "MuJoCo's position limit is 0.4.",
        "Rapier's slip, measured 0.500, against the limit 0.55.",
        "The agreement limit 1e-3 × A of that scenario.",
        "The median window's model error, 3.14e-3 against the run's limit of 9.3e-5.",
        "A limit of 5 minutes holds.",
    ];
    for text in left {
        assert!(unheld(text, &limits).is_empty(), "flagged: {text}");
    }
}
