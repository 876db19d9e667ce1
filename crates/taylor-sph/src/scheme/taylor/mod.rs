//! The two-step Taylor scheme of the paper (eq. 16-23) with the corrected SPH
//! space discretisation (eq. 33-34), for the balance laws of
//! [`crate::balance`] in D dimensions.
//!
//! First step (eq. 19, 33), at the virtual particles:
//!   U^{n+1/2} = U^n + dt/2 (S - A U_x)^n,
//! with U^n, S^n and the gradients of U^n interpolated from the real particles
//! (eq. 27, 31). Second step (eq. 23, 34), at the real particles:
//!   U^{n+1} = U^n + dt (S^{n+1/2} + A^n U_x^n - A^{n+1/2} U_x^n - A^n U_x^{n+1/2}),
//! with the half-step fields interpolated from the virtual particles. The
//! internal variables follow the same two steps: κ^{n+1/2} = κ^n + dt/2 κ̇^n and
//! κ^{n+1} = κ^n + dt κ̇^{n+1/2}, ε likewise with sym(∇v); the damage is D(κ)
//! (eq. 9) at each stage.
//!
//! A step is fused over blocks of real particles (`blocks.rs`): a block
//! gathers, at the virtual particles its real particles read, the fields at
//! t^n and takes the half step there, then gathers those at its real particles
//! and takes the full step (`kernel.rs`), so that nothing at the virtual
//! particles leaves the core's cache. The virtual particles next to a block's
//! edges are computed by both neighbouring blocks, from the same data: the
//! result depends neither on the blocks nor on the threads that run them. The
//! material rates of the new state, which the failure prediction and the
//! energy account read, are found once and kept with the state for the next
//! step's first stage.

mod blocks;
mod kernel;
mod rates;
mod rest;
mod scratch;

pub use blocks::block_len;

use super::observe::{Observer, Unobserved};
use super::step::{end_step, field_value, Failed, Problem, SchemeError, StepInfo, PARALLEL_MIN};
use crate::dimension::{Dim, Dimension};
use crate::material::{Linear, Material, Models};
use crate::operators::Stencils;
use crate::parallel::{run_tasks, Waiting};
use crate::state::State;
use blocks::{blocks, Block};
use kernel::{advance, Constraint, Out, Outcome, PerStrain, PerStress, StepContext};
use rates::{KeptRates, MaterialRates};
use scratch::Scratch;
use std::sync::{Mutex, PoisonError};

/// Real particles per parallel task of a step (four blocks in 1D, one in 2D):
/// a step is cut into many tasks, so that a worker that is done takes over
/// blocks of one that is behind; with a few large tasks a worker slowed by
/// the machine held up every step (`docs/performance.md`).
const TASK_LEN: usize = 4096;

/// The scheme for one body: its problem, operators and work arrays. It holds
/// no state of the body between steps.
#[derive(Debug, Clone)]
pub struct TaylorScheme<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    problem: Problem<D>,
    real_to_virtual: Stencils<D>,
    virtual_to_real: Stencils<D>,
    work: Work<D>,
}

/// Work arrays of the steps, allocated once.
#[derive(Debug, Clone)]
struct Work<const D: usize> {
    blocks: Vec<Block>,
    /// The longest virtual and real ranges of a block.
    scratch_len: (usize, usize),
    /// One per worker.
    scratch: Vec<Scratch>,
    /// The prescribed fields, sorted by particle: (particle, field, which
    /// entry of `Problem::prescribed` and its factor there, the axes).
    order: Vec<(usize, crate::boundary::Field, (usize, f64), u8)>,
    /// The prescribed fields of the step being taken, in the order of `order`.
    constraints: Vec<Constraint>,
    /// The value of each entry of `Problem::prescribed` at the step's end.
    prescribed_next: Vec<f64>,
    /// The next state at the real particles.
    next: State<D>,
    /// The material rates of the state stepped and of the next.
    rates: KeptRates,
    /// How idle workers wait for a parallel step's last tasks.
    waiting: Waiting,
}

