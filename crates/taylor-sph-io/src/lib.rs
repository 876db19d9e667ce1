//! The files of taylor-sph, for the command line (`tsph`) and the Python
//! package alike: scenario files read into the library's typed scenario with
//! every error placed at its file, line and key; output directories whose
//! files appear whole or not at all; the writers of a run's results (CSV,
//! JSON, VTK) for a body of any dimension; checkpoint files; sweep tables.
//! No argument parsing, progress bars or figures: those are the command
//! line's.

pub mod checkpoints;
pub mod error;
pub mod memory;
pub mod output;
pub mod records;
pub mod results;
pub mod runner;
pub mod scenario_file;
pub mod sweep;
pub mod vtu;

pub use error::{exit_code, BadInput, Interrupted, RunFailed};
