//! A validated problem ready to run: particles, operators, scheme and state,
//! and the loop that runs it and records what it does.

mod build;
mod checkpoint;

pub use build::{Checks, MemoryLimit};
pub use checkpoint::{Checkpoint, CheckpointError, FORMAT, VERSION};

use crate::boundary::Region;
use crate::dimension::{ByDimension, Dim, Dimension};
use crate::energy::EnergyMeter;
use crate::exact::Exact;
use crate::geometry::Lattice;
use crate::material::Material;
use crate::norms::{relative_energy, relative_l2};
use crate::parallel::Waiting;
use crate::particles::Body;
use crate::records::{Errors, Recorder, Records, Sample};
use crate::scenario::{first_step_at_or_after, AnyScenario, InputError, Plan};
use crate::scheme::{Failed, Scheme, SchemeError, PARALLEL_MIN};
use crate::state::State;
use std::ops::ControlFlow;
use std::sync::Arc;

/// A simulation of one of the dimensions a body can have.
pub type AnySimulation = ByDimension<Simulation<1>, Simulation<2>, Simulation<3>>;

impl AnySimulation {
    /// The simulation of `scenario`, built with every check of `checks`.
    pub fn build(scenario: &AnyScenario, checks: &Checks) -> Result<Self, InputError> {
        Ok(crate::map_dimension!(scenario, s => Simulation::build(s, checks)?))
    }
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The scheme diverged.
    #[error(transparent)]
    Diverged(#[from] SchemeError),
    /// The caller asked to stop.
    #[error("interrupted at step {step} of {steps} (t = {time:.6e} s)")]
    Interrupted {
        /// The last step taken.
        step: u64,
        /// The steps of the whole run.
        steps: u64,
        /// The time reached (s).
        time: f64,
    },
}

/// A run that stopped early: why, and what it had recorded up to the last good
/// state (still held by the [`Simulation`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{error}")]
pub struct RunFailure<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// Why.
    pub error: RunError,
    /// The records up to the last good state.
    pub records: Box<Records<D>>,
}

/// A body ready to run, in D dimensions.
#[derive(Debug, Clone)]
pub struct Simulation<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    plan: Plan,
    body: Body<D>,
    lattice: Lattice<D>,
    material: Material,
    regions: Vec<Region<D>>,
    scheme: Scheme<D>,
    state: State<D>,
    probes: Vec<usize>,
    snapshots: Vec<f64>,
    exact: Option<Arc<dyn Exact<D>>>,
    /// The scenario it was built from, as `{:?}` writes it: exact (shortest
    /// round-trip floats) and complete, so that a checkpoint can tell whether
    /// it was written by a run of the same scenario.
    fingerprint: Arc<str>,
    /// The records of the run so far: started by the first run from the state
    /// then current, kept across runs that stop early.
    recorder: Option<Box<Recorder<D>>>,
    /// How idle workers wait through a run of parallel steps.
    waiting: Waiting,
}

