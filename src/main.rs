//! `spheredrive`: runs the command line and maps failures to exit codes (0, 1, 2).

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            cli::say(&format!("error: {}", failure.message()));
            ExitCode::from(failure.code())
        }
    }
}