impl<const D: usize> TaylorScheme<D>
where
    Dim<D>: Dimension<D>,
{
    /// The scheme of `problem` with the corrected stencils from the real to
    /// the virtual particles and back.
    pub fn new(
        problem: Problem<D>,
        (real_to_virtual, virtual_to_real): (Stencils<D>, Stencils<D>),
    ) -> Self {
        let nr = virtual_to_real.len();
        let blocks = blocks(nr, problem.block_len, &real_to_virtual, &virtual_to_real);
        let scratch_len = blocks.iter().fold((0, 0), |(v, r), b| {
            (v.max(b.virtuals.len()), r.max(b.reals.len()))
        });
        let inelastic = problem.material.is_inelastic();
        let mut order: Vec<_> = problem
            .prescribed
            .iter()
            .enumerate()
            .flat_map(|(k, p)| {
                p.particles
                    .iter()
                    .zip(&p.axes)
                    .zip(&p.scale)
                    .map(move |((&i, &axes), &scale)| (i, p.field, (k, scale), axes))
            })
            .collect();
        order.sort_by_key(|&(i, _, _, _)| i);
        let rates = KeptRates::new::<D>(nr, blocks.len(), inelastic);
        let work = Work {
            scratch: vec![Scratch::new::<D>(inelastic, scratch_len)],
            blocks,
            scratch_len,
            constraints: Vec::with_capacity(order.len()),
            prescribed_next: Vec::with_capacity(problem.prescribed.len()),
            order,
            next: State::zeros(nr),
            rates,
            waiting: Waiting::default(),
        };
        Self {
            problem,
            real_to_virtual,
            virtual_to_real,
            work,
        }
    }

    /// How idle workers wait for the last tasks of a parallel step (they
    /// sleep unless asked to spin).
    pub fn set_waiting(&mut self, waiting: Waiting) {
        self.work.waiting = waiting;
    }

    /// The problem: time step, material, prescribed fields.
    pub fn problem(&self) -> &Problem<D> {
        &self.problem
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.problem.dt
    }

    /// The stencils from the real to the virtual particles.
    pub fn real_to_virtual(&self) -> &Stencils<D> {
        &self.real_to_virtual
    }

    /// The stencils from the virtual to the real particles.
    pub fn virtual_to_real(&self) -> &Stencils<D> {
        &self.virtual_to_real
    }

    /// Bytes of the work arrays: the next state, and the scratch of one worker
    /// per thread of the current pool.
    pub fn work_bytes(&self) -> usize {
        let w = &self.work;
        let workers = rayon::current_num_threads().max(w.scratch.len());
        w.next.heap_bytes()
            + w.rates.now.heap_bytes()
            + w.rates.next.heap_bytes()
            + workers * w.scratch[0].bytes()
            + w.blocks.capacity() * std::mem::size_of::<Block>()
    }

    /// Advances `state` by one step, or leaves it untouched and says why not.
    pub fn step(&mut self, state: &mut State<D>) -> Result<StepInfo<D>, SchemeError> {
        self.step_observed(state, None::<&Unobserved>)
            .map(|(info, _)| info)
    }

    /// As [`TaylorScheme::step`], with `observer` watching each block of the
    /// new state as the step writes it; its summary of the whole new state.
    pub fn step_observed<O: Observer<D>>(
        &mut self,
        state: &mut State<D>,
        observer: Option<&O>,
    ) -> Result<(StepInfo<D>, Option<O::Summary>), SchemeError> {
        // Zones dispatch each point's model by a match; one model is
        // compiled for, and for a linear flow where N = 1.
        if let Some(zones) = self.problem.zones.clone() {
            return self.step_with::<true, _, O>(&*zones, state, observer);
        }
        match self.problem.material.clone() {
            Material::Elastic(m) => self.step_with::<false, _, O>(&m, state, observer),
            Material::Viscoplastic(m) => match Linear::of(m) {
                Some(linear) => self.step_with::<true, _, O>(&linear, state, observer),
                None => self.step_with::<true, _, O>(&m, state, observer),
            },
            Material::ViscoplasticDamage(m) => match Linear::of(m) {
                Some(linear) => self.step_with::<true, _, O>(&linear, state, observer),
                None => self.step_with::<true, _, O>(&m, state, observer),
            },
        }
    }

    /// The prescribed fields over the step from `state` to t_next.
    fn constrain(&mut self, state: &State<D>, t_next: f64) {
        let dt = self.problem.dt;
        let next = &mut self.work.prescribed_next;
        next.clear();
        next.extend(
            self.problem
                .prescribed
                .iter()
                .map(|p| p.history.value(t_next)),
        );
        let constraints = &mut self.work.constraints;
        constraints.clear();
        constraints.extend(self.work.order.iter().map(|&(i, field, (k, scale), axes)| {
            let now = field_value(state, field, i);
            let next = next[k] * scale;
            Constraint {
                particle: i,
                field,
                centred: 0.5 * (now + next),
                next,
                rate: (next - now) / dt,
                axes,
            }
        }));
    }

    /// One step with the model `material` (that of the body), block by block:
    /// on the calling thread for short bodies or a pool of one thread, else in
    /// tasks of a few blocks on the caller's rayon pool.
    fn step_with<const INELASTIC: bool, Z: Models, O: Observer<D>>(
        &mut self,
        material: &Z,
        state: &mut State<D>,
        observer: Option<&O>,
    ) -> Result<(StepInfo<D>, Option<O::Summary>), SchemeError> {
        let t_next = (state.step + 1) as f64 * self.problem.dt;
        self.constrain(state, t_next);
        let Work {
            blocks,
            scratch_len,
            scratch,
            next,
            constraints,
            rates,
            waiting,
            ..
        } = &mut self.work;
        let waiting = *waiting;
        if INELASTIC {
            rates.of(material, state, blocks);
        }
        let KeptRates {
            now: rates_now,
            next: rates_next,
            ..
        } = rates;
        let len = self.problem.block_len;
        let context = StepContext {
            dt: self.problem.dt,
            block_len: len,
            horizon: self.problem.source.horizon(self.problem.dt),
            material,
            balance: &self.problem.balance,
            real_to_virtual: &self.real_to_virtual,
            virtual_to_real: &self.virtual_to_real,
            state,
            rates: rates_now,
            constraints,
            bounds: self.problem.bounds,
            traction_rates: self.problem.traction_rates,
            observer,
        };
        let (n, threads) = (state.len(), rayon::current_num_threads());
        let outcome = if n >= PARALLEL_MIN && threads > 1 {
            while scratch.len() < threads {
                scratch.push(Scratch::new::<D>(INELASTIC, *scratch_len));
            }
            let outs = cut(next, rates_next, len).collect();
            advance_in_tasks::<D, INELASTIC, Z, O>(&context, blocks, outs, scratch, waiting)
        } else {
            // Block after block, with no vectors: a short body's step allocates nothing.
            cut(next, rates_next, len)
                .zip(blocks.iter())
                .map(|(mut out, block)| {
                    advance::<D, INELASTIC, Z, O>(&context, block, &mut scratch[0], &mut out)
                })
                .reduce(Outcome::then::<D, O>)
        }
        .unwrap_or(Outcome {
            finite: true,
            failures: false,
            summary: Default::default(),
        });
        let newly_failed = if INELASTIC && outcome.failures {
            Failed::newly(state, next)
        } else {
            Vec::new()
        };
        let suspect = !outcome.finite;
        // The hourglass control changes the velocities after the blocks
        // were watched: the observer then makes its own pass.
        let summary = observer
            .filter(|_| self.problem.hourglass.is_none())
            .map(|_| outcome.summary);
        let info = end_step(&self.problem, (state, next, t_next), suspect, newly_failed)?;
        self.work.rates.advance(state.revision);
        Ok((info, summary))
    }
}

