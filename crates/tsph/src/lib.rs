//! The command line of taylor-sph: one module per command (its arguments
//! beside it), composed and dispatched by [`cli::run`]; progress bars and
//! Ctrl-C; the figures. Files are `taylor_sph_io`'s. The `tsph` binary is a
//! thin shell over [`cli::run`].

/// Prints a line on stdout; a closed pipe (`tsph ... | head`) ends the command
/// quietly instead of panicking as `println!` would.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?;
    }};
}

pub mod args;
pub mod bar;
pub mod bench;
pub mod check;
pub mod cli;
pub mod compare;
pub mod figures;
pub mod fit;
pub mod paper;
pub mod progress;
pub mod resume;
pub mod run;
pub mod sweep;
