//! Arguments and subcommands of `tsph`.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Bad input: the message says what and where; exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub struct BadInput {
    /// What was wrong and where, as the command prints it.
    pub message: String,
    /// The dotted key at fault, where one is (`kernel.h_over_dx`).
    pub key: Option<String>,
}

impl BadInput {
    /// Bad input not tied to a key of the scenario.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            key: None,
        }
    }

    /// Bad input at the dotted `key` of the scenario.
    pub fn at(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            key: Some(key.into()),
        }
    }
}

/// A run that started and failed; exit code 1.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct RunFailed(pub String);

/// Ctrl-C: exit code 130, as a shell reports SIGINT.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);

/// The exit code of an error: 2 for bad input, 130 for an interrupt, 1 otherwise.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    if err.downcast_ref::<BadInput>().is_some() {
        2
    } else if err.downcast_ref::<Interrupted>().is_some() {
        130
    } else {
        1
    }
}

const EXAMPLES: &str = "\
Examples:
  tsph paper --out results/paper
  tsph check scenarios/damage_bar.toml
  tsph run scenarios/stability_bar.toml --out results/stability --plot
  tsph run scenarios/stability_bar.toml --out results/s06 --set kernel.h_over_dx=0.6
  tsph run scenarios/compression_band.toml --out results/band --checkpoint-every 10m
  tsph resume results/band
  tsph sweep scenarios/stability_bar.toml --vary kernel.h_over_dx=0.3:1.25:0.05 --out results/table1
  tsph compare scenarios/dyka_bar.toml --out results/compare
  tsph plot results/stability

Scenario keys: docs/scenario.md. Exit codes: 0 success, 1 failed run, 2 bad input, 130 interrupted.";