/// [`advance`] of every block into its part of `outs`, in parallel tasks of
/// [`TASK_LEN`] particles on the current pool, each worker with a scratch of
/// its own; the outcomes reduced in the order of the blocks, so that the
/// result does not depend on which worker ran which task.
fn advance_in_tasks<const D: usize, const INELASTIC: bool, Z: Models, O: Observer<D>>(
    context: &StepContext<'_, D, Z, O>,
    blocks: &[Block],
    mut outs: Vec<Out<'_, D>>,
    scratch: &mut [Scratch],
    waiting: Waiting,
) -> Option<Outcome<O::Summary>>
where
    Dim<D>: Dimension<D>,
{
    let mut outcomes = vec![Outcome::<O::Summary>::default(); blocks.len()];
    // One scratch per worker, found by the worker's index in the pool; the
    // lock is never contended, it only proves that to the compiler.
    let slots: Vec<Mutex<&mut Scratch>> = scratch.iter_mut().map(Mutex::new).collect();
    let slots = &slots;
    let per_task = (TASK_LEN / context.block_len).max(1);
    let tasks = outs
        .chunks_mut(per_task)
        .zip(blocks.chunks(per_task))
        .zip(outcomes.chunks_mut(per_task));
    run_tasks(
        waiting,
        tasks.map(|((outs, blocks), outcomes)| {
            move || {
                let worker = rayon::current_thread_index().unwrap_or(0) % slots.len();
                let mut scratch = slots[worker].lock().unwrap_or_else(PoisonError::into_inner);
                for ((out, block), outcome) in outs.iter_mut().zip(blocks).zip(outcomes) {
                    *outcome = advance::<D, INELASTIC, Z, O>(context, block, &mut scratch, out);
                }
            }
        }),
    );
    outcomes.into_iter().reduce(Outcome::then::<D, O>)
}

