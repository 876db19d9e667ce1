//! The `tsph` command: checks, runs, sweeps and plots Taylor-SPH scenarios.

use std::process::ExitCode;

/// Prints a line on stdout; a closed pipe (`tsph ... | head`) ends the command
/// quietly instead of panicking as `println!` would.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?;
    }};
}

mod bar;
mod bench;
mod check;
mod checkpoints;
mod cli;
mod colour_map;
mod compare;
mod export;
mod figures;
mod fit;
mod memory;
mod output;
mod paper;
mod plane;
mod plane_figures;
mod plot;
mod progress;
mod resume;
mod run;
mod runner;
mod scenario_file;
mod sweep;
mod vtu;

fn main() -> ExitCode {
    match cli::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) if broken_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(cli::exit_code(&err))
        }
    }
}

/// Whether the error is a closed stdout: the reader went away, nothing is wrong.
fn broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
