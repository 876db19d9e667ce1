//! The subcommands of `tsph`, each with the arguments of its module, and the
//! dispatch to them.

use crate::bench::BenchArgs;
use crate::check::CheckArgs;
use crate::compare::CompareArgs;
use crate::figures::PlotArgs;
use crate::fit::FitArgs;
use crate::paper::PaperArgs;
use crate::resume::ResumeArgs;
use crate::run::RunArgs;
use crate::sweep::SweepArgs;
use clap::{Parser, Subcommand};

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
