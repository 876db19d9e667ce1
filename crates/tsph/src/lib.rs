//! The front end of taylor-sph: scenario files read with every error placed
//! at its file, line and key, runs, sweeps, fits and comparisons, and the
//! results they write (CSV, JSON, VTK, figures). The `tsph` binary is a thin
//! shell over [`cli::run`]; the Python package reads scenarios, builds result
//! tables and runs sweeps through the same code.

/// Prints a line on stdout; a closed pipe (`tsph ... | head`) ends the command
/// quietly instead of panicking as `println!` would.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?;
    }};
}

pub mod bar;
pub mod bench;
pub mod check;
pub mod checkpoints;
pub mod cli;
pub mod colour_map;
pub mod compare;
pub mod export;
pub mod figures;
pub mod fit;
pub mod memory;
pub mod output;
pub mod paper;
pub mod plane;
pub mod plane_figures;
pub mod plot;
pub mod progress;
pub mod resume;
pub mod run;
pub mod runner;
pub mod scenario_file;
pub mod sweep;
pub mod vtu;
