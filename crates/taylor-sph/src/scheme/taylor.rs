//! The two-step Taylor scheme of the paper (eq. 16-23) with the corrected SPH
//! space discretisation (eq. 33-34), for the 1D bar
//!
//!   sigma_t - E (1 - D) v_x = S_sigma,   v_t - sigma_x / rho = 0   (eq. 12-14).
//!
//! First step (eq. 19, 33), at the virtual particles:
//!   U^{n+1/2} = U^n + dt/2 (S - A U_x)^n,
//! with U^n, S^n and U_x^n interpolated from the real particles (eq. 27, 31).
//!
//! Second step (eq. 23, 34), at the real particles:
//!   U^{n+1} = U^n + dt (S^{n+1/2} + A^n U_x^n - A^{n+1/2} U_x^n - A^n U_x^{n+1/2}),
//! with the half-step fields interpolated from the virtual particles.
//!
//! Only the row of sigma carries a varying coefficient, -E (1 - D); the row of v
//! has the constant -1/rho, so its A^n - A^{n+1/2} term vanishes. The internal
//! variables follow the same two steps: kappa^{n+1/2} = kappa^n + dt/2 kappa_dot^n
//! and kappa^{n+1} = kappa^n + dt kappa_dot^{n+1/2}, eps likewise with v_x; the
//! damage is D(kappa) (eq. 9) at each stage.
//!
//! A step is fused over blocks of real particles: a block gathers, at the
//! virtual particles its real particles read, the fields at t^n and takes the
//! half step there, then gathers those at its real particles and takes the full
//! step, so that nothing at the virtual particles leaves the core's cache. Each
//! gather and each pointwise update is a plain loop over a block. The virtual
//! particles next to a block's edges are computed by both neighbouring blocks,
//! from the same data: the result does not depend on the blocks, nor on the
//! threads that run them.

use super::gather::{value_and_gradient, values};
use crate::boundary::{Boundary, Prescribed};
use crate::energy::{part_totals, Totals, Weights};
use crate::material::{Material, Model};
use crate::operators::Stencils;
use crate::parallel::run_tasks;
use crate::state::BarState;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::{Mutex, PoisonError};
use thiserror::Error;

/// Below this many real particles a step runs on the calling thread: its work
/// is then shorter than handing it to other threads. From 2^14 particles two
/// threads take a step 1.5-1.7 times as fast as one, at 2^13 1.1-1.4 times
/// (`docs/performance.md`).
pub(crate) const PARALLEL_MIN: usize = 1 << 14;
/// Particles per parallel task of the divergence check.
const CHUNK: usize = 1 << 12;
/// Real particles per block of the fused step: a block's fields at its virtual
/// particles (up to 13 arrays of about BLOCK values) stay in the core's cache.
pub(crate) const BLOCK: usize = 1024;
/// Blocks per parallel task of a step: a step is cut into many tasks, so that
/// a worker that is done takes over blocks of one that is behind; with a few
/// large tasks a worker slowed by the machine held up every step
/// (`docs/performance.md`).
const BLOCKS_PER_TASK: usize = 4;

/// What one step did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepInfo {
    /// Steps taken after this one.
    pub step: u64,
    /// Time reached (s).
    pub time: f64,
    /// Real particles that failed during this step.
    pub failed: Vec<Failed>,
}

/// A real particle that failed in a step, with its stress and damage before it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failed {
    pub index: usize,
    pub sigma_before: f64,
    pub damage_before: f64,
}

impl Failed {
    /// Particle `index` of `before`, the state before the step in which it failed.
    pub fn of(before: &BarState, index: usize) -> Self {
        Self {
            index,
            sigma_before: before.sigma[index],
            damage_before: before.damage[index],
        }
    }
}

/// Why a step failed. The state passed to [`TaylorScheme::step`] is left as it
/// was before the step: the last good state.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SchemeError {
    /// A value became non-finite or ran away (beyond `bound`).
    #[error(
        "the solution diverged at step {step} (t = {time:.6e} s): {quantity} = {value:.6e} at x = {x:.6e} m \
         exceeds {bound:.3e}; the last finite state is at t = {last_time:.6e} s"
    )]
    Diverged {
        step: u64,
        time: f64,
        last_time: f64,
        x: f64,
        quantity: &'static str,
        value: f64,
        bound: f64,
    },
}

/// The scheme for one bar: operators, parameters and work arrays. It holds no
/// state of the bar between steps.
#[derive(Debug, Clone)]
pub struct TaylorScheme {
    dt: f64,
    material: Material,
    left: Boundary,
    right: Boundary,
    positions: Vec<f64>,
    real_to_virtual: Stencils<1>,
    virtual_to_real: Stencils<1>,
    /// Largest |sigma| and |v| that count as finite results.
    bounds: (f64, f64),
    work: Work,
}

/// A block of real particles advanced together, with the virtual particles
/// its second step reads and the real particles their first step reads.
#[derive(Debug, Clone, PartialEq)]
struct Block {
    reals: Range<usize>,
    virtuals: Range<usize>,
    sources: Range<usize>,
    /// The reach of the first and of the second step's stencils ([`extent`]).
    reach: [Reach; 2],
}

/// Target i of a block reads only sources in [i - behind, i + ahead].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Reach {
    behind: isize,
    ahead: isize,
}