/// `next` and its rates `rates` cut into the blocks' parts of `len`, in order.
fn cut<'a, const D: usize>(
    next: &'a mut State<D>,
    rates: &'a mut MaterialRates,
    len: usize,
) -> impl Iterator<Item = Out<'a, D>>
where
    Dim<D>: Dimension<D>,
{
    use crate::dimension::Components;
    let State {
        velocity,
        stress,
        strain,
        kappa,
        damage,
        failed,
        ..
    } = next;
    let blocks = kappa.len().div_ceil(len);
    let mut v: [_; D] = {
        let mut arrays = velocity.iter_mut();
        std::array::from_fn(|_| arrays.next().expect("D components").chunks_mut(len))
    };
    let mut s = {
        let mut arrays = stress.iter_mut();
        PerStress::<D, _>::from_fn(|_| arrays.next().expect("a component").chunks_mut(len))
    };
    let mut e = {
        let mut arrays = strain.iter_mut();
        PerStrain::<D, _>::from_fn(|_| arrays.next().expect("a component").chunks_mut(len))
    };
    // The kept rates of an elastic body are empty.
    let mut source = {
        let mut arrays = rates.source.iter_mut();
        PerStress::<D, _>::from_fn(|_| arrays.next().map(|a| a.chunks_mut(len)))
    };
    let mut kappa = kappa.chunks_mut(len);
    let mut damage = damage.chunks_mut(len);
    let mut failed = failed.chunks_mut(len);
    let mut kappa_rate = rates.kappa.chunks_mut(len);
    let mut active = rates.active.iter_mut();
    let mut pristine = rates.pristine.iter_mut();
    (0..blocks).map(move |_| Out {
        velocity: std::array::from_fn(|a| v[a].next().expect("a block")),
        stress: PerStress::<D, &mut [f64]>::from_fn(|c| s[c].next().expect("a block")),
        strain: PerStrain::<D, &mut [f64]>::from_fn(|c| e[c].next().expect("a block")),
        kappa: kappa.next().expect("a block"),
        damage: damage.next().expect("a block"),
        failed: failed.next().expect("a block"),
        source: PerStress::<D, &mut [f64]>::from_fn(|c| {
            source[c]
                .as_mut()
                .and_then(|s| s.next())
                .unwrap_or_default()
        }),
        kappa_rate: kappa_rate.next().unwrap_or_default(),
        active: active.next().expect("a range per block"),
        pristine: pristine.next().expect("a flag per block"),
    })
}
