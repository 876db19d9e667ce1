//! `tsph run`: one scenario, its results written whole into a directory.

use crate::cli::{Interrupted, RunArgs, RunFailed};
use crate::export::{samples_csv, snapshots_csv, ProbeSummary, Summary};
use crate::output::OutputDir;
use crate::progress::{catch_interrupts, interrupted, Progress};
use crate::runner::{End, Outcome};
use crate::scenario_file::ScenarioFile;
use std::ops::ControlFlow;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::scheme::SchemeError;
use taylor_sph::Simulation;

/// The files a run writes; a failed run writes `last_state.csv` too.
pub const RESULT_FILES: [&str; 5] = [
    "probes.csv",
    "snapshots.csv",
    "summary.json",
    "scenario.toml",
    "last_state.csv",
];

pub fn run(args: RunArgs) -> anyhow::Result<()> {
    if crate::scenario_file::is_plane(&args.scenario.scenario) {
        return crate::plane::run(args);
    }
    let (file, sim) = ScenarioFile::load(&args.scenario)?;
    let out = OutputDir::prepare(&args.output.out, args.output.force)?;
    let outcome = run_with_progress(sim, args.quiet);
    let (sim, records) = (&outcome.sim, &outcome.records);
    let failure = failure(&file.path, &outcome)?;
    let mut summary = Summary::new(&file.scenario, sim.plan(), records);
    summary.wall_seconds = outcome.wall_seconds;
    summary.probes = file
        .scenario
        .output
        .probes
        .iter()
        .zip(sim.probe_indices())
        .map(|(&requested, &i)| ProbeSummary {
            requested,
            x: sim.body().real.positions[i][0],
            particle: i,
        })
        .collect();
    for name in RESULT_FILES {
        out.remove_stale(name)?;
    }
    out.write("scenario.toml", file.text.as_bytes())?;
    out.write("probes.csv", &samples_csv(&records.probes)?)?;
    out.write("snapshots.csv", &snapshots_csv(&records.snapshots)?)?;
    if let Some(error) = &failure {
        let state = sim.state();
        summary.status = "failed";
        summary.error = Some(error.to_string());
        summary.steps = state.step;
        summary.t_end = state.time;
        out.write(
            "last_state.csv",
            &samples_csv(&sim.samples(0..state.len()))?,
        )?;
    }
    out.write("summary.json", &summary.to_json()?)?;
    if args.plot {
        crate::figures::plot_run(out.path())?;
    }
    match failure {
        None => Ok(()),
        Some(error) => Err(RunFailed(format!(
            "{}: {error}; the last finite state is in {}",
            file.path,
            args.output.out.join("last_state.csv").display()
        ))
        .into()),
    }
}

/// Runs `sim` to its end with a progress bar (none if `quiet`); Ctrl-C stops
/// it after a whole step.
pub fn run_with_progress<const D: usize>(sim: Simulation<D>, quiet: bool) -> Outcome<D>
where
    Dim<D>: Dimension<D>,
{
    catch_interrupts();
    let mut progress = Progress::new(sim.plan().steps, "steps", quiet);
    let outcome = crate::runner::run(sim, |step, _| {
        progress.set(step);
        if interrupted() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    progress.finish();
    outcome
}

/// How the run of the scenario at `path` ended: `None` if it completed, the
/// divergence if it diverged; an interrupted run is an error, and nothing is
/// written.
pub fn failure<'a, const D: usize>(
    path: &str,
    outcome: &'a Outcome<D>,
) -> anyhow::Result<Option<&'a SchemeError>>
where
    Dim<D>: Dimension<D>,
{
    match &outcome.end {
        End::Completed => Ok(None),
        End::Interrupted => {
            let state = outcome.sim.state();
            Err(Interrupted(format!(
                "{path}: interrupted at step {} of {} (t = {:.6e} s); nothing was written",
                state.step,
                outcome.sim.plan().steps,
                state.time
            ))
            .into())
        }
        End::Diverged(error) => Ok(Some(error)),
    }
}