/// The work arrays of one worker, reused block after block, step after step
/// (the inelastic ones empty for an elastic bar).
#[derive(Debug, Clone, Default)]
struct Scratch {
    /// At the block's sources, the rates at t^n: S_sigma and kappa_dot.
    source_now: Vec<f64>,
    kappa_rate_now: Vec<f64>,
    /// At its virtual particles: U^n and U_x^n interpolated (eq. 33; dv is also
    /// the v_x^n of the A^n - A^{n+1/2} term), D^n, kappa^n and the rates at t^n
    /// interpolated, and the half-step fields.
    sigma: Vec<f64>,
    v: Vec<f64>,
    dsigma: Vec<f64>,
    dv: Vec<f64>,
    damage: Vec<f64>,
    kappa: Vec<f64>,
    source: Vec<f64>,
    kappa_rate: Vec<f64>,
    sigma_half: Vec<f64>,
    v_half: Vec<f64>,
    damage_half: Vec<f64>,
    source_half: Vec<f64>,
    kappa_rate_half: Vec<f64>,
    /// At its real particles, the half-step fields interpolated (eq. 34).
    at_real: AtReal,
    /// Which points of a pass are quiet, at rest (`Model::at_rest`) and not
    /// failed: 1, else 0.
    rest: Vec<u8>,
}

/// The gathers of the second step at a block's real particles.
#[derive(Debug, Clone, Default)]
struct AtReal {
    sigma: Vec<f64>,
    v: Vec<f64>,
    dsigma: Vec<f64>,
    dv: Vec<f64>,
    dv_now: Vec<f64>,
    damage: Vec<f64>,
    source: Vec<f64>,
    kappa_rate: Vec<f64>,
}

impl Scratch {
    fn new(inelastic: bool, (sources, virtuals, reals): (usize, usize, usize)) -> Self {
        let some = |n: usize| vec![0.0; if inelastic { n } else { 0 }];
        Self {
            source_now: some(sources),
            kappa_rate_now: some(sources),
            sigma: vec![0.0; virtuals],
            v: vec![0.0; virtuals],
            dsigma: vec![0.0; virtuals],
            dv: vec![0.0; virtuals],
            damage: some(virtuals),
            kappa: some(virtuals),
            source: some(virtuals),
            kappa_rate: some(virtuals),
            sigma_half: vec![0.0; virtuals],
            v_half: vec![0.0; virtuals],
            damage_half: some(virtuals),
            source_half: some(virtuals),
            kappa_rate_half: some(virtuals),
            at_real: AtReal {
                sigma: vec![0.0; reals],
                v: vec![0.0; reals],
                dsigma: vec![0.0; reals],
                dv: vec![0.0; reals],
                dv_now: some(reals),
                damage: some(reals),
                source: some(reals),
                kappa_rate: some(reals),
            },
            rest: vec![
                0;
                if inelastic {
                    sources.max(virtuals).max(reals)
                } else {
                    0
                }
            ],
        }
    }

    fn bytes(&self) -> usize {
        let r = &self.at_real;
        [
            &self.source_now,
            &self.kappa_rate_now,
            &self.sigma,
            &self.v,
            &self.dsigma,
            &self.dv,
            &self.damage,
            &self.kappa,
            &self.source,
            &self.kappa_rate,
            &self.sigma_half,
            &self.v_half,
            &self.damage_half,
            &self.source_half,
            &self.kappa_rate_half,
            &r.sigma,
            &r.v,
            &r.dsigma,
            &r.dv,
            &r.dv_now,
            &r.damage,
            &r.source,
            &r.kappa_rate,
        ]
        .iter()
        .map(|a| a.capacity() * 8)
        .sum::<usize>()
            + self.rest.capacity()
    }
}

/// What the checks of one block found in its new values.
#[derive(Debug, Clone, Copy, Default)]
struct Outcome {
    /// All finite and within bounds.
    finite: bool,
    /// A particle failed in this step.
    failures: bool,
    /// The energy account's totals of the block's new state, when asked for.
    totals: Totals,
}

/// Work arrays of the steps, allocated once.
#[derive(Debug, Clone)]
struct Work {
    blocks: Vec<Block>,
    /// The longest source, virtual and real ranges of a block.
    scratch_len: (usize, usize, usize),
    /// One per worker.
    scratch: Vec<Scratch>,
    outcomes: Vec<Outcome>,
    /// The next state at the real particles.
    next: BarState,
}

/// The next state of one block's real particles.
struct Out<'a> {
    sigma: &'a mut [f64],
    v: &'a mut [f64],
    eps: &'a mut [f64],
    kappa: &'a mut [f64],
    damage: &'a mut [f64],
    failed: &'a mut [bool],
}

impl Out<'_> {
    /// The part `range` of this block's next state.
    fn part(&mut self, range: Range<usize>) -> Out<'_> {
        Out {
            sigma: &mut self.sigma[range.clone()],
            v: &mut self.v[range.clone()],
            eps: &mut self.eps[range.clone()],
            kappa: &mut self.kappa[range.clone()],
            damage: &mut self.damage[range.clone()],
            failed: &mut self.failed[range],
        }
    }
}

