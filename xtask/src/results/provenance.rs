//! The line beside each generated table saying which run it is: the
//! command, and the provenance record every landfish JSON output carries.

use std::path::Path;

use anyhow::{Context, Result};
use serde_json::Value;

use super::Input;

/// A stored JSON output, read.
pub fn read_json(file: &Path) -> Result<Value> {
    let text =
        std::fs::read_to_string(file).with_context(|| format!("cannot read {}", file.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not JSON", file.display()))
}

/// "Run: `COMMAND` at commit abcdef1 (…), TIME, on CPU with N threads."
/// for the provenance record `p` of a run of `input`.
pub fn line(input: &Input, p: &Value) -> Result<String> {
    let field = |name: &str| {
        p[name]
            .as_str()
            .with_context(|| format!("the provenance has no `{name}`"))
    };
    let commit = field("git_commit")?;
    let short = commit.get(..7).unwrap_or(commit);
    let tree = match field("git_dirty")? {
        "false" => "",
        "true" => ", with uncommitted changes",
        _ => ", work tree unknown",
    };
    let threads = p["threads"]
        .as_u64()
        .context("the provenance has no `threads`")?;
    Ok(format!(
        "Run: `{}` at commit {short}{tree}, {}, on {} with {threads} threads.\n\n",
        input.command,
        field("time")?,
        field("cpu")?,
    ))
}
