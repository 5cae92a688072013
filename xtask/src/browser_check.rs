//! `cargo xtask test-browser`: the report as a reader sees it, in a real
//! browser. Writes a report with the `landfish` binary, opens it in
//! Debian's `chromium` headless at 1280 px (installed with apt-get where
//! missing, with a font; no browser download) inside a check page that
//! measures the rendered page (xtask/browser/check.html, same-origin
//! through `--allow-file-access-from-files`), and requires: every section
//! heading there, every inline SVG rendered with a size, one animation per
//! built-in scenario with its SMIL elements, and nothing wider than the
//! window. A screenshot of the top of the report is kept as
//! target/browser-check/report.png.

use std::fs;
use std::path::Path;
use std::process::Command;

use anyhow::{bail, Context, Result};

const WIDTH: u32 = 1280;
/// Headings every report has besides one per built-in scenario.
const HEADINGS: [&str; 6] = [
    "Summary",
    "Gates",
    "The paper's claims",
    "Convergence and speed–accuracy",
    "Gaits",
    "Two-step design",
];
const SCENARIOS: [&str; 7] = [
    "locked",
    "sine",
    "heading-k5",
    "heading-k10",
    "two-step",
    "two-step-20s",
    "locked-c1-negative",
];

pub fn run(root: &Path) -> Result<()> {
    let chromium = ensure_chromium()?;
    crate::cargo(root, &["build", "--release", "--bin", "landfish"], &[])?;
    let dir = root.join("target/browser-check");
    if dir.exists() {
        fs::remove_dir_all(&dir).with_context(|| format!("cannot clear {}", dir.display()))?;
    }
    fs::create_dir_all(&dir)?;
    let report = dir.join("report");
    let status = Command::new(root.join("target/release/landfish"))
        .arg("report")
        .arg("--out")
        .arg(&report)
        .status()
        .context("cannot start landfish")?;
    if !status.success() {
        bail!("landfish report failed ({status})");
    }
    let check = dir.join("check.html");
    fs::copy(root.join("xtask/browser/check.html"), &check)?;
    let dom = Command::new(&chromium)
        .args(flags())
        .arg(format!("--window-size={WIDTH},900"))
        .arg("--virtual-time-budget=20000")
        .arg("--dump-dom")
        .arg(format!("file://{}", check.display()))
        .output()
        .context("cannot start chromium")?;
    if !dom.status.success() {
        bail!(
            "chromium --dump-dom failed ({}): {}",
            dom.status,
            String::from_utf8_lossy(&dom.stderr)
                .lines()
                .last()
                .unwrap_or("")
        );
    }
    let dom = String::from_utf8_lossy(&dom.stdout);
    let result = dom
        .split("<pre id=\"result\">")
        .nth(1)
        .and_then(|r| r.split("</pre>").next())
        .context("the check page wrote no result")?
        .replace("&amp;", "&")
        .replace("&lt;", "<")
        .replace("&gt;", ">");
    let measured: serde_json::Value = serde_json::from_str(&result)
        .with_context(|| format!("the check page's result is not JSON: {result}"))?;
    eprintln!("xtask: test-browser: {measured}");
    let mut failures = Vec::new();
    let number = |key: &str| measured[key].as_f64().unwrap_or(f64::NAN);
    if number("scrollWidth") > number("clientWidth") {
        failures.push(format!(
            "the page is {} px wide in a {} px window (widest: {})",
            measured["scrollWidth"], measured["clientWidth"], measured["wide"]
        ));
    }
    let headings: Vec<&str> = measured["headings"]
        .as_array()
        .map(|a| a.iter().filter_map(|h| h.as_str()).collect())
        .unwrap_or_default();
    for h in HEADINGS.iter().chain(&SCENARIOS) {
        if !headings.contains(h) {
            failures.push(format!("no section heading `{h}`"));
        }
    }
    if number("svgs") < (6 * SCENARIOS.len()) as f64 || number("emptySvgs") != 0.0 {
        failures.push(format!(
            "{} inline SVGs, {} of them rendered without a size",
            measured["svgs"], measured["emptySvgs"]
        ));
    }
    if number("brokenImages") != 0.0 {
        failures.push(format!("{} images did not load", measured["brokenImages"]));
    }
    if number("animations") != SCENARIOS.len() as f64 || number("animatedWithoutSmil") != 0.0 {
        failures.push(format!(
            "{} animations for {} scenarios, {} without SMIL elements",
            measured["animations"],
            SCENARIOS.len(),
            measured["animatedWithoutSmil"]
        ));
    }
    let screenshot = dir.join("report.png");
    let shot = Command::new(&chromium)
        .args(flags())
        .arg(format!("--window-size={WIDTH},2400"))
        .arg(format!("--screenshot={}", screenshot.display()))
        .arg(format!("file://{}", report.join("index.html").display()))
        .output()
        .context("cannot start chromium")?;
    if !shot.status.success() || !screenshot.is_file() {
        failures.push(format!("no screenshot ({})", shot.status));
    }
    if !failures.is_empty() {
        bail!("{}", failures.join("; "));
    }
    eprintln!(
        "xtask: test-browser: the report renders at {WIDTH} px; screenshot {}",
        screenshot.display()
    );
    Ok(())
}

/// Headless, without the sandbox (root in a container has no user
/// namespaces for it), the GPU or a first-run profile.
fn flags() -> [&'static str; 7] {
    [
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        "--no-first-run",
        "--allow-file-access-from-files",
        "--user-data-dir=/tmp/landfish-browser-check",
    ]
}

fn ensure_chromium() -> Result<std::path::PathBuf> {
    let find = || {
        ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
            .iter()
            .map(std::path::PathBuf::from)
            .find(|p| p.is_file())
    };
    if let Some(path) = find() {
        return Ok(path);
    }
    eprintln!("xtask: test-browser: installing Debian's chromium");
    crate::apt::install(&["chromium", "fonts-dejavu-core"])?;
    find().context("chromium installed but not found in /usr/bin")
}
