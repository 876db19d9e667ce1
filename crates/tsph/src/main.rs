//! The `tsph` command: checks, runs, sweeps and plots Taylor-SPH scenarios.

use std::process::ExitCode;
use tsph::cli;

fn main() -> ExitCode {
    match cli::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) if broken_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(taylor_sph_io::exit_code(&err))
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
