//! The arguments every command that reads a scenario or writes results
//! shares.

use clap::Args;
use std::path::PathBuf;

/// The scenario and its overrides.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// The scenario file (TOML; keys in docs/scenario.md).
    pub scenario: PathBuf,
    /// Override a scenario key before validation, e.g. --set kernel.h_over_dx=0.8
    /// (dotted keys; TOML values; a bare word is a string). Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Accept a Courant number above the stability limit (the scheme then
    /// diverges).
    #[arg(long)]
    pub allow_unstable: bool,
}

/// Where results go.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Output directory, created if missing; refused if not empty, unless --force.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Replace the results of an earlier run in a non-empty output directory
    /// (other files in it are left alone).
    #[arg(long)]
    pub force: bool,
}

/// A count of at least `min`; clap refuses smaller ones, with exit code 2.
pub fn at_least(min: u64) -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::new().range(min..)
}

/// How idle workers wait through a run's parallel steps: `--spin` keeps them
/// spinning (faster on a machine of one's own, docs/performance.md), else
/// they sleep.
pub fn waiting(spin: bool) -> taylor_sph::parallel::Waiting {
    if spin {
        taylor_sph::parallel::Waiting::Spin
    } else {
        taylor_sph::parallel::Waiting::Sleep
    }
}
