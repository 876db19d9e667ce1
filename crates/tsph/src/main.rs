//! The `tsph` command: checks, runs, sweeps and plots Taylor-SPH scenarios.

use std::process::ExitCode;

mod bench;
mod check;
mod cli;
mod compare;
mod export;
mod figures;
mod fit;
mod output;
mod paper;
mod plot;
mod progress;
mod run;
mod scenario_file;
mod sweep;

fn main() -> ExitCode {
    match cli::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(cli::exit_code(&err))
        }
    }
}
