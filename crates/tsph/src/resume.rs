//! `tsph resume DIR`: a stopped run continued from the last good checkpoint
//! in its directory, its results completed as the run would have written
//! them.

use clap::Args;
use std::path::PathBuf;
use taylor_sph::{with_dimension, Simulation};
use taylor_sph_io::checkpoints::{self, Cadence};
use taylor_sph_io::output::OutputDir;
use taylor_sph_io::results::RESULT_FILES;
use taylor_sph_io::runner::{checks, stability};
use taylor_sph_io::scenario_file::ScenarioFile;
use taylor_sph_io::BadInput;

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
    /// Keep the idle workers spinning through the steps (`tsph run --spin`).
    #[arg(long)]
    pub spin: bool,
    /// Write checkpoints this often from now on (default: as the run did).
    #[arg(long, value_name = "N|DURATION", value_parser = checkpoints::parse_cadence)]
    pub checkpoint_every: Option<Cadence>,
}

pub fn resume(args: ResumeArgs) -> anyhow::Result<()> {
    let dir = &args.dir;
    if !dir.is_dir() {
        return Err(BadInput::new(format!(
            "{}: not a directory; name the output directory of a stopped `tsph run`",
            dir.display()
        ))
        .into());
    }
    let (checkpoint, mut note, from) = checkpoints::last_good(dir).map_err(|e| {
        if dir.join("summary.json").exists() {
            BadInput::new(format!("{e}; its run completed (summary.json)"))
        } else {
            e
        }
    })?;
    let path = dir.join("scenario.toml");
    let shown = path.display();
    let text = std::fs::read_to_string(&path).map_err(|e| {
        BadInput::new(format!(
            "{shown}: cannot read it ({e}); the run's checkpoint needs the scenario it ran"
        ))
    })?;
    if text != note.scenario {
        return Err(BadInput::new(format!(
            "{shown}: not the scenario that the run of {} (step {}) started with: edited since, or the checkpoint is of another run; a resumed run goes on with the scenario it started with: put that back, or start a new run with `tsph run`",
            from.display(),
            checkpoint.step()
        ))
        .into());
    }
    if !args.quiet {
        eprintln!(
            "resuming {} from step {} (t = {:.6e} s) of {}",
            note.scenario_path,
            checkpoint.step(),
            checkpoint.time(),
            from.display()
        );
    }
    if let Some(every) = args.checkpoint_every {
        note.every = Some(every);
    }
    let out = OutputDir::existing(dir);
    // What a run killed while it wrote a checkpoint or its results left,
    // removed once the run is known to resume.
    let strays = [&[checkpoints::LATEST][..], &RESULT_FILES].concat();
    let checks = checks(stability(note.allow_unstable), 1);
    let restore =
        |e: taylor_sph::CheckpointError| BadInput::new(format!("{}: {e}", from.display()));
    let file = ScenarioFile::parse(shown.to_string(), text)?;
    with_dimension!(&file.scenario, s => {
        let mut sim = Simulation::build(s, &checks).map_err(|e| file.place(&e))?;
        sim.restore(&checkpoint).map_err(restore)?;
        sim.set_waiting(crate::args::waiting(args.spin));
        out.remove_temporaries(&strays)?;
        crate::run::complete(&file, s, sim, &out, note, (args.quiet, args.plot))
    })
}
