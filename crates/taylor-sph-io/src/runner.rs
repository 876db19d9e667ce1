//! One way to run a scenario, for every command: the simulation built with
//! every check (the stability limit, the machine's memory), run to its end or
//! to where it stopped, with what it recorded and how it ended.

use std::ops::ControlFlow;
use std::time::Instant;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::scenario::Stability;
use taylor_sph::scheme::SchemeError;
use taylor_sph::{Checks, MemoryLimit, Records, RunError, Simulation};

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// It reached its end time.
    Completed,
    /// The scheme diverged; the simulation holds the last good state.
    Diverged(SchemeError),
    /// The caller stopped it.
    Interrupted,
}

/// A run of a scenario.
pub struct Outcome<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// The simulation after the run.
    pub sim: Simulation<D>,
    /// What it recorded, up to its last good state.
    pub records: Records<D>,
    /// How it ended.
    pub end: End,
    /// Wall time of the run, building not included (s).
    pub wall_seconds: f64,
}

/// The checks of a command: the stability limit as asked, and the memory of
/// the machine shared by `runs` runs at once (where the machine says).
pub fn checks(stability: Stability, runs: usize) -> Checks {
    Checks {
        stability,
        memory: crate::memory::available_bytes().map(|available| MemoryLimit { available, runs }),
    }
}

/// `Stability::AllowUnstable` if `allow`, else the default.
pub fn stability(allow: bool) -> Stability {
    if allow {
        Stability::AllowUnstable
    } else {
        Stability::Enforce
    }
}

/// Runs `sim` to its end; `progress(step, steps)` may stop it after any step.
pub fn run<const D: usize>(
    mut sim: Simulation<D>,
    progress: impl FnMut(u64, u64) -> ControlFlow<()> + Send,
) -> Outcome<D>
where
    Dim<D>: Dimension<D>,
{
    let start = Instant::now();
    let result = sim.run_until(progress);
    let wall_seconds = start.elapsed().as_secs_f64();
    let (records, end) = match result {
        Ok(records) => (records, End::Completed),
        Err(f) => match f.error {
            RunError::Diverged(e) => (*f.records, End::Diverged(e)),
            RunError::Interrupted { .. } => (*f.records, End::Interrupted),
        },
    };
    Outcome {
        sim,
        records,
        end,
        wall_seconds,
    }
}
