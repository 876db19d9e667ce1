//! The `tsph` command: runs Taylor-SPH scenarios from TOML files.

use std::process::ExitCode;

mod cli;
mod export;
mod output;
mod scenario_file;

fn main() -> ExitCode {
    match cli::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(cli::exit_code(&err))
        }
    }
}