/// Taylor-SPH for stress waves, yielding and damage in bars: corrected SPH on two
/// interleaved particle sets with a two-step Taylor scheme in time (Idder &
/// Mabssout, 2015).
#[derive(Debug, Parser)]
#[command(name = "tsph", version, about, after_help = EXAMPLES)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a scenario and print what the run would be.
    ///
    /// Prints dx, dt, the wave speed, the Courant number, the number of steps,
    /// the particles in each stencil, a memory estimate and the stability verdict.
    /// Exit code 2 if the scenario cannot run.
    ///
    /// Example: tsph check scenarios/damage_bar.toml --set time.courant=0.5
    Check(CheckArgs),
    /// Run a scenario and write probes.csv, snapshots.csv, summary.json.
    ///
    /// The CSV files have the columns t,x,sigma,v,eps,kappa,damage; summary.json has
    /// dx, dt, C, the errors against the exact solution where it applies, the peak
    /// damage, the first failure and the energy account. The scenario as run is
    /// kept as scenario.toml.
    ///
    /// Example: tsph run scenarios/stability_bar.toml --out results/stability --plot
    Run(RunArgs),
    /// Continue a stopped run from the last good checkpoint in its directory.
    ///
    /// A run writes checkpoints with --checkpoint-every, and one when Ctrl-C
    /// stops it. The resumed run reads the directory's scenario.toml (refused
    /// if it was edited since), goes on from the checkpoint's step and writes
    /// the run's results, equal to the bit to those of a run never stopped
    /// (summary.json's wall time aside); the checkpoints are then removed.
    ///
    /// Example: tsph resume results/stability
    Resume(ResumeArgs),
    /// Run the cartesian product of varied keys in parallel and tabulate the errors.
    ///
    /// Writes sweep.csv (one row per run: the varied values, status, dx, dt, C,
    /// steps, wall time, and the relative L2 and energy errors at each snapshot
    /// where the exact solution applies) and figures of the errors against each
    /// varied key.
    ///
    /// Example: tsph sweep scenarios/stability_bar.toml --vary time.courant=0.1,0.6,0.8,1 --out results/table2
    Sweep(SweepArgs),
    /// Run a scenario under every scheme: Taylor-SPH and the collocated SPH baselines.
    ///
    /// The same particles, kernel, material and end conditions with scheme =
    /// taylor, sph-rk4 and sph-rk2; writes compare.csv and compare.md (errors
    /// against the exact solution where it applies, the front width and overshoot
    /// at the first probe, steps, wall time) and overlaid figures.
    ///
    /// Example: tsph compare scenarios/dyka_bar.toml --out results/compare
    Compare(CompareArgs),
    /// Reproduce every numerical result of section 4 of the paper, side by side.
    ///
    /// Runs the paper's cases (built in: no file needed), writes REPORT.md with
    /// each figure and table next to the paper's claims, the figures as SVG and
    /// PNG, and the data behind each figure in data/. With --docs DIR, also writes
    /// DIR/paper-reproduction.md with small PNGs in DIR/img/paper/.
    ///
    /// Example: tsph paper --out results/paper
    Paper(PaperArgs),
    /// Find the value of one key that makes a recorded quantity hit a target.
    ///
    /// Samples the bracket at 9 values, then bisects the first sign change of
    /// (quantity - target) to 1e-6 of the bracket. The quantity is a probe field
    /// (sigma, v, eps, kappa, damage) at the particle nearest X, at the first step
    /// at or after T. With --out, writes the fitted scenario and fit.json.
    ///
    /// Example: tsph fit scenarios/damage_bar.toml --target damage@2.0:1.5e-3=0.94 --free material.fluidity=0.3:1.5
    Fit(FitArgs),
    /// Measure real-particle steps per second and memory per particle.
    ///
    /// The elastic bar and the damage bar at N = 1e3, 1e4, ... up to
    /// --max-particles, with h/dx = 0.6 and 1.0, on 1 and 2 threads; the resident
    /// memory added by each bar, per real particle (Linux). Criterion benchmarks:
    /// `cargo bench -p taylor-sph` (docs/performance.md).
    ///
    /// Example: tsph bench --max-particles 1000000 --json
    Bench(BenchArgs),
    /// Draw the figures (SVG and PNG) of a run or sweep directory.
    ///
    /// For a run: probe histories of stress and velocity (with the exact solution
    /// dashed where it applies), snapshots of stress, velocity and damage along the
    /// bar, and stress-strain at each probe. For a sweep: errors against each
    /// varied key. Figures already in the directory are replaced.
    ///
    /// Example: tsph plot results/stability
    Plot(PlotArgs),
}

/// The scenario and its overrides.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// The scenario file (TOML; keys in docs/scenario.md).
    pub scenario: PathBuf,
    /// Override a scenario key before validation, e.g. --set kernel.h_over_dx=0.8
    /// (dotted keys; TOML values; a bare word is a string). Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Accept a Courant number above 1 (the scheme then diverges).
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

#[derive(Debug, Args)]
pub struct CheckArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Also draw the figures of `tsph plot` into the output directory.
    #[arg(long)]
    pub plot: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Write a checkpoint every N steps (500) or every so long (30s, 10m,
    /// 2h) into the output directory, the last two kept; `tsph resume`
    /// continues from the last. Ctrl-C writes one whatever this says.
    #[arg(long, value_name = "N|DURATION", value_parser = crate::checkpoints::parse_cadence)]
    pub checkpoint_every: Option<crate::checkpoints::Cadence>,
}

