//! `taylor_sph.Simulation`: a scenario built and run by the library, its
//! fields, records and summary as NumPy arrays and dicts.

use crate::buffers::Buffers;
use crate::columns;
use crate::errors::{checkpoint_error, run_error, scenario_error};
use crate::progress::{Line, Progress};
use crate::scenario::PyScenario;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::borrow::Cow;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};
use taylor_sph::dimension::{ByDimension, Dim, Dimension};
use taylor_sph::parallel::Waiting;
use taylor_sph::{
    map_dimension, with_dimension, Checkpoint, Records, RunError, RunFailure, Simulation,
};
use taylor_sph_io::checkpoints::Note;
use taylor_sph_io::output::OutputDir;
use taylor_sph_io::records::Summary;
use taylor_sph_io::runner::{checks, stability};
use taylor_sph_io::scenario_file::ScenarioFile;

/// How often a run started from the main thread looks for Ctrl-C. Each look
/// wakes the calling thread, which takes a core from the solver's workers for
/// a moment: every 50 ms cost a run on two threads about 5 % (docs/python.md,
/// "Speed").
const SIGNALS: Duration = Duration::from_millis(200);

/// A simulation of `D` dimensions and what its run has come to.
struct Run<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    sim: Simulation<D>,
    /// The records of the run, once it has reached its end.
    records: Option<Records<D>>,
    /// Why the run stopped early, if it did.
    failure: Option<String>,
    /// Wall time of the run so far (s), building not included.
    wall_seconds: f64,
    /// The memory of the arrays of `fields()`, reused.
    buffers: Buffers,
}

/// A run of a bar or of a body.
type Runs = ByDimension<Run<1>, Run<2>, Run<3>>;