/// `next` cut into the blocks' parts.
fn cut(next: &mut BarState) -> impl Iterator<Item = Out<'_>> {
    let BarState {
        sigma,
        velocity,
        eps,
        kappa,
        damage,
        failed,
        ..
    } = next;
    sigma
        .chunks_mut(BLOCK)
        .zip(velocity.chunks_mut(BLOCK))
        .zip(eps.chunks_mut(BLOCK))
        .zip(kappa.chunks_mut(BLOCK))
        .zip(damage.chunks_mut(BLOCK))
        .zip(failed.chunks_mut(BLOCK))
        .map(|(((((sigma, v), eps), kappa), damage), failed)| Out {
            sigma,
            v,
            eps,
            kappa,
            damage,
            failed,
        })
}

/// Whether a chunk of up to eight points of a mask of [`Scratch::rest`] is
/// all at rest; eight at a time for a whole chunk.
fn all_at_rest(chunk: &[u8]) -> bool {
    match <[u8; 8]>::try_from(chunk) {
        Ok(eight) => u64::from_ne_bytes(eight) == u64::from_ne_bytes([1; 8]),
        Err(_) => chunk.iter().all(|&r| r == 1),
    }
}

/// Calls `f(k)` for every k of `range` with `rest[k] == 0`, in order, skipping
/// eight points at rest at a time.
fn for_each_moving(rest: &[u8], range: Range<usize>, mut f: impl FnMut(usize)) {
    for (c, chunk) in rest[range.clone()].chunks(8).enumerate() {
        if !all_at_rest(chunk) {
            for (j, &r) in chunk.iter().enumerate() {
                if r == 0 {
                    f(range.start + 8 * c + j);
                }
            }
        }
    }
}

/// Mask bytes compared at once where [`moving_range`] skips points at rest.
const WIDE: usize = 64;

/// The smallest range that holds every k with `rest[k] == 0` (empty at 0 if
/// none). From each end it skips [`WIDE`] points at rest at a time (a block
/// is mostly at rest), then looks point by point.
fn moving_range(rest: &[u8]) -> Range<usize> {
    let wide_at_rest = |c: &&[u8; WIDE]| **c == [1; WIDE];
    let is_moving = |&r: &u8| r == 0;
    let ahead = WIDE * rest.as_chunks().0.iter().take_while(wide_at_rest).count();
    let Some(first) = rest[ahead..].iter().position(is_moving) else {
        return 0..0;
    };
    let behind = WIDE
        * rest
            .as_rchunks()
            .1
            .iter()
            .rev()
            .take_while(wide_at_rest)
            .count();
    // The first moving point lies before the chunks at rest at the end.
    let last = rest[..rest.len() - behind]
        .iter()
        .rposition(is_moving)
        .unwrap_or(ahead + first);
    ahead + first..last + 1
}

/// The smallest range that holds both `a` and `b`; `a` if `b` is empty.
fn hull(a: Range<usize>, b: Range<usize>) -> Range<usize> {
    match (a.is_empty(), b.is_empty()) {
        (_, true) => a,
        (true, false) => b,
        _ => a.start.min(b.start)..a.end.max(b.end),
    }
}

/// The targets of `targets` whose stencils (of reach `reach`) may read a source
/// of `sources`, as a range (empty at `targets.start` if none).
fn reading(sources: Range<usize>, reach: Reach, targets: Range<usize>) -> Range<usize> {
    if sources.is_empty() || reach.behind == isize::MIN {
        return targets.start..targets.start;
    }
    let clamp = |x: isize| (x.max(targets.start as isize) as usize).min(targets.end);
    let lo = clamp(sources.start as isize - reach.ahead);
    let hi = clamp(sources.end as isize + reach.behind);
    lo..hi.max(lo)
}

/// The smallest range of sources that holds every neighbour of `targets`
/// (`0..0` if none), and how far their stencils reach (the [`Reach`] of the
/// block), from one walk over the stencils.
fn extent(stencils: &Stencils<1>, targets: Range<usize>) -> (Range<usize>, Reach) {
    let (mut lo, mut hi) = (usize::MAX, 0);
    let (mut behind, mut ahead) = (isize::MIN, isize::MIN);
    for i in targets {
        stencils.for_each_neighbour(i, |j, _, _| {
            lo = lo.min(j);
            hi = hi.max(j + 1);
            let d = j as isize - i as isize;
            behind = behind.max(-d);
            ahead = ahead.max(d);
        });
    }
    let span = if lo < hi { lo..hi } else { 0..0 };
    (span, Reach { behind, ahead })
}

/// The blocks of `nr` real particles.
fn blocks(nr: usize, real_to_virtual: &Stencils<1>, virtual_to_real: &Stencils<1>) -> Vec<Block> {
    (0..nr)
        .step_by(BLOCK)
        .map(|a| {
            let reals = a..(a + BLOCK).min(nr);
            let (virtuals, second) = extent(virtual_to_real, reals.clone());
            let (sources, first) = extent(real_to_virtual, virtuals.clone());
            Block {
                reals,
                virtuals,
                sources,
                reach: [first, second],
            }
        })
        .collect()
}

