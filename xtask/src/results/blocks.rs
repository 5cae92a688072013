//! A page with generated blocks: each starts on a line beginning
//! `<!-- results:NAME` and ends on the line `<!-- end results:NAME -->`;
//! everything else is hand-written text, kept byte for byte.

use anyhow::{bail, Result};

const OPEN: &str = "<!-- results:";
const CLOSE: &str = "<!-- end results:";

/// The page cut into hand-written text and named generated blocks.
pub struct Page {
    parts: Vec<Part>,
}

enum Part {
    Text(String),
    Block { name: String, text: String },
}

impl Page {
    pub fn parse(text: &str) -> Result<Page> {
        let mut parts = Vec::new();
        let mut rest = text;
        let mut line = 1;
        while let Some(at) = find_line_start(rest, OPEN) {
            let (before, from) = rest.split_at(at);
            line += before.matches('\n').count();
            parts.push(Part::Text(before.to_string()));
            // The name runs to the first space or to the comment's end.
            let after = &from[OPEN.len()..];
            let word = after.split(char::is_whitespace).next().unwrap_or("");
            let name = word.split("-->").next().unwrap_or("").to_string();
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-') {
                bail!("line {line}: a results marker without a name of letters, digits and `-`");
            }
            no_stray_end(before, line - before.matches('\n').count())?;
            let close = format!("{CLOSE}{name} -->");
            let Some(end) = find_line_start(from, &close) else {
                bail!("line {line}: results:{name} is not closed by `{close}`");
            };
            let end = end + close.len();
            parts.push(Part::Block {
                name,
                text: from[..end].to_string(),
            });
            line += from[..end].matches('\n').count();
            rest = &from[end..];
        }
        no_stray_end(rest, line)?;
        parts.push(Part::Text(rest.to_string()));
        Ok(Page { parts })
    }

    /// Fails unless the page holds each of `names` once and no other block.
    pub fn only(&self, names: &[&str]) -> Result<()> {
        let found: Vec<&str> = self.blocks().collect();
        for name in names {
            let n = found.iter().filter(|f| *f == name).count();
            if n != 1 {
                bail!("the table results:{name} appears {n} times; it must appear once");
            }
        }
        if let Some(other) = found.iter().find(|f| !names.contains(f)) {
            bail!("results:{other} is no table `cargo xtask results` writes");
        }
        Ok(())
    }

    fn blocks(&self) -> impl Iterator<Item = &str> {
        self.parts.iter().filter_map(|p| match p {
            Part::Block { name, .. } => Some(name.as_str()),
            Part::Text(_) => None,
        })
    }

    /// Puts `text` in place of block `name`; whether it differed.
    pub fn replace(&mut self, name: &str, new: &str) -> Result<bool> {
        for part in &mut self.parts {
            if let Part::Block { name: n, text } = part {
                if n == name {
                    let changed = text != new;
                    *text = new.to_string();
                    return Ok(changed);
                }
            }
        }
        bail!("no table results:{name} on the page")
    }

    pub fn text(&self) -> String {
        self.parts
            .iter()
            .map(|p| match p {
                Part::Text(t) | Part::Block { text: t, .. } => t.as_str(),
            })
            .collect()
    }
}

/// Fails where a line of `text`, hand-written text starting on line
/// `first`, is an end marker: it closes no block.
fn no_stray_end(text: &str, first: usize) -> Result<()> {
    match find_line_start(text, CLOSE) {
        Some(at) => {
            let line = first + text[..at].matches('\n').count();
            bail!("line {line}: an end marker with no results marker before it")
        }
        None => Ok(()),
    }
}

/// Where a line of `text` starts with `needle`.
fn find_line_start(text: &str, needle: &str) -> Option<usize> {
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        if line.starts_with(needle) {
            return Some(at);
        }
        at += line.len();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAGE: &str = "intro\n<!-- results:a x -->\nold\n<!-- end results:a -->\nmiddle\n\
                        <!-- results:b -->\n<!-- end results:b -->\nend\n";

    #[test]
    fn blocks_are_replaced_and_the_hand_written_text_kept() {
        let mut page = Page::parse(PAGE).unwrap();
        page.only(&["a", "b"]).unwrap();
        assert!(page
            .replace("a", "<!-- results:a -->\nnew\n<!-- end results:a -->")
            .unwrap());
        assert!(!page
            .replace("b", "<!-- results:b -->\n<!-- end results:b -->")
            .unwrap());
        assert_eq!(
            page.text(),
            "intro\n<!-- results:a -->\nnew\n<!-- end results:a -->\nmiddle\n\
             <!-- results:b -->\n<!-- end results:b -->\nend\n"
        );
    }

    #[test]
    fn a_missing_an_unknown_or_an_unclosed_block_is_refused() {
        let page = Page::parse(PAGE).unwrap();
        assert!(page.only(&["a"]).is_err(), "b is unknown");
        assert!(page.only(&["a", "b", "c"]).is_err(), "c is missing");
        let unclosed = Page::parse("<!-- results:a -->\ntext\n").err().unwrap();
        assert!(unclosed.to_string().contains("not closed"), "{unclosed}");
        // A name ends where the comment does, and a lone end marker is refused.
        let tight = Page::parse("<!-- results:a-->\n<!-- end results:a -->\n").unwrap();
        tight.only(&["a"]).unwrap();
        let lone = Page::parse("text\n<!-- end results:a -->\n").err().unwrap();
        assert!(lone.to_string().contains("line 2: an end marker"), "{lone}");
    }
}