impl<const D: usize> Run<D>
where
    Dim<D>: Dimension<D>,
{
    fn new(sim: Simulation<D>) -> Self {
        Self {
            sim,
            records: None,
            failure: None,
            wall_seconds: 0.0,
            buffers: Buffers::default(),
        }
    }

    /// Whether the run can take no further step: it reached its end or failed.
    fn over(&self) -> bool {
        self.records.is_some() || self.failure.is_some()
    }

    /// The records so far: of the whole run once complete, of the run under
    /// way, or none before the first step.
    fn records(&self) -> Cow<'_, Records<D>> {
        match (&self.records, self.sim.records()) {
            (Some(records), _) | (None, Some(records)) => Cow::Borrowed(records),
            (None, None) => Cow::Owned(Records::default()),
        }
    }

    /// Advances `steps` steps, or to the end if `None`, with the GIL
    /// released, reporting as `progress` says. The steps run on a thread of
    /// their own while this one looks for Ctrl-C every [`SIGNALS`]: a Ctrl-C
    /// stops the run after a whole step and is raised by this call, and so
    /// is an exception of a `progress` callable. (A Ctrl-C after the last
    /// look is raised by Python as this call returns.) A run that diverges raises
    /// `RunError` with its last good state, which the simulation keeps.
    fn advance(
        &mut self,
        py: Python<'_>,
        path: &str,
        steps: Option<u64>,
        progress: &Progress,
    ) -> PyResult<()> {
        if self.over() || steps == Some(0) {
            return Ok(());
        }
        let started = Instant::now();
        let (result, raised) = self.step_watched(py, steps, progress);
        self.wall_seconds += started.elapsed().as_secs_f64();
        let diverged = match result {
            Ok(records) => {
                self.records = Some(records);
                None
            }
            Err(f) => match f.error {
                RunError::Interrupted { .. } => None,
                RunError::Diverged(e) => Some(e),
            },
        };
        if let Some(e) = raised {
            return Err(e);
        }
        match diverged {
            None => Ok(()),
            Some(e) => {
                self.failure = Some(e.to_string());
                let state = self.sim.state();
                let message = format!("{path}: {e}; the last good state is in the error's `state`");
                let fields = columns::state(py, &self.sim, &self.buffers)?;
                Err(run_error(py, message, fields, state.step, state.time))
            }
        }
    }

    /// Runs the steps of [`Run::advance`] on a thread of their own, this one
    /// looking for Ctrl-C meanwhile. The run's outcome, and the exception it
    /// was stopped by: a Ctrl-C's, or the `progress` callable's.
    fn step_watched(
        &mut self,
        py: Python<'_>,
        steps: Option<u64>,
        progress: &Progress,
    ) -> (Result<Records<D>, RunFailure<D>>, Option<PyErr>) {
        let until = steps.map(|n| self.sim.state().step.saturating_add(n));
        let total = self.sim.plan().steps;
        let (stop, done) = (AtomicBool::new(false), AtomicBool::new(false));
        let reached = AtomicU64::new(self.sim.state().step);
        let called = Mutex::new(None);
        let sim = &mut self.sim;
        std::thread::scope(|scope| {
            let caller = std::thread::current();
            let (stop, done, reached, called) = (&stop, &done, &reached, &called);
            let call = progress.call();
            let worker = scope.spawn(move || {
                let result = sim.run_until(|step, total| {
                    reached.store(step, Ordering::Relaxed);
                    if let Some(Err(e)) =
                        call.map(|f| Python::attach(|py| f.call1(py, (step, total))))
                    {
                        *called.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                        return ControlFlow::Break(());
                    }
                    if stop.load(Ordering::Relaxed) || until.is_some_and(|u| step >= u) {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                });
                done.store(true, Ordering::Release);
                caller.unpark();
                result
            });
            // `done`, not `is_finished` alone: woken by the worker, this thread
            // may run before the worker has returned (on two busy cores the
            // wake-up preempts it), and would then sleep a whole `SIGNALS`
            // more. `is_finished` ends the wait if the worker panicked.
            let mut interrupt = None;
            let mut line = matches!(progress, Progress::Line).then(|| Line::new(total));
            while !(done.load(Ordering::Acquire) || worker.is_finished()) {
                py.detach(|| std::thread::park_timeout(SIGNALS));
                if let Some(line) = &mut line {
                    line.show(reached.load(Ordering::Relaxed));
                }
                if interrupt.is_none() {
                    if let Err(e) = py.check_signals() {
                        stop.store(true, Ordering::Relaxed);
                        interrupt = Some(e);
                    }
                }
            }
            let result = py
                .detach(|| worker.join())
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            if let Some(line) = line {
                line.clear();
            }
            let called = called.lock().unwrap_or_else(|p| p.into_inner()).take();
            (result, interrupt.or(called))
        })
    }

    /// The exact solution at the real particles now, if the problem has one.
    fn exact<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let exact = self.sim.exact().ok_or_else(|| {
            PyValueError::new_err(
                "this scenario has no exact solution: it has one for a linear elastic bar, \
                 or a body in uniaxial strain, with no damage",
            )
        })?;
        columns::exact(py, &self.sim, exact.as_ref(), self.sim.state().time)
    }

    /// The bytes of `summary.json` of the run of `s` so far.
    fn summary(&self, s: &taylor_sph::Scenario<D>) -> anyhow::Result<Vec<u8>> {
        let records = self.records();
        let mut summary = Summary::new(s, &self.sim, &records, &[]);
        summary.wall_seconds = self.wall_seconds;
        summary.error = self.failure.clone();
        summary.to_json()
    }

    /// The loads of the `[[boundary]]` entries, one row per step: `t`, then
    /// `boundary[k].fx`, `.fy`, `.ux`, `.uy` for each entry (`edges.csv`).
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let records = self.records();
        let mut names = vec!["t".to_string()];
        let axes = &taylor_sph::records::AXES[..D];
        for key in &records.edge_keys {
            names.extend(axes.iter().map(|a| format!("{key}.f{a}")));
            names.extend(axes.iter().map(|a| format!("{key}.u{a}")));
        }
        let rows = records.edges.iter().map(|loads| {
            let mut row = vec![loads.t];
            for (f, u) in loads.force.iter().zip(&loads.displacement) {
                row.extend(f);
                row.extend(u);
            }
            row
        });
        columns::rows_of(py, &names, rows)
    }
}

/// A scenario built into particles, operators and a state, ready to run.
#[pyclass(name = "Simulation", module = "taylor_sph")]
pub struct PySimulation {
    scenario: ScenarioFile,
    allow_unstable: bool,
    runs: Runs,
}

