//! Arguments and subcommands of `tsph`.

use crate::export::{samples_csv, snapshots_csv, ProbeSummary, Summary};
use crate::output::OutputDir;
use crate::scenario_file::ScenarioFile;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::time::Instant;
use taylor_sph::Simulation;

/// Bad input: the message says what and where; exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// A run that started and failed; exit code 1.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct RunFailed(pub String);

/// The exit code of an error: 2 for bad input, 1 for anything else.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    if err.downcast_ref::<BadInput>().is_some() {
        2
    } else {
        1
    }
}

/// Taylor-SPH for stress waves in bars: corrected SPH on two interleaved particle
/// sets with a two-step Taylor scheme in time (Idder & Mabssout, 2015).
#[derive(Debug, Parser)]
#[command(name = "tsph", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario and write probes.csv, snapshots.csv and summary.json.
    ///
    /// The CSV files have the columns t,x,sigma,v,eps,kappa,damage.
    ///
    /// Example: tsph run scenarios/stability_bar.toml --out results/stability
    Run(RunArgs),
}

#[derive(Debug, clap::Args)]
struct RunArgs {
    /// The scenario file (TOML; keys in docs/scenario.md).
    scenario: PathBuf,
    /// Output directory; refused if it is not empty, unless --force.
    #[arg(long, short)]
    out: PathBuf,
    /// Replace the results in a non-empty output directory.
    #[arg(long)]
    force: bool,
    /// Run even with a Courant number above 1 (the scheme then diverges).
    #[arg(long)]
    allow_unstable: bool,
    /// Override a key of the scenario, e.g. --set kernel.h_over_dx=0.8 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
}

/// Parses the arguments and runs the subcommand.
pub fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => run_scenario(args),
    }
}

/// The files a run writes; a failed run writes `last_state.csv` too.
const RESULT_FILES: [&str; 4] = [
    "probes.csv",
    "snapshots.csv",
    "summary.json",
    "last_state.csv",
];

fn run_scenario(args: RunArgs) -> anyhow::Result<()> {
    let file = ScenarioFile::read(&args.scenario)?.with_overrides(&args.overrides)?;
    let mut sim =
        Simulation::new(&file.scenario, args.allow_unstable).map_err(|e| file.place(&e))?;
    let out = OutputDir::prepare(&args.out, args.force)?;
    let start = Instant::now();
    let result = sim.run(|_, _| {});
    let wall_seconds = start.elapsed().as_secs_f64();
    let (records, failure) = match result {
        Ok(records) => (records, None),
        Err(f) => (*f.records, Some(f.error)),
    };
    let mut summary = Summary::new(&file.scenario, sim.plan(), &records);
    summary.wall_seconds = wall_seconds;
    summary.probes = file
        .scenario
        .output
        .probes
        .iter()
        .zip(sim.probe_indices())
        .map(|(&requested, &i)| ProbeSummary {
            requested,
            x: sim.particles().real.positions[i][0],
            particle: i,
        })
        .collect();
    for name in RESULT_FILES {
        out.remove_stale(name)?;
    }
    out.write("probes.csv", &samples_csv(&records.probes)?)?;
    out.write("snapshots.csv", &snapshots_csv(&records.snapshots)?)?;
    if let Some(error) = &failure {
        let state = sim.state();
        summary.status = "failed";
        summary.error = Some(error.to_string());
        summary.steps = state.step;
        summary.t_end = state.time;
        let last = sim.samples(0..state.sigma.len());
        out.write("last_state.csv", &samples_csv(&last)?)?;
    }
    out.write("summary.json", &summary.to_json()?)?;
    match failure {
        None => Ok(()),
        Some(error) => Err(RunFailed(format!(
            "{}: {error}; the last finite state is in {}",
            file.path,
            args.out.join("last_state.csv").display()
        ))
        .into()),
    }
}
