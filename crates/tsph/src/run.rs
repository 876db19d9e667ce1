//! `tsph run`: one scenario, its results written whole into a directory,
//! with checkpoints on the way.

use crate::args::{OutputArgs, ScenarioArgs};
use crate::progress::{catch_interrupts, interrupted, Progress};
use clap::Args;
use std::ops::ControlFlow;
use std::time::Instant;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::scheme::SchemeError;
use taylor_sph::{with_dimension, RunError, Scenario, Simulation};
use taylor_sph_io::checkpoints::{self, Cadence, Checkpointer, Note};
use taylor_sph_io::output::OutputDir;
use taylor_sph_io::results::{write_results, Ending, RESULT_FILES};
use taylor_sph_io::runner::{checks, stability, End, Outcome};
use taylor_sph_io::scenario_file::ScenarioFile;
use taylor_sph_io::{Interrupted, RunFailed};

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
    /// Keep the pool's idle workers spinning through the steps of a body
    /// large enough to step in parallel: faster on a machine of one's own,
    /// a waste of the cores where others want them (docs/performance.md).
    #[arg(long)]
    pub spin: bool,
    /// Write a checkpoint every N steps (500) or every so long (30s, 10m,
    /// 2h) into the output directory, the last two kept; `tsph resume`
    /// continues from the last. Ctrl-C writes one whatever this says.
    #[arg(long, value_name = "N|DURATION", value_parser = checkpoints::parse_cadence)]
    pub checkpoint_every: Option<Cadence>,
}

pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let file =
        ScenarioFile::read(&args.scenario.scenario)?.with_overrides(&args.scenario.overrides)?;
    let checks = checks(stability(args.scenario.allow_unstable), 1);
    with_dimension!(&file.scenario, s => {
        let mut sim = Simulation::build(s, &checks).map_err(|e| file.place(&e))?;
        sim.set_waiting(crate::args::waiting(args.spin));
        let out = checkpoints::prepare_run(&args.output.out, args.output.force)?;
        let note = start(&out, &file, &args)?;
        complete(&file, s, sim, &out, note, (args.quiet, args.plot))
    })
}

/// Starts a run of `file` in `out`: removes the results and checkpoints of
/// an earlier run (and their temporary files), writes `scenario.toml`;
/// returns the note of the run's checkpoints.
pub fn start(out: &OutputDir, file: &ScenarioFile, args: &RunArgs) -> anyhow::Result<Note> {
    let checkpoints = [checkpoints::LATEST, checkpoints::PREVIOUS];
    for name in RESULT_FILES.iter().chain(&checkpoints) {
        out.remove_stale(name)?;
    }
    out.remove_temporaries(&[&RESULT_FILES[..], &checkpoints].concat())?;
    out.write("scenario.toml", file.text.as_bytes())?;
    Ok(Note {
        scenario_path: file.path.clone(),
        scenario: file.text.clone(),
        allow_unstable: args.scenario.allow_unstable,
        every: args.checkpoint_every,
        wall_seconds: 0.0,
    })
}

/// Runs the simulation `sim` of the scenario `s` of `file` to its end, with
/// the checkpoints of `note`, and writes its results into `out` (with the
/// figures if `plot`, no progress bar if `quiet`); the checkpoints are
/// removed once the results are whole.
pub fn complete<const D: usize>(
    file: &ScenarioFile,
    s: &Scenario<D>,
    sim: Simulation<D>,
    out: &OutputDir,
    note: Note,
    (quiet, plot): (bool, bool),
) -> anyhow::Result<()>
where
    Dim<D>: Dimension<D>,
{
    let mut checkpoints = Checkpointer::new(out, note);
    let outcome = run_with_progress(sim, quiet, &mut checkpoints, &file.path)?;
    let (sim, records) = (&outcome.sim, &outcome.records);
    let failure = failure(&outcome);
    let ending = Ending {
        wall_seconds: outcome.wall_seconds,
        failure: failure.map(ToString::to_string),
    };
    write_results(out, s, sim, records, &ending)?;
    checkpoints.remove()?;
    if plot {
        crate::figures::plot_run(out.path(), &Default::default())?;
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