impl<const D: usize> Simulation<D>
where
    Dim<D>: Dimension<D>,
{
    /// The derived numbers: dx, dt, C, c, steps.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The particle sets and their quadrature weights.
    pub fn body(&self) -> &Body<D> {
        &self.body
    }

    /// The lattice of the body: its sites, cells and cut-outs.
    pub fn lattice(&self) -> &Lattice<D> {
        &self.lattice
    }

    /// The material.
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// The boundary conditions.
    pub fn regions(&self) -> &[Region<D>] {
        &self.regions
    }

    /// The scheme with its operators.
    pub fn scheme(&self) -> &Scheme<D> {
        &self.scheme
    }

    /// The current state (the last good one after a failure).
    pub fn state(&self) -> &State<D> {
        &self.state
    }

    /// The real-particle indices of the probes.
    pub fn probe_indices(&self) -> &[usize] {
        &self.probes
    }

    /// Bytes held on the heap by the solver: stencils, state and work arrays
    /// (records of probes and snapshots not included).
    pub fn solver_bytes(&self) -> usize {
        let (nr, nv) = (self.body.real.len(), self.body.virtual_.len());
        let stencils: usize = self
            .scheme
            .stencils()
            .iter()
            .map(|(_, s)| s.heap_bytes())
            .sum();
        // Positions and volumes of both sets, and the scheme's copy of the positions.
        let point = std::mem::size_of::<[f64; D]>();
        let particles = (nr + nv) * (point + 8) + nr * point;
        let hourglass = self
            .scheme
            .problem()
            .hourglass
            .as_ref()
            .map_or(0, |h| h.heap_bytes());
        stencils + particles + self.state.heap_bytes() + self.scheme.work_bytes() + hourglass
    }

    /// The exact solution, where the problem has one (a linear elastic bar).
    pub fn exact(&self) -> Option<Arc<dyn Exact<D>>> {
        self.exact.clone()
    }

    /// Advances one step; returns the particles that failed in it.
    pub fn step(&mut self) -> Result<Vec<Failed<D>>, SchemeError> {
        self.scheme.step(&mut self.state).map(|info| info.failed)
    }

    /// The samples of the real particles `indices` in the current state.
    pub fn samples(&self, indices: impl IntoIterator<Item = usize>) -> Vec<Sample<D>> {
        let positions = &self.body.real.positions;
        indices
            .into_iter()
            .map(|i| Sample::of(&self.state, i, positions[i]))
            .collect()
    }

    /// Relative errors of the current state against `exact` (eq. 35, 36).
    pub fn errors(&self, exact: &dyn Exact<D>) -> Errors {
        errors(&self.body, exact, &self.state)
    }

    /// Runs to the end, recording probes at every step, the snapshots, the peak
    /// damage, the first failure and the energy account; `progress(step, steps)`
    /// is called after every step.
    pub fn run(
        &mut self,
        mut progress: impl FnMut(u64, u64) + Send,
    ) -> Result<Records<D>, RunFailure<D>> {
        self.run_until(|step, steps| {
            progress(step, steps);
            ControlFlow::Continue(())
        })
    }

    /// Whether this body is large enough (2^14 real particles or more) for its
    /// steps to run in parallel, on a caller's rayon pool of two threads or
    /// more.
    pub fn steps_in_parallel(&self) -> bool {
        self.state.len() >= PARALLEL_MIN
    }

    /// How the idle workers of the caller's pool wait while a run of
    /// parallel steps goes on: they sleep ([`Waiting::Sleep`], the default),
    /// or spin ([`Waiting::Spin`]: faster on a machine of its own, where no
    /// one else wants the cores; `docs/performance.md`).
    pub fn set_waiting(&mut self, waiting: Waiting) {
        self.waiting = waiting;
        self.scheme.set_waiting(waiting);
    }

    /// As [`Simulation::run`], but `progress` may stop the run after any step by
    /// returning `ControlFlow::Break`: the run then fails with
    /// [`RunError::Interrupted`] and the last state is kept.
    ///
    /// Where the workers spin ([`Simulation::set_waiting`]), a body large
    /// enough for parallel steps runs on a worker of the caller's rayon pool
    /// (the global pool when called from outside one) and keeps the other
    /// workers awake for the whole run
    /// ([`crate::parallel::with_workers_awake`]).
    pub fn run_until(
        &mut self,
        progress: impl FnMut(u64, u64) -> ControlFlow<()> + Send,
    ) -> Result<Records<D>, RunFailure<D>> {
        let awake = self.steps_in_parallel() && self.waiting == Waiting::Spin;
        crate::parallel::with_workers_awake_if(awake, || self.run_steps(progress))
    }

    /// The loop of [`Simulation::run_until`]: after every step the recorder
    /// takes the records of the new state. A run that stopped early keeps its
    /// recorder, and the next run goes on with it: a run stopped and run again
    /// records what one run would have.
    fn run_steps(
        &mut self,
        mut progress: impl FnMut(u64, u64) -> ControlFlow<()>,
    ) -> Result<Records<D>, RunFailure<D>> {
        let (dt, steps) = (self.plan.dt, self.plan.steps);
        let mut recorder = match self.recorder.take() {
            Some(recorder) => recorder,
            None => {
                let mut recorder = Box::new(self.new_recorder_at(&self.state));
                self.record(&mut recorder);
                recorder
            }
        };
        loop {
            if self.state.step >= steps {
                recorder.refresh(&self.state);
                return Ok(recorder.into_records());
            }
            // The stored energies of the last state only: the others' the
            // account does not read.
            let observer = recorder.observer(self.state.step + 1 >= steps);
            let (info, totals) = match self.scheme.step_observed(&mut self.state, &observer) {
                Ok(step) => step,
                Err(error) => return Err(self.stopped(recorder, error.into())),
            };
            if info.damped != 0.0 {
                recorder.damp(info.damped);
            }
            recorder.step(&self.state, dt, &info.failed, totals);
            self.record(&mut recorder);
            if progress(self.state.step, steps).is_break() {
                let error = RunError::Interrupted {
                    step: self.state.step,
                    steps,
                    time: self.state.time,
                };
                return Err(self.stopped(recorder, error));
            }
        }
    }

    /// A run stopped early by `error`: the recorder is kept for the next run,
    /// the failure carries a copy of its records.
    fn stopped(&mut self, mut recorder: Box<Recorder<D>>, error: RunError) -> RunFailure<D> {
        recorder.refresh(&self.state);
        let records = Box::new(recorder.records().clone());
        self.recorder = Some(recorder);
        RunFailure { error, records }
    }

    /// The records of the run so far, if one has started and not completed.
    pub fn records(&self) -> Option<&Records<D>> {
        self.recorder.as_deref().map(Recorder::records)
    }

    /// Records the current state.
    fn record(&self, recorder: &mut Recorder<D>) {
        let (body, exact) = (&self.body, self.exact.as_deref());
        recorder.record(&self.state, |state| exact.map(|e| errors(body, e, state)));
    }

    /// A recorder of this simulation's probes, snapshots, energy account and
    /// edge loads, its account started from `state`.
    fn new_recorder_at(&self, state: &State<D>) -> Recorder<D> {
        let dt = self.plan.dt;
        let pending = self
            .snapshots
            .iter()
            .map(|&t| (t, first_step_at_or_after(t, dt)))
            .collect();
        let mut meter = EnergyMeter::new(
            &self.material,
            state,
            (self.body.weights.clone(), self.scheme.problem().block_len),
            self.regions.clone(),
        );
        if let Some(zones) = self.scheme.problem().zones.clone() {
            meter = meter.with_zones(&self.material, state, zones);
        }
        // The loads of a body's `[[boundary]]` entries (a bar's ends are `left`, `right`).
        let entries = self
            .regions
            .iter()
            .filter(|r| r.key.starts_with("boundary["))
            .cloned()
            .collect();
        Recorder::new(
            self.material.clone(),
            meter,
            (self.probes.clone(), pending),
            self.body.real.positions.clone(),
        )
        .with_edges(entries)
    }
}

/// Relative errors of `state` of `body` against `exact` (eq. 35, 36).
fn errors<const D: usize>(body: &Body<D>, exact: &dyn Exact<D>, state: &State<D>) -> Errors
where
    Dim<D>: Dimension<D>,
{
    let t = state.time;
    let n = state.len();
    let stresses = Dim::<D>::STRESS.len();
    let (mut v, mut sigma) = (vec![vec![0.0; n]; D], vec![vec![0.0; n]; stresses]);
    for (i, x) in body.real.positions.iter().enumerate() {
        let (velocity, stress) = exact.fields(x, t);
        for (v, value) in v.iter_mut().zip(velocity) {
            v[i] = value;
        }
        for (sigma, value) in sigma.iter_mut().zip(stress.as_ref()) {
            sigma[i] = *value;
        }
    }
    Errors {
        l2_velocity: relative_l2(&v, &state.velocity, &body.weights),
        energy: relative_energy(&sigma, &state.stress, &body.weights),
    }
}

#[cfg(test)]
mod tests;
