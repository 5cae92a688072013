//! What the tests of the binary share: running it and reading its output.

use std::process::{Command, Output};

/// Runs the real `landfish` binary with `args`.
pub fn landfish(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_landfish"))
        .args(args)
        .output()
        .expect("the landfish binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}
