//! `tsph run`: one scenario, its results written whole into a directory.

use crate::cli::{Interrupted, RunArgs, RunFailed};
use crate::export::{samples_csv, snapshots_csv, ProbeSummary, Summary};
use crate::output::OutputDir;
use crate::progress::{catch_interrupts, interrupted, Progress};
use crate::scenario_file::ScenarioFile;
use std::ops::ControlFlow;
use std::time::Instant;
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
    let (file, mut sim) = ScenarioFile::load(&args.scenario)?;
    let out = OutputDir::prepare(&args.output.out, args.output.force)?;
    catch_interrupts();
    let mut progress = Progress::new(sim.plan().steps, "steps", args.quiet);
    let start = Instant::now();
    let result = sim.run_until(|step, _| {
        progress.set(step);
        if interrupted() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    progress.finish();
    let wall_seconds = start.elapsed().as_secs_f64();
    let (records, failure) = match result {
        Ok(records) => (records, None),
        Err(f) => match f.error {
            RunError::Interrupted { .. } => {
                return Err(
                    Interrupted(format!("{}: {}; nothing was written", file.path, f.error)).into(),
                )
            }
            RunError::Diverged(error) => (*f.records, Some(error)),
        },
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
    out.write("scenario.toml", file.text.as_bytes())?;
    out.write("probes.csv", &samples_csv(&records.probes)?)?;
    out.write("snapshots.csv", &snapshots_csv(&records.snapshots)?)?;
    if let Some(error) = &failure {
        let state = sim.state();
        summary.status = "failed";
        summary.error = Some(error.to_string());
        summary.steps = state.step;
        summary.t_end = state.time;
        out.write("last_state.csv", &samples_csv(&last_state(&sim))?)?;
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

fn last_state(sim: &Simulation) -> Vec<taylor_sph::Sample> {
    sim.samples(0..sim.state().sigma.len())
}