/// What every block of one step reads.
struct StepContext<'a, M> {
    dt: f64,
    rho: f64,
    inv_rho: f64,
    e: f64,
    material: &'a M,
    real_to_virtual: &'a Stencils<1>,
    virtual_to_real: &'a Stencils<1>,
    state: &'a BarState,
    /// For each end: its real particle, its prescribed unknown, and that
    /// unknown's value centred over the step and at t^{n+1}.
    ends: [(usize, Prescribed, f64, f64); 2],
    bounds: (f64, f64),
    /// The quadrature weights of the real particles, if the step is to take
    /// the energy account's totals of the new state ([`Outcome::totals`]).
    weights: Option<Weights<'a>>,
}

/// Both steps for the real particles of `block`, into `out`. `INELASTIC =
/// false` leaves out the source, the damage and the internal variables, which
/// vanish for the elastic material; the arithmetic of the rest is the same, so
/// an inelastic bar below its yield stress gives the elastic bits.
///
/// Compiled also for x86-64 with AVX2 and chosen at run time where the
/// processor has it: the plain loops then run four lanes wide. Rust never fuses
/// a multiply and an add, so both versions give the same bits. The pointwise
/// updates read up to nine arrays at one index: index loops over slices of the
/// block's length read more plainly than nine-way zips.
#[multiversion::multiversion(targets("x86_64+avx2"))]
#[allow(clippy::needless_range_loop)]
fn advance<const INELASTIC: bool, M: Model>(
    context: &StepContext<'_, M>,
    block: &Block,
    scratch: &mut Scratch,
    out: &mut Out<'_>,
) -> Outcome {
    let StepContext {
        dt,
        inv_rho,
        e,
        material,
        state,
        ..
    } = *context;
    let sources = block.sources.clone();
    let (s0, ns) = (sources.start, sources.len());
    let (v0, nv) = (block.virtuals.start, block.virtuals.len());
    let (a, nr) = (block.reals.start, block.reals.len());
    let rv = context.real_to_virtual;
    let vr = context.virtual_to_real;
    let half_dt = 0.5 * dt;

    // First step, eq. 19 and 33: U^{n+1/2} at the virtual particles.
    let virtuals = block.virtuals.clone();
    let (sigma, v) = (&mut scratch.sigma[..nv], &mut scratch.v[..nv]);
    let (dsigma, dv) = (&mut scratch.dsigma[..nv], &mut scratch.dv[..nv]);
    value_and_gradient(
        rv,
        virtuals.clone(),
        s0,
        &state.sigma[sources.clone()],
        sigma,
        dsigma,
    );
    value_and_gradient(
        rv,
        virtuals.clone(),
        s0,
        &state.velocity[sources.clone()],
        v,
        dv,
    );
    let (sigma_half, v_half) = (&mut scratch.sigma_half[..nv], &mut scratch.v_half[..nv]);
    // The sources that are not quiet at t^n, and the virtual particles not
    // quiet at the half step (local indices).
    let (active, moving_half) = if INELASTIC {
        // Rates at t^n at the sources (zero where failed).
        let (source_now, kappa_rate_now) = (
            &mut scratch.source_now[..ns],
            &mut scratch.kappa_rate_now[..ns],
        );
        // In two plain loops: the quiet points (at rest, not failed) have no
        // rates and no damage; the few others call the model, but for the
        // failed ones (no rates).
        let rest = &mut scratch.rest[..ns];
        let (sigma_s, kappa_s) = (&state.sigma[sources.clone()], &state.kappa[sources.clone()]);
        let (damage_s, failed_s) = (
            &state.damage[sources.clone()],
            &state.failed[sources.clone()],
        );
        for m in 0..ns {
            rest[m] =
                u8::from(!failed_s[m] & material.at_rest(sigma_s[m], kappa_s[m], damage_s[m]));
            source_now[m] = 0.0;
            kappa_rate_now[m] = 0.0;
        }
        let active = moving_range(rest);
        for_each_moving(rest, active.clone(), |m| {
            if !failed_s[m] {
                let r = material.rates(sigma_s[m], kappa_s[m], damage_s[m]);
                (source_now[m], kappa_rate_now[m]) = (r.sigma, r.kappa);
            }
        });
        // The sources that are not quiet, and the virtual particles that may
        // read them; elsewhere the damage and the rates gather zeros, and a
        // gather of zeros, which starts from +0, is +0.
        let active = s0 + active.start..s0 + active.end;
        let near = reading(active.clone(), block.reach[0], virtuals.clone());
        let near_local = near.start - v0..near.end - v0;
        let kappa = &mut scratch.kappa[..nv];
        values(rv, virtuals.clone(), s0, [kappa_s], [&mut *kappa]);
        let damage = &mut scratch.damage[..nv];
        let source = &mut scratch.source[..nv];
        let kappa_rate = &mut scratch.kappa_rate[..nv];
        damage[..near_local.start].fill(0.0);
        damage[near_local.end..].fill(0.0);
        values(
            rv,
            near,
            s0,
            [damage_s, source_now, kappa_rate_now],
            [
                &mut damage[near_local.clone()],
                &mut source[near_local.clone()],
                &mut kappa_rate[near_local.clone()],
            ],
        );
        let damage_half = &mut scratch.damage_half[..nv];
        let source_half = &mut scratch.source_half[..nv];
        let kappa_rate_half = &mut scratch.kappa_rate_half[..nv];
        // kappa becomes kappa^{n+1/2}.
        let rest = &mut scratch.rest[..nv];
        // Over `near`, then, with the zeros gathered there, outside it.
        for (range, near) in [
            (near_local.clone(), true),
            (0..near_local.start, false),
            (near_local.end..nv, false),
        ] {
            let (sigma, v, dsigma, dv) = (
                &sigma[range.clone()],
                &v[range.clone()],
                &dsigma[range.clone()],
                &dv[range.clone()],
            );
            let (sigma_half, v_half, kappa, rest) = (
                &mut sigma_half[range.clone()],
                &mut v_half[range.clone()],
                &mut kappa[range.clone()],
                &mut rest[range.clone()],
            );
            let (damage_half, source_half, kappa_rate_half) = (
                &mut damage_half[range.clone()],
                &mut source_half[range.clone()],
                &mut kappa_rate_half[range.clone()],
            );
            if near {
                let (damage, source, kappa_rate) = (
                    &damage[range.clone()],
                    &source[range.clone()],
                    &kappa_rate[range.clone()],
                );
                for k in 0..range.len() {
                    sigma_half[k] =
                        sigma[k] + half_dt * (source[k] + e * (1.0 - damage[k]) * dv[k]);
                    v_half[k] = v[k] + half_dt * inv_rho * dsigma[k];
                    kappa[k] += half_dt * kappa_rate[k];
                    // At rest D(kappa) = 0 and the rates vanish.
                    rest[k] = u8::from(material.at_rest(sigma_half[k], kappa[k], damage[k]));
                    damage_half[k] = 0.0f64.max(damage[k]).min(1.0);
                    source_half[k] = 0.0;
                    kappa_rate_half[k] = 0.0;
                }
            } else {
                // kappa + 0 is kappa: a gather is never -0.
                for k in 0..range.len() {
                    sigma_half[k] = sigma[k] + half_dt * (0.0 + e * dv[k]);
                    v_half[k] = v[k] + half_dt * inv_rho * dsigma[k];
                    rest[k] = u8::from(material.at_rest(sigma_half[k], kappa[k], 0.0));
                    damage_half[k] = 0.0;
                    source_half[k] = 0.0;
                    kappa_rate_half[k] = 0.0;
                }
            }
        }
        let moving_half = moving_range(rest);
        for_each_moving(rest, moving_half.clone(), |k| {
            let d = material.damage(kappa[k]).max(damage[k]).min(1.0);
            let r = if material.has_failed(kappa[k], d) {
                Default::default()
            } else {
                material.rates(sigma_half[k], kappa[k], d)
            };
            damage_half[k] = d;
            source_half[k] = r.sigma;
            kappa_rate_half[k] = r.kappa;
        });
        (active, moving_half)
    } else {
        for k in 0..nv {
            sigma_half[k] = sigma[k] + half_dt * (e * dv[k]);
            v_half[k] = v[k] + half_dt * inv_rho * dsigma[k];
        }
        (0..0, 0..0)
    };

    // Second step, eq. 23 and 34: U^{n+1} at the real particles.
    let reals = block.reals.clone();
    let r = &mut scratch.at_real;
    let (sigma_self, v_self) = (&mut r.sigma[..nr], &mut r.v[..nr]);
    let (dsigma_half, dv_half) = (&mut r.dsigma[..nr], &mut r.dv[..nr]);
    value_and_gradient(vr, reals.clone(), v0, sigma_half, sigma_self, dsigma_half);
    value_and_gradient(vr, reals.clone(), v0, v_half, v_self, dv_half);
    // At an end, the prescribed unknown's self-value in its gradient is its
    // value centred over the step.
    for &(i, which, centred, _) in &context.ends {
        if reals.contains(&i) {
            let (mut ds, mut dvv) = (0.0, 0.0);
            let s = vr.for_each_neighbour(i, |j, _, g| {
                ds += g[0] * sigma_half[j - v0];
                dvv += g[0] * v_half[j - v0];
            })[0];
            let m = i - a;
            match which {
                Prescribed::Stress => sigma_self[m] = centred,
                Prescribed::Velocity => v_self[m] = centred,
            }
            dsigma_half[m] = ds + s * sigma_self[m];
            dv_half[m] = dvv + s * v_self[m];
        }
    }
    let now = (
        &state.sigma[reals.clone()],
        &state.velocity[reals.clone()],
        &state.eps[reals.clone()],
    );
    for m in 0..nr {
        out.v[m] = now.1[m] + dt * inv_rho * dsigma_half[m];
        out.eps[m] = now.2[m] + dt * dv_half[m];
    }
    if INELASTIC {
        let (dv_now, damage_half) = (&mut r.dv_now[..nr], &mut r.damage[..nr]);
        let (source_half, kappa_rate_half) = (&mut r.source[..nr], &mut r.kappa_rate[..nr]);
        // The real particles that may read a virtual one that is not quiet at
        // the half step, or that were not quiet at t^n themselves (the sources
        // are the real particles); elsewhere the damage and the rates gather
        // zeros, and the modulus term, 0 dv_now, adds a zero.
        let near = reading(
            v0 + moving_half.start..v0 + moving_half.end,
            block.reach[1],
            reals.clone(),
        );
        let near = hull(near, active.start.max(a)..active.end.min(a + nr));
        let near_local = near.start - a..near.end - a;
        values(
            vr,
            near,
            v0,
            [
                &scratch.dv[..nv],
                &scratch.damage_half[..nv],
                &scratch.source_half[..nv],
                &scratch.kappa_rate_half[..nv],
            ],
            [
                &mut dv_now[near_local.clone()],
                &mut damage_half[near_local.clone()],
                &mut source_half[near_local.clone()],
                &mut kappa_rate_half[near_local.clone()],
            ],
        );
        let failed_now = &state.failed[reals.clone()];
        let kappa_now = &state.kappa[reals.clone()];
        let damage_now = &state.damage[reals.clone()];
        // First every particle as if at rest (D(kappa) = 0 and no failure
        // there), then the others: failed ones frozen, the rest through the model.
        let rest = &mut scratch.rest[..nr];
        // Over `near`, then, with the zeros gathered there, outside it.
        for (range, near) in [
            (near_local.clone(), true),
            (0..near_local.start, false),
            (near_local.end..nr, false),
        ] {
            let (sigma_now, dv_half, kappa_now, damage_now, failed_now) = (
                &now.0[range.clone()],
                &dv_half[range.clone()],
                &kappa_now[range.clone()],
                &damage_now[range.clone()],
                &failed_now[range.clone()],
            );
            let rest = &mut rest[range.clone()];
            let out = out.part(range.clone());
            let mut update = |m: usize, sigma: f64, kappa: f64| {
                rest[m] = u8::from(!failed_now[m] & material.at_rest(sigma, kappa, damage_now[m]));
                out.sigma[m] = sigma;
                out.kappa[m] = kappa;
                out.damage[m] = 0.0f64.max(damage_now[m]);
                out.failed[m] = false;
            };
            if near {
                let (dv_now, damage_half) = (&dv_now[range.clone()], &damage_half[range.clone()]);
                let (source_half, kappa_rate_half) =
                    (&source_half[range.clone()], &kappa_rate_half[range.clone()]);
                for m in 0..range.len() {
                    let modulus_now = e * (1.0 - damage_now[m]);
                    let modulus_half = e * (1.0 - damage_half[m]);
                    let sigma = sigma_now[m]
                        + dt * (source_half[m]
                            + (modulus_half - modulus_now) * dv_now[m]
                            + modulus_now * dv_half[m]);
                    update(m, sigma, kappa_now[m] + dt * kappa_rate_half[m]);
                }
            } else {
                for m in 0..range.len() {
                    let modulus_now = e * (1.0 - damage_now[m]);
                    let sigma = sigma_now[m] + dt * (0.0 + modulus_now * dv_half[m]);
                    update(m, sigma, kappa_now[m] + dt * 0.0);
                }
            }
        }
        for_each_moving(rest, moving_range(rest), |m| {
            if failed_now[m] {
                // A failed particle's material state, its strain with it, is frozen.
                out.eps[m] = now.2[m];
                out.sigma[m] = 0.0;
                out.kappa[m] = kappa_now[m];
                out.damage[m] = 1.0;
                out.failed[m] = true;
                return;
            }
            let (sigma, kappa) = (out.sigma[m], out.kappa[m]);
            let damage = material.damage(kappa).max(damage_now[m]);
            let failed = material.fails_within(sigma, kappa, damage, dt);
            out.sigma[m] = if failed { 0.0 } else { sigma };
            out.damage[m] = if failed { 1.0 } else { damage };
            out.failed[m] = failed;
        });
    } else {
        for m in 0..nr {
            out.sigma[m] = now.0[m] + dt * (e * dv_half[m]);
        }
    }

    // The essential conditions at t^{n+1}, as `end_step` sets them again, so
    // that the checks and the totals see the new state as it will be.
    for &(i, which, _, value) in &context.ends {
        if reals.contains(&i) {
            match which {
                Prescribed::Stress => out.sigma[i - a] = value,
                Prescribed::Velocity => out.v[i - a] = value,
            }
        }
    }

    // The checks, and the totals of the energy account, while the block's
    // values are in cache.
    let (sigma_bound, v_bound) = context.bounds;
    // |x| <= bound is false for NaN and for infinities (bound is finite).
    let within =
        |values: &[f64], bound: f64| values.iter().fold(true, |ok, x| ok & (x.abs() <= bound));
    let finite = within(out.sigma, sigma_bound)
        & within(out.v, v_bound)
        & within(out.eps, f64::MAX)
        & (!INELASTIC || within(out.kappa, f64::MAX));
    let failures = INELASTIC
        && out
            .failed
            .iter()
            .zip(&state.failed[reals.clone()])
            .fold(false, |any, (&now, &before)| any | (now & !before));
    let totals = context.weights.map_or_else(Totals::default, |weights| {
        part_totals::<INELASTIC, M>(
            material,
            (context.rho, e),
            a,
            weights,
            (out.v, out.sigma),
            (out.kappa, out.damage, out.failed),
        )
    });
    Outcome {
        finite,
        failures,
        totals,
    }
}

