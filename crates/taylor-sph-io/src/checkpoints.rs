//! The checkpoints of `tsph run` and `tsph resume`: how often they are
//! written, under which names, what the command line notes in them, and how
//! the last good one of a directory is found again.
//!
//! A checkpoint is the library's ([`taylor_sph::Checkpoint`]) with a
//! [`Note`] as JSON: the scenario's text as run and the run's options, so
//! that `tsph resume DIR` needs nothing but the directory.

use crate::output::OutputDir;
use crate::BadInput;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::{Checkpoint, Simulation};

/// The last checkpoint of a run.
pub const LATEST: &str = "checkpoint.tsph";

/// The one before it, kept until the next is whole.
pub const PREVIOUS: &str = "checkpoint.previous.tsph";

/// The output directory of a run, as [`OutputDir::prepare`] makes it, but
/// refused with what to do where it holds a stopped run (a checkpoint)
/// unless `force`.
pub fn prepare_run(path: &Path, force: bool) -> anyhow::Result<OutputDir> {
    let stopped = [LATEST, PREVIOUS]
        .iter()
        .any(|name| path.join(name).exists());
    if stopped && !force {
        let shown = path.display();
        return Err(BadInput::new(format!(
            "{shown}: the output directory holds a stopped run; continue it with `tsph resume \
             {shown}`, choose another directory, or pass --force to start again"
        ))
        .into());
    }
    OutputDir::prepare(path, force)
}

/// How often a run writes a checkpoint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Cadence {
    /// Every so many steps.
    Steps(u64),
    /// Every so many seconds of wall time.
    Seconds(f64),
}

/// `500` (steps, at least 1) or a duration: a positive number followed by
/// `s`, `m` or `h` (`30s`, `10m`, `1.5h`).
pub fn parse_cadence(text: &str) -> Result<Cadence, String> {
    let accepted = "write a number of steps (500) or a duration (30s, 10m, 2h)";
    let text = text.trim();
    if let Ok(steps) = text.parse::<u64>() {
        return match steps {
            0 => Err(format!("0 steps: {accepted}")),
            n => Ok(Cadence::Steps(n)),
        };
    }
    let unit = match text.chars().last() {
        Some('s') => 1.0,
        Some('m') => 60.0,
        Some('h') => 3600.0,
        _ => return Err(format!("`{text}`: {accepted}")),
    };
    match text[..text.len() - 1].parse::<f64>() {
        Ok(value) if value.is_finite() && value > 0.0 => Ok(Cadence::Seconds(value * unit)),
        _ => Err(format!("`{text}`: {accepted}")),
    }
}

impl std::fmt::Display for Cadence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cadence::Steps(n) => write!(f, "every {n} steps"),
            Cadence::Seconds(s) => write!(f, "every {s} s"),
        }
    }
}

/// What the command line keeps in a checkpoint besides the run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Note {
    /// The scenario file as the user named it, for messages.
    pub scenario_path: String,
    /// The scenario's text as run (overrides applied): the output
    /// directory's `scenario.toml`.
    pub scenario: String,
    /// Whether the run accepted a Courant number above 1.
    pub allow_unstable: bool,
    /// How often the run writes checkpoints.
    pub every: Option<Cadence>,
    /// The wall time of the run up to the checkpoint (s), building not included.
    pub wall_seconds: f64,
}

/// Writes the checkpoints of one run into its output directory.
pub struct Checkpointer<'a> {
    out: &'a OutputDir,
    note: Note,
    last: Instant,
}

impl<'a> Checkpointer<'a> {
    /// The checkpoints of a run noted as `note`, into `out`.
    pub fn new(out: &'a OutputDir, note: Note) -> Self {
        Self {
            out,
            note,
            last: Instant::now(),
        }
    }

    /// The wall time of the run before this process took it up (s).
    pub fn wall_before(&self) -> f64 {
        self.note.wall_seconds
    }

    /// Whether a checkpoint is due after `step` of `steps` (never after the last).
    pub fn due(&self, step: u64, steps: u64) -> bool {
        step < steps
            && match self.note.every {
                None => false,
                Some(Cadence::Steps(n)) => step.is_multiple_of(n),
                Some(Cadence::Seconds(s)) => self.last.elapsed() >= Duration::from_secs_f64(s),
            }
    }

    /// Writes the checkpoint of `sim` (run for `wall_seconds` in all), the
    /// last one kept as [`PREVIOUS`]; returns its path.
    pub fn write<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        wall_seconds: f64,
    ) -> anyhow::Result<PathBuf>
    where
        Dim<D>: Dimension<D>,
    {
        let note = Note {
            wall_seconds,
            ..self.note.clone()
        };
        let bytes = sim.checkpoint(&serde_json::to_string(&note)?).to_bytes()?;
        self.out.write_keeping(LATEST, PREVIOUS, &bytes)?;
        self.last = Instant::now();
        Ok(self.out.path().join(LATEST))
    }

    /// Removes the checkpoints: the run is complete, its results written.
    pub fn remove(&self) -> anyhow::Result<()> {
        self.out.remove_stale(LATEST)?;
        self.out.remove_stale(PREVIOUS)
    }
}

/// The last good checkpoint of `dir`, its note and its path: [`LATEST`],
/// or [`PREVIOUS`] where the latest is missing or damaged (said on stderr).
pub fn last_good(dir: &Path) -> Result<(Checkpoint, Note, PathBuf), BadInput> {
    let mut problems = Vec::new();
    for name in [LATEST, PREVIOUS] {
        let path = dir.join(name);
        let bytes = match std::fs::read(&path) {
            Ok(bytes) => bytes,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
            Err(e) => {
                problems.push(format!("{}: cannot read it: {e}", path.display()));
                continue;
            }
        };
        let read = Checkpoint::from_bytes(&bytes)
            .map_err(|e| e.to_string())
            .and_then(|c| {
                serde_json::from_str::<Note>(c.note())
                    .map(|note| (c, note))
                    .map_err(|e| format!("its note does not read: {e}"))
            });
        match read {
            Ok(good) => {
                for problem in &problems {
                    eprintln!("warning: {problem}; resuming from {}", path.display());
                }
                return Ok((good.0, good.1, path));
            }
            Err(e) => problems.push(format!("{}: {e}", path.display())),
        }
    }
    Err(BadInput::new(if problems.is_empty() {
        format!(
            "{}: no checkpoint to resume from ({LATEST}); a run writes one with --checkpoint-every, or when Ctrl-C stops it",
            dir.display()
        )
    } else {
        format!("no good checkpoint to resume from: {}", problems.join("; "))
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cadence_is_steps_or_a_duration() {
        assert_eq!(parse_cadence("500"), Ok(Cadence::Steps(500)));
        assert_eq!(parse_cadence(" 1 "), Ok(Cadence::Steps(1)));
        assert_eq!(parse_cadence("30s"), Ok(Cadence::Seconds(30.0)));
        assert_eq!(parse_cadence("10m"), Ok(Cadence::Seconds(600.0)));
        assert_eq!(parse_cadence("1.5h"), Ok(Cadence::Seconds(5400.0)));
        assert_eq!(parse_cadence("0.25s"), Ok(Cadence::Seconds(0.25)));
        for bad in [
            "0", "-3", "0s", "-1m", "ten", "10 min", "s", "", "nans", "infh", "1e400s",
        ] {
            let e = parse_cadence(bad).unwrap_err();
            assert!(e.contains("30s, 10m, 2h"), "{bad}: {e}");
        }
    }
}
