//! docs/limits.md is `landfish limits`'s output, so that the limits and
//! stated accuracies the docs point to cannot drift from the code.

use crate::common::{landfish, stdout};

#[test]
fn the_limits_page_is_what_the_code_states() {
    let o = landfish(&["limits"]);
    assert_eq!(o.status.code(), Some(0));
    let page = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/limits.md");
    let committed = std::fs::read_to_string(page).expect("docs/limits.md");
    assert!(
        committed == stdout(&o),
        "docs/limits.md differs from what the code states: run `landfish limits > docs/limits.md`"
    );
}