/// Sets the prescribed unknown of each end of `state` to its history at time t.
pub(crate) fn impose_ends(left: &Boundary, right: &Boundary, state: &mut BarState, t: f64) {
    let last = state.sigma.len() - 1;
    for (end, i) in [(left, 0), (right, last)] {
        let value = end.value(t);
        match end.prescribed() {
            Prescribed::Stress => state.sigma[i] = value,
            Prescribed::Velocity => state.velocity[i] = value,
        }
    }
}

/// Ends a step from `state` to `next`, whose fields hold the scheme's results
/// for time `t_next`: sets the essential conditions there, checks for
/// divergence where `suspect` (a scheme that has not checked its values itself
/// passes `true`), and makes `next` the state. On divergence `state` is left as
/// it was.
pub(crate) fn end_step(
    (left, right): (&Boundary, &Boundary),
    (state, next, t_next): (&mut BarState, &mut BarState, f64),
    (positions, bounds): (&[f64], (f64, f64)),
    suspect: bool,
    failed: Vec<Failed>,
) -> Result<StepInfo, SchemeError> {
    impose_ends(left, right, next, t_next);
    let step = state.step + 1;
    if suspect {
        check_finite(next, positions, bounds, (step, t_next), state.time)?;
    }
    next.step = step;
    next.time = t_next;
    std::mem::swap(state, next);
    Ok(StepInfo {
        step,
        time: t_next,
        failed,
    })
}

