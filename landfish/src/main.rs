//! `landfish`: the command-line front door of the harness.

use std::process::ExitCode;

fn main() -> ExitCode {
    landfish::cli::main()
}
