//! `tsph run`: one scenario, its results written whole into a directory,
//! with checkpoints on the way.

use crate::checkpoints::{self, Checkpointer, Note};
use crate::cli::{Interrupted, RunArgs, RunFailed};
use crate::export::{samples_csv, snapshots_csv, Summary};
use crate::output::OutputDir;
use crate::progress::{catch_interrupts, interrupted, Progress};
use crate::runner::{End, Outcome};
use crate::scenario_file::ScenarioFile;
use std::ops::ControlFlow;
use std::time::Instant;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::scheme::SchemeError;
use taylor_sph::{RunError, Simulation};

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
    let note = start(&out, &file, &args, &RESULT_FILES)?;
    complete(file, sim, &out, note, (args.quiet, args.plot))
}

/// Starts a run of `file` in `out`: removes the `results` and checkpoints
/// of an earlier run (and their temporary files), writes `scenario.toml`; returns the note of the run's
/// checkpoints.
pub fn start<S>(
    out: &OutputDir,
    file: &ScenarioFile<S>,
    args: &RunArgs,
    results: &[&str],
) -> anyhow::Result<Note> {
    let checkpoints = [checkpoints::LATEST, checkpoints::PREVIOUS];
    for name in results.iter().chain(&checkpoints) {
        out.remove_stale(name)?;
    }
    out.remove_temporaries(&[results, &checkpoints].concat())?;
    out.write("scenario.toml", file.text.as_bytes())?;
    Ok(Note {
        scenario_path: file.path.clone(),
        scenario: file.text.clone(),
        allow_unstable: args.scenario.allow_unstable,
        every: args.checkpoint_every,
        wall_seconds: 0.0,
    })
}

/// Runs the bar `sim` of `file` to its end, with the checkpoints of `note`,
/// and writes its results into `out` (with the figures if `plot`, no
/// progress bar if `quiet`); the checkpoints are removed once the results
/// are whole.
pub fn complete(
    file: ScenarioFile,
    sim: Simulation<1>,
    out: &OutputDir,
    note: Note,
    (quiet, plot): (bool, bool),
) -> anyhow::Result<()> {
    let mut checkpoints = Checkpointer::new(out, note);
    let outcome = run_with_progress(sim, quiet, &mut checkpoints, &file.path)?;
    let (sim, records) = (&outcome.sim, &outcome.records);
    let failure = failure(&outcome);
    let error = failure.map(ToString::to_string);
    let summary = Summary::of_run(&file.scenario, sim, records, outcome.wall_seconds, error);
    out.write("probes.csv", &samples_csv(&records.probes)?)?;
    out.write("snapshots.csv", &snapshots_csv(&records.snapshots)?)?;
    if failure.is_some() {
        let state = sim.state();
        out.write(
            "last_state.csv",
            &samples_csv(&sim.samples(0..state.len()))?,
        )?;
    }
    out.write("summary.json", &summary.to_json()?)?;
    checkpoints.remove()?;
    if plot {
        crate::figures::plot_run(out.path())?;
    }
    match failure {
        None => Ok(()),
        Some(error) => Err(RunFailed(format!(
            "{}: {error}; the last finite state is in {}",
            file.path,
            out.path().join("last_state.csv").display()
        ))
        .into()),
    }
}

/// Runs `sim` to its end with a progress bar (none if `quiet`), writing the
/// checkpoints that `checkpoints` says are due. Ctrl-C stops it after a
/// whole step: a checkpoint is written, and the error says how to resume
/// (exit code 130).
pub fn run_with_progress<const D: usize>(
    mut sim: Simulation<D>,
    quiet: bool,
    checkpoints: &mut Checkpointer,
    path: &str,
) -> anyhow::Result<Outcome<D>>
where
    Dim<D>: Dimension<D>,
{
    catch_interrupts();
    let steps = sim.plan().steps;
    let mut progress = Progress::new(steps, "steps", quiet);
    progress.set(sim.state().step);
    let start = Instant::now();
    loop {
        let result = sim.run_until(|step, steps| {
            progress.set(step);
            if interrupted() || checkpoints.due(step, steps) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        let wall_seconds = checkpoints.wall_before() + start.elapsed().as_secs_f64();
        let (records, end) = match result {
            Ok(records) => (records, End::Completed),
            Err(f) => match f.error {
                RunError::Diverged(e) => (*f.records, End::Diverged(e)),
                RunError::Interrupted { .. } => {
                    let written = checkpoints.write(&sim, wall_seconds)?;
                    if interrupted() {
                        progress.finish();
                        let state = sim.state();
                        let dir = written.parent().unwrap_or(&written);
                        return Err(Interrupted(format!(
                            "{path}: interrupted at step {} of {steps} (t = {:.6e} s); the run so far is in {}: continue it with `tsph resume {}`",
                            state.step,
                            state.time,
                            written.display(),
                            dir.display()
                        ))
                        .into());
                    }
                    continue;
                }
            },
        };
        progress.finish();
        return Ok(Outcome {
            sim,
            records,
            end,
            wall_seconds,
        });
    }
}

/// How a run ended: `None` if it completed, the divergence if it diverged.
pub fn failure<const D: usize>(outcome: &Outcome<D>) -> Option<&SchemeError>
where
    Dim<D>: Dimension<D>,
{
    match &outcome.end {
        End::Diverged(error) => Some(error),
        End::Completed | End::Interrupted => None,
    }
}