#[derive(Debug, Args)]
pub struct ResumeArgs {
    /// The output directory of a `tsph run` that was stopped.
    pub dir: PathBuf,
    /// Also draw the figures of `tsph plot` into the directory.
    #[arg(long)]
    pub plot: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Write checkpoints this often from now on (default: as the run did).
    #[arg(long, value_name = "N|DURATION", value_parser = crate::checkpoints::parse_cadence)]
    pub checkpoint_every: Option<crate::checkpoints::Cadence>,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// A key and its values: key=v1,v2,... or key=start:stop:step (stop included).
    /// Repeat for a cartesian product, e.g. --vary kernel.h_over_dx=0.6,1.0
    /// --vary time.courant=0.5:1:0.25
    #[arg(long, required = true, value_name = "KEY=VALUES")]
    pub vary: Vec<String>,
    #[command(flatten)]
    pub output: OutputArgs,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Number of runs at once, at least 1 (default: one per core).
    #[arg(long, short, value_parser = at_least(1))]
    pub jobs: Option<usize>,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Output directory, created if missing; refused if not empty, unless --force.
    #[arg(long, short, default_value = "results/paper")]
    pub out: PathBuf,
    /// Replace the results of an earlier reproduction in a non-empty directory.
    #[arg(long)]
    pub force: bool,
    /// Also write DIR/paper-reproduction.md and DIR/img/paper/*.png (e.g. --docs docs).
    #[arg(long, value_name = "DIR")]
    pub docs: Option<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// FIELD@X:T=VALUE, e.g. damage@2.0:1.5e-3=0.94.
    #[arg(long)]
    pub target: String,
    /// KEY=LO:HI, the key to vary and its bracket, e.g. material.fluidity=0.3:1.5.
    #[arg(long)]
    pub free: String,
    /// Write the fitted scenario.toml and fit.json into this directory.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Replace the results in a non-empty output directory.
    #[arg(long)]
    pub force: bool,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The largest bar measured (real particles; at least 1000, the smallest bar).
    #[arg(long, default_value_t = 10_000_000, value_parser = at_least(1000))]
    pub max_particles: usize,
    /// Steps per timed repetition (default: about 3e7 particle-steps, at least 5).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub steps: Option<u64>,
    /// Timed repetitions per bar; the median is reported (section 4.3 and the
    /// triad take five times as many).
    #[arg(long, default_value_t = 3, value_parser = at_least(1))]
    pub repeat: usize,
    /// Elements per array of the triad (three arrays of doubles).
    #[arg(long, default_value_t = 1 << 25, value_parser = at_least(1))]
    pub triad_elements: usize,
    /// Also draw the time per particle-step against N into this directory
    /// (bench_scaling.svg and .png).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Print the measurements as JSON.
    #[arg(long)]
    pub json: bool,
    /// Measure only these rows (repeatable; default all): the elastic, damage
    /// and flowing bars, and the elastic, damaging (at rest) and flowing
    /// plane-strain bodies.
    #[arg(long = "case", value_parser = ["elastic", "damage", "flowing", "plane", "plane-damage", "plane-flowing"])]
    pub cases: Vec<String>,
}

/// A count of at least `min`; clap refuses smaller ones, with exit code 2.
fn at_least(min: u64) -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::new().range(min..)
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A directory written by `tsph run` or `tsph sweep`.
    pub dir: PathBuf,
    /// A body's run: the field mapped at the snapshots (repeatable; default
    /// speed and mises): a column of snapshots.csv besides t, x and y, or
    /// speed (|v|), mises (von Mises stress) or pressure.
    #[arg(long = "field", value_name = "NAME")]
    pub fields: Vec<String>,
    /// A body's run: the snapshot mapped, numbered from 0 as in snapshots/
    /// (repeatable; default every snapshot).
    #[arg(long = "snapshot", value_name = "K")]
    pub snapshots: Vec<usize>,
}

/// Parses the arguments and runs the subcommand.
pub fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Check(args) => crate::check::check(args),
        Command::Run(args) => crate::run::run(args),
        Command::Resume(args) => crate::resume::resume(args),
        Command::Sweep(args) => crate::sweep::sweep(args),
        Command::Compare(args) => crate::compare::compare(args),
        Command::Paper(args) => crate::paper::paper(args),
        Command::Fit(args) => crate::fit::fit_command(args),
        Command::Bench(args) => crate::bench::bench(args),
        Command::Plot(args) => crate::figures::plot_dir(&args),
    }
}