impl PySimulation {
    /// Builds `scenario` with every check of `tsph run`; errors are
    /// `ScenarioError`s placed at their keys.
    fn build(scenario: ScenarioFile, allow_unstable: bool) -> PyResult<Self> {
        let checks = checks(stability(allow_unstable), 1);
        let build = || -> Result<Runs, taylor_sph_io::BadInput> {
            Ok(map_dimension!(&scenario.scenario, s => Run::new(
                Simulation::build(s, &checks).map_err(|e| scenario.place(&e))?,
            )))
        };
        // Built on a thread of its own: the allocator then serves the
        // solver's work arrays from a heap that Python's objects have not
        // fragmented, laid out as in `tsph`, and a run of the section 4.3 bar
        // on one thread costs 0.92-0.96 of its time from `tsph` instead of 1.16
        // (docs/python.md, "Speed").
        let runs = std::thread::scope(|scope| scope.spawn(build).join())
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            .map_err(scenario_error)?;
        Ok(Self {
            scenario,
            allow_unstable,
            runs,
        })
    }

    /// The JSON of `summary.json` for the run so far.
    fn summary_json(&self) -> anyhow::Result<Vec<u8>> {
        match (&self.runs, &self.scenario.scenario) {
            (ByDimension::One(r), ByDimension::One(s)) => r.summary(s),
            (ByDimension::Two(r), ByDimension::Two(s)) => r.summary(s),
            (ByDimension::Three(r), ByDimension::Three(s)) => r.summary(s),
            _ => anyhow::bail!("a simulation of another dimension than its scenario"),
        }
    }
}

#[pymethods]
impl PySimulation {
    /// Builds the scenario: particles, stencils, the first state. The
    /// stability limit C <= 1 is enforced unless `allow_unstable`. With
    /// `spin`, the idle workers spin through the steps of a body large
    /// enough to step in parallel (faster on a machine of one's own; by
    /// default they sleep).
    #[new]
    #[pyo3(signature = (scenario, *, allow_unstable = false, spin = false))]
    fn new(scenario: &PyScenario, allow_unstable: bool, spin: bool) -> PyResult<Self> {
        let mut me = Self::build(scenario.file.clone(), allow_unstable)?;
        let waiting = if spin { Waiting::Spin } else { Waiting::Sleep };
        with_dimension!(&mut me.runs, r => r.sim.set_waiting(waiting));
        Ok(me)
    }

    /// Runs to the end time. `progress`: `True` draws a progress bar on
    /// stderr (on a terminal, for runs longer than a second); a callable is
    /// called as `progress(step, total_steps)` after every step, from the
    /// thread that steps. Releases the GIL; Ctrl-C stops the run after a
    /// whole step (KeyboardInterrupt), as does an exception of the callable,
    /// and `run()` goes on from there. A diverged run raises `RunError`.
    #[pyo3(signature = (*, progress = None))]
    fn run(&mut self, py: Python<'_>, progress: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let progress = progress.map_or(Ok(Progress::Quiet), Progress::from_arg)?;
        let path = self.scenario.path.clone();
        with_dimension!(&mut self.runs, r => r.advance(py, &path, None, &progress))
    }

    /// Advances `steps` steps (fewer at the end time), as `run()` does.
    #[pyo3(signature = (steps, *, progress = None))]
    fn advance(
        &mut self,
        py: Python<'_>,
        steps: u64,
        progress: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let progress = progress.map_or(Ok(Progress::Quiet), Progress::from_arg)?;
        let path = self.scenario.path.clone();
        with_dimension!(&mut self.runs, r => r.advance(py, &path, Some(steps), &progress))
    }

    /// The time of the current state (s).
    #[getter]
    fn t(&self) -> f64 {
        with_dimension!(&self.runs, r => r.sim.state().time)
    }

