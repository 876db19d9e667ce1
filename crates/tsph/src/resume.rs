//! `tsph resume DIR`: a stopped run continued from the last good checkpoint
//! in its directory, its results completed as the run would have written
//! them.

use crate::checkpoints;
use crate::cli::{BadInput, ResumeArgs};
use crate::output::OutputDir;
use crate::runner::{checks, stability};
use crate::scenario_file::{is_plane_text, ScenarioFile};
use taylor_sph::scenario::PlaneScenario;
use taylor_sph::{Scenario, Simulation};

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
    let results = [&crate::run::RESULT_FILES[..], &crate::plane::RESULT_FILES];
    let strays = [&[checkpoints::LATEST][..], &results.concat()].concat();
    let checks = checks(stability(note.allow_unstable), 1);
    let restore =
        |e: taylor_sph::CheckpointError| BadInput::new(format!("{}: {e}", from.display()));
    let options = (args.quiet, args.plot);
    let shown = shown.to_string();
    if is_plane_text(&text) {
        let file = ScenarioFile::<PlaneScenario>::parse(shown, text)?;
        let mut sim =
            Simulation::build_plane(&file.scenario, &checks).map_err(|e| file.place(&e))?;
        sim.restore(&checkpoint).map_err(restore)?;
        out.remove_temporaries(&strays)?;
        crate::plane::complete(file, sim, &out, note, options)
    } else {
        let file = ScenarioFile::<Scenario>::parse(shown, text)?;
        let mut sim = crate::runner::build(&file, &checks)?;
        sim.restore(&checkpoint).map_err(restore)?;
        out.remove_temporaries(&strays)?;
        crate::run::complete(file, sim, &out, note, options)
    }
}