/// The divergence check of a new state `next` at step `step`, time `time` (from
/// the state at `last_time`): the first value that is non-finite or beyond its bound.
pub(crate) fn check_finite(
    next: &BarState,
    positions: &[f64],
    (sigma_bound, v_bound): (f64, f64),
    (step, time): (u64, f64),
    last_time: f64,
) -> Result<(), SchemeError> {
    for (quantity, values, bound) in [
        ("stress", &next.sigma, sigma_bound),
        ("velocity", &next.velocity, v_bound),
        ("strain", &next.eps, f64::MAX),
        ("kappa", &next.kappa, f64::MAX),
    ] {
        let bad = |x: &f64| !x.is_finite() || x.abs() > bound;
        let any = if values.len() >= PARALLEL_MIN {
            values.par_iter().with_min_len(CHUNK).any(bad)
        } else {
            values.iter().any(bad)
        };
        if any {
            let i = values.iter().position(bad).unwrap_or(0);
            return Err(SchemeError::Diverged {
                step,
                time,
                last_time,
                x: positions[i],
                quantity,
                value: values[i],
                bound,
            });
        }
    }
    Ok(())
}

impl TaylorScheme {
    /// A scheme of time step `dt` for a bar of real-particle `positions` and
    /// `material`, with ends `left` and `right` and the corrected stencils between
    /// the sets; results beyond `bounds` (|sigma|, |v|) count as divergence.
    pub fn new(
        dt: f64,
        material: Material,
        (left, right): (Boundary, Boundary),
        positions: Vec<f64>,
        (real_to_virtual, virtual_to_real): (Stencils<1>, Stencils<1>),
        bounds: (f64, f64),
    ) -> Self {
        let nr = virtual_to_real.len();
        let blocks = blocks(nr, &real_to_virtual, &virtual_to_real);
        let scratch_len = blocks.iter().fold((0, 0, 0), |(s, v, r), b| {
            (
                s.max(b.sources.len()),
                v.max(b.virtuals.len()),
                r.max(b.reals.len()),
            )
        });
        let inelastic = !matches!(material, Material::Elastic(_));
        let work = Work {
            outcomes: vec![Outcome::default(); blocks.len()],
            blocks,
            scratch_len,
            scratch: vec![Scratch::new(inelastic, scratch_len)],
            next: BarState::zeros(nr),
        };
        Self {
            dt,
            material,
            left,
            right,
            positions,
            real_to_virtual,
            virtual_to_real,
            // Finite, so that |x| <= bound also rejects the infinities.
            bounds: (bounds.0.min(f64::MAX), bounds.1.min(f64::MAX)),
            work,
        }
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The stencils from the real to the virtual particles.
    pub fn real_to_virtual(&self) -> &Stencils<1> {
        &self.real_to_virtual
    }

    /// The stencils from the virtual to the real particles.
    pub fn virtual_to_real(&self) -> &Stencils<1> {
        &self.virtual_to_real
    }

    /// Bytes of the work arrays: the next state, and the scratch of one worker
    /// per thread of the current pool.
    pub fn work_bytes(&self) -> usize {
        let w = &self.work;
        let workers = rayon::current_num_threads().max(w.scratch.len());
        w.next.sigma.capacity() * (5 * 8 + 1)
            + workers * w.scratch[0].bytes()
            + w.blocks.capacity() * std::mem::size_of::<Block>()
            + w.outcomes.capacity() * std::mem::size_of::<Outcome>()
    }

    /// Advances `state` by one step, or leaves it untouched and says why not.
    pub fn step(&mut self, state: &mut BarState) -> Result<StepInfo, SchemeError> {
        self.step_maybe_measured(state, None).map(|(info, _)| info)
    }

    /// As [`TaylorScheme::step`], and the energy account's totals of the new
    /// state with the quadrature `weights`, taken block by block as the step
    /// writes it: the bits of `EnergyMeter`'s own pass over the state.
    pub(crate) fn step_measured(
        &mut self,
        state: &mut BarState,
        weights: Weights<'_>,
    ) -> Result<(StepInfo, Totals), SchemeError> {
        self.step_maybe_measured(state, Some(weights))
    }

    fn step_maybe_measured(
        &mut self,
        state: &mut BarState,
        weights: Option<Weights<'_>>,
    ) -> Result<(StepInfo, Totals), SchemeError> {
        match self.material {
            Material::Elastic(m) => self.step_with::<false, _>(&m, state, weights),
            Material::Viscoplastic(m) => self.step_with::<true, _>(&m, state, weights),
            Material::ViscoplasticDamage(m) => self.step_with::<true, _>(&m, state, weights),
        }
    }

    /// One step with the model `material` (that of the bar), block by block: on
    /// the calling thread for short bars or a pool of one thread, else in tasks
    /// of a few blocks on the caller's rayon pool; with the totals of the new
    /// state if `weights` are given (else `Totals::default()`).
    fn step_with<const INELASTIC: bool, M: Model>(
        &mut self,
        material: &M,
        state: &mut BarState,
        weights: Option<Weights<'_>>,
    ) -> Result<(StepInfo, Totals), SchemeError> {
        let dt = self.dt;
        let t_next = (state.step + 1) as f64 * dt;
        let n = state.sigma.len();
        let last = n - 1;
        // Boundary values over the step: the prescribed unknown of each end,
        // centred in time between t^n and t^{n+1} (exact at C = 1, NOTES.md).
        let centred = |end: &Boundary, i: usize| {
            let now = match end.prescribed() {
                Prescribed::Stress => state.sigma[i],
                Prescribed::Velocity => state.velocity[i],
            };
            let next = end.value(t_next);
            (i, end.prescribed(), 0.5 * (now + next), next)
        };
        let context = StepContext {
            dt,
            rho: self.material.density(),
            inv_rho: 1.0 / self.material.density(),
            e: self.material.young_modulus(),
            material,
            real_to_virtual: &self.real_to_virtual,
            virtual_to_real: &self.virtual_to_real,
            state,
            ends: [centred(&self.left, 0), centred(&self.right, last)],
            bounds: self.bounds,
            weights,
        };
        let Work {
            blocks,
            scratch_len,
            scratch,
            outcomes,
            next,
        } = &mut self.work;
        let threads = rayon::current_num_threads();
        if n >= PARALLEL_MIN && threads > 1 {
            while scratch.len() < threads {
                scratch.push(Scratch::new(INELASTIC, *scratch_len));
            }
            // One scratch per worker, found by the worker's index in the pool; the
            // lock is never contended, it only proves that to the compiler.
            let slots: Vec<Mutex<&mut Scratch>> = scratch.iter_mut().map(Mutex::new).collect();
            let mut outs: Vec<Out<'_>> = cut(next).collect();
            let (context, slots) = (&context, &slots);
            run_tasks(
                outs.chunks_mut(BLOCKS_PER_TASK)
                    .zip(blocks.chunks(BLOCKS_PER_TASK))
                    .zip(outcomes.chunks_mut(BLOCKS_PER_TASK))
                    .map(|((outs, blocks), outcomes)| {
                        move || {
                            let worker = rayon::current_thread_index().unwrap_or(0) % slots.len();
                            let mut scratch =
                                slots[worker].lock().unwrap_or_else(PoisonError::into_inner);
                            for ((out, block), outcome) in outs.iter_mut().zip(blocks).zip(outcomes)
                            {
                                *outcome =
                                    advance::<INELASTIC, M>(context, block, &mut scratch, out);
                            }
                        }
                    }),
            );
        } else {
            for ((mut out, block), outcome) in cut(next).zip(blocks.iter()).zip(outcomes.iter_mut())
            {
                *outcome = advance::<INELASTIC, M>(&context, block, &mut scratch[0], &mut out);
            }
        }

        let newly_failed = if INELASTIC && outcomes.iter().any(|o| o.failures) {
            (0..n)
                .filter(|&i| next.failed[i] && !state.failed[i])
                .map(|i| Failed::of(state, i))
                .collect()
        } else {
            Vec::new()
        };
        let suspect = outcomes.iter().any(|o| !o.finite);
        let totals = outcomes.iter().map(|o| o.totals).reduce(Totals::then);
        let info = end_step(
            (&self.left, &self.right),
            (state, next, t_next),
            (&self.positions, self.bounds),
            suspect,
            newly_failed,
        )?;
        Ok((info, totals.unwrap_or_default()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Masks of up to six 64-point chunks, with up to four moving points
        /// anywhere: in whole chunks, in the remainder at either end, none.
        #[test]
        fn the_moving_range_spans_the_first_to_the_last_moving_point(
            len in 0usize..400,
            moving in proptest::collection::vec(0usize..400, 0..5),
        ) {
            let mut rest = vec![1u8; len];
            for &k in moving.iter().filter(|&&k| k < len) {
                rest[k] = 0;
            }
            let first = rest.iter().position(|&r| r == 0);
            let last = rest.iter().rposition(|&r| r == 0);
            let want = match (first, last) {
                (Some(a), Some(b)) => a..b + 1,
                _ => 0..0,
            };
            prop_assert_eq!(moving_range(&rest), want);
        }
    }
}