    /// The steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        with_dimension!(&self.runs, r => r.sim.state().step)
    }

    /// The steps of the whole run, to the end time.
    #[getter]
    fn total_steps(&self) -> u64 {
        with_dimension!(&self.runs, r => r.sim.plan().steps)
    }

    /// Whether the run has reached its end time.
    #[getter]
    fn done(&self) -> bool {
        with_dimension!(&self.runs, r => r.records.is_some())
    }

    /// The time step (s).
    #[getter]
    fn dt(&self) -> f64 {
        with_dimension!(&self.runs, r => r.sim.plan().dt)
    }

    /// The real particles.
    #[getter]
    fn particles(&self) -> usize {
        with_dimension!(&self.runs, r => r.sim.state().len())
    }

    /// The scenario it was built from.
    #[getter]
    fn scenario(&self) -> PyScenario {
        PyScenario {
            file: self.scenario.clone(),
        }
    }

    /// The real particles now: a dict of float64 arrays with the columns of
    /// `snapshots.csv` (`t, x, sigma, v, eps, kappa, damage` for a bar;
    /// `t, x, y, vx, vy, sxx, syy, sxy, szz, exx, eyy, exy, kappa, damage`
    /// for a body). Each array is a copy of its own, which later steps do not
    /// change.
    fn fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        with_dimension!(&self.runs, r => columns::state(py, &r.sim, &r.buffers))
    }

    /// The probe histories: the columns of `probes.csv`, one row per probe
    /// per recorded step, the probes of a step in the order of the scenario.
    fn probes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        with_dimension!(&self.runs, r => columns::samples(py, &r.records().probes))
    }

    /// The snapshots taken so far: the columns of `snapshots.csv`, every real
    /// particle at each snapshot time.
    fn snapshots<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        with_dimension!(&self.runs, r => {
            let records = r.records();
            columns::samples(py, records.snapshots.iter().flat_map(|s| &s.samples))
        })
    }

    /// The exact solution at the real particles now: `t`, the position, the
    /// velocity and the stress under the names of `fields()`. Raises
    /// ValueError where the problem has none.
    fn exact_fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        with_dimension!(&self.runs, r => r.exact(py))
    }

    /// The loads of the body's `[[boundary]]` entries at every step: the
    /// columns of `edges.csv` (only `t` for a bar).
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        with_dimension!(&self.runs, r => r.edges(py))
    }

    /// What `summary.json` says of the run so far: its status ("completed",
    /// "failed" or "in progress"), the derived numbers, the probes, the
    /// snapshots with their errors, the damage and the energy account.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = self
            .summary_json()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let text = String::from_utf8_lossy(&json).into_owned();
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Writes a checkpoint of the run so far to `path` (the format of `tsph
    /// run --checkpoint-every`): `Simulation.load(path)` goes on from it to
    /// the same bits. The file is written whole or not at all.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        let (step, checkpoint) = with_dimension!(&self.runs, r => {
            if r.records.is_some() {
                return Err(PyValueError::new_err(
                    "the run is complete: there is nothing to continue; its results are in \
                     probes(), snapshots() and summary()",
                ));
            }
            let note = Note {
                scenario_path: self.scenario.path.clone(),
                scenario: self.scenario.text.clone(),
                allow_unstable: self.allow_unstable,
                every: None,
                wall_seconds: r.wall_seconds,
            };
            let note = serde_json::to_string(&note)
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            (r.sim.state().step, r.sim.checkpoint(&note))
        });
        let shown = path.display().to_string();
        let bytes = checkpoint
            .to_bytes()
            .map_err(|e| checkpoint_error(format!("{shown}: {e}")))?;
        // Whole or not at all, as tsph writes its files: a synced temporary
        // file beside it, renamed into place.
        let (dir, name) = match (path.parent(), path.file_name()) {
            (Some(dir), Some(name)) => (dir, name.to_string_lossy()),
            _ => return Err(PyValueError::new_err(format!("{shown}: not a file name"))),
        };
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        OutputDir::existing(dir).write(&name, &bytes).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!(
                "{shown}: cannot write the checkpoint of step {step}: {e:#}"
            ))
        })
    }

    /// The simulation of a checkpoint written by `save()` or by `tsph run
    /// --checkpoint-every`, at the step it was written, ready to go on.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let shown = path.display().to_string();
        let bytes = std::fs::read(&path).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("{shown}: cannot read it: {e}"))
        })?;
        let checkpoint = Checkpoint::from_bytes(&bytes)
            .map_err(|e| checkpoint_error(format!("{shown}: {e}")))?;
        let note: Note = serde_json::from_str(checkpoint.note()).map_err(|e| {
            checkpoint_error(format!(
                "{shown}: not a checkpoint of tsph or taylor_sph (its note: {e})"
            ))
        })?;
        let scenario =
            ScenarioFile::parse(note.scenario_path, note.scenario).map_err(scenario_error)?;
        let mut me = Self::build(scenario, note.allow_unstable)?;
        let restored = with_dimension!(&mut me.runs, r => {
            r.wall_seconds = note.wall_seconds;
            r.sim.restore(&checkpoint)
        });
        restored.map_err(|e| checkpoint_error(format!("{shown}: {e}")))?;
        Ok(me)
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation({:?}, step {} of {}, t = {:e} s)",
            self.scenario.path,
            self.steps(),
            self.total_steps(),
            self.t()
        )
    }
}
