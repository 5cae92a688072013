//! ARCHITECTURE.md: `compare` "knows no flag": its messages and errors name
//! the measurement's own terms, since the CLI, the Python module and the
//! report each spell a setting their own way. Checked on its sources: no
//! string literal in `compare/src/` names a command-line flag (`--word`, at
//! the literal's start or after a space or punctuation).

use crate::rust_source::{tokens, Kind};
use crate::workspace;

/// The flags `text` names.
fn flags(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut found = Vec::new();
    for i in 0..chars.len() {
        let starts = chars[i] == '-'
            && chars.get(i + 1) == Some(&'-')
            && chars.get(i + 2).is_some_and(|c| c.is_ascii_alphabetic())
            && (i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '-'));
        if starts {
            let flag: String = chars[i..]
                .iter()
                .take_while(|c| c.is_ascii_alphanumeric() || **c == '-')
                .collect();
            found.push(flag);
        }
    }
    found
}

#[test]
fn compare_names_no_command_line_flag() {
    let src = workspace::root().join("compare").join("src");
    let files = workspace::rust_files(&src);
    assert!(
        !files.is_empty(),
        "compare's sources are in {}",
        src.display()
    );
    let mut named = Vec::new();
    for file in files {
        let source = std::fs::read_to_string(&file).expect("readable");
        for token in tokens(&source) {
            if let Kind::Str(text) = &token.kind {
                for flag in flags(text) {
                    named.push(format!(
                        "{}:{}: {flag}",
                        workspace::shown(&file),
                        token.line
                    ));
                }
            }
        }
    }
    assert!(
        named.is_empty(),
        "compare's strings name command-line flags, which only landfish knows:\n{}",
        named.join("\n")
    );
}

#[test]
fn a_flag_is_found_anywhere_in_a_string_but_not_in_a_word_or_a_rule() {
    assert_eq!(flags("--dt"), ["--dt"]);
    assert_eq!(
        flags("no runs (made elsewhere, --no-refine)"),
        ["--no-refine"]
    );
    assert!(flags("x--y, ---, <!-- -->, -- , --1, a -- b").is_empty());
}
