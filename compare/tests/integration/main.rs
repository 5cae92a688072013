//! The compare crate's integration tests, in one binary to cut link time.

mod fit;
mod paper_claims;
mod verdicts;
