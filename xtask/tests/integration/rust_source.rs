//! A lexer for Rust source good enough to read its paths and string
//! literals: comments (doc comments too) are dropped, string, byte string
//! and raw string literals become one token each, so that neither text in a
//! comment nor text in a string is taken for a path, and a path is never
//! taken for a string.

/// One token and the line it starts on (1-based).
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    pub kind: Kind,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// An identifier or keyword (`r#name` as `name`).
    Ident(String),
    /// `::`.
    PathSep,
    /// A string literal's contents as written, escapes not interpreted
    /// (`"…"`, `r#"…"#`, `b"…"`, `c"…"`).
    Str(String),
    /// Any other punctuation character.
    Punct(char),
    /// A number, a character literal or a lifetime: nothing a path or a
    /// string is made of.
    Other,
}

pub fn tokens(source: &str) -> Vec<Token> {
    let chars: Vec<char> = source.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let mut line = 1;
    let at = |i: usize| chars.get(i).copied().unwrap_or('\0');
    while i < chars.len() {
        let c = chars[i];
        let start_line = line;
        let mut push = |kind: Kind| {
            out.push(Token {
                kind,
                line: start_line,
            })
        };
        if c == '\n' {
            line += 1;
            i += 1;
        } else if c.is_whitespace() {
            i += 1;
        } else if c == '/' && at(i + 1) == '/' {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && at(i + 1) == '*' {
            // Block comments nest.
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if chars[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if chars[i] == '\n' {
                        line += 1;
                    }
                    i += 1;
                }
            }
        } else if let Some((prefix, hashes)) = raw_string_start(&chars, i) {
            // r"…", r#"…"#, br"…", cr"…": no escapes, ends at `"` and as many `#`.
            let mut j = i + prefix + hashes + 1;
            let body_start = j;
            loop {
                if j >= chars.len() {
                    break;
                }
                if chars[j] == '"' && (1..=hashes).all(|k| at(j + k) == '#') {
                    break;
                }
                if chars[j] == '\n' {
                    line += 1;
                }
                j += 1;
            }
            push(Kind::Str(
                chars[body_start..j.min(chars.len())].iter().collect(),
            ));
            i = j + 1 + hashes;
        } else if c == '"' || ((c == 'b' || c == 'c') && at(i + 1) == '"') {
            let mut j = if c == '"' { i + 1 } else { i + 2 };
            let body_start = j;
            while j < chars.len() && chars[j] != '"' {
                if chars[j] == '\\' {
                    j += 1;
                }
                if at(j) == '\n' {
                    line += 1;
                }
                j += 1;
            }
            push(Kind::Str(
                chars[body_start..j.min(chars.len())].iter().collect(),
            ));
            i = j + 1;
        } else if c == '\'' || (c == 'b' && at(i + 1) == '\'') {
            // A character literal ('x', '\n', '\u{1F600}', b'x') or a
            // lifetime or label ('a, 'static).
            let q = if c == '\'' { i } else { i + 1 };
            if at(q + 1) == '\\' {
                let mut j = q + 2;
                while j < chars.len() && chars[j] != '\'' {
                    j += 1;
                }
                i = j + 1;
            } else if at(q + 2) == '\'' {
                i = q + 3;
            } else {
                i = q + 1;
                while i < chars.len() && is_ident_continue(chars[i]) {
                    i += 1;
                }
            }
            push(Kind::Other);
        } else if c == 'r' && at(i + 1) == '#' && is_ident_start(at(i + 2)) {
            let mut j = i + 2;
            while j < chars.len() && is_ident_continue(chars[j]) {
                j += 1;
            }
            push(Kind::Ident(chars[i + 2..j].iter().collect()));
            i = j;
        } else if is_ident_start(c) {
            let mut j = i;
            while j < chars.len() && is_ident_continue(chars[j]) {
                j += 1;
            }
            push(Kind::Ident(chars[i..j].iter().collect()));
            i = j;
        } else if c.is_ascii_digit() {
            let mut j = i;
            while j < chars.len()
                && (is_ident_continue(chars[j]) || (chars[j] == '.' && at(j + 1).is_ascii_digit()))
            {
                j += 1;
            }
            push(Kind::Other);
            i = j;
        } else if c == ':' && at(i + 1) == ':' {
            push(Kind::PathSep);
            i += 2;
        } else {
            push(Kind::Punct(c));
            i += 1;
        }
    }
    out
}

/// Where a raw string literal starts at `i`: the length of its prefix (`r`,
/// `br`, `cr`) and its number of `#`.
fn raw_string_start(chars: &[char], i: usize) -> Option<(usize, usize)> {
    let prefix = match (chars.get(i), chars.get(i + 1)) {
        (Some('r'), _) => 1,
        (Some('b' | 'c'), Some('r')) => 2,
        _ => return None,
    };
    // Not the tail of an identifier such as `bar"`: the caller only asks at
    // a token's start.
    let mut j = i + prefix;
    while chars.get(j) == Some(&'#') {
        j += 1;
    }
    (chars.get(j) == Some(&'"')).then_some((prefix, j - i - prefix))
}

fn is_ident_start(c: char) -> bool {
    c == '_' || c.is_alphabetic()
}

fn is_ident_continue(c: char) -> bool {
    c == '_' || c.is_alphanumeric()
}

#[test]
fn comments_strings_and_paths_are_told_apart() {
    let source = r###"
        // crate::in_a_comment
        /* crate::in /* a nested */ block */
        /// [`crate::in_a_doc_link`]
        let s = "crate::in_a_string \" --flag";
        let r = r#"raw "--raw" text"#;
        let c = '"'; let l: &'static str = b"x"; let e = '\'';
        crate::real::path
    "###;
    let kinds: Vec<Kind> = tokens(source).into_iter().map(|t| t.kind).collect();
    let strings: Vec<&str> = kinds
        .iter()
        .filter_map(|k| match k {
            Kind::Str(s) => Some(s.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(
        strings,
        ["crate::in_a_string \\\" --flag", "raw \"--raw\" text", "x"]
    );
    let idents: Vec<&str> = kinds
        .iter()
        .filter_map(|k| match k {
            Kind::Ident(s) => Some(s.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(
        idents,
        [
            "let", "s", "let", "r", "let", "c", "let", "l", "str", "let", "e", "crate", "real",
            "path"
        ]
    );
    let last = tokens(source).last().cloned().expect("tokens");
    assert_eq!(last.line, 8);
}
