//! A calibration study's tables: `landfish calibrate`'s own
//! `calibration.md`, as the study wrote it, beside its provenance from
//! `calibration.json`.

use std::path::Path;

use anyhow::{Context, Result};

use super::provenance;
use super::Input;

pub fn table(dir: &Path, input: &Input) -> Result<String> {
    let json = provenance::read_json(&dir.join("calibration.json"))?;
    let md_path = dir.join("calibration.md");
    let md = std::fs::read_to_string(&md_path)
        .with_context(|| format!("cannot read {}", md_path.display()))?;
    Ok(format!(
        "{}```text\n{}\n```\n",
        provenance::line(input, &json["provenance"])?,
        md.trim_end()
    ))
}
