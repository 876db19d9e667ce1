//! The first step, eq. 19 and 33: the gathers at a block's virtual particles
//! and the half step there.

use super::model::{any_stiff, dense, half_step_model_dense, or_zero, HalfPoints};
use super::slices::{gather_stress_and_velocity, near_first, parts, parts_mut, Gathered};
use super::{Local, PerStress, StepContext};
use crate::balance::Balance;
use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::material::{Model, Models, Point};
use crate::scheme::gather::values;
use crate::scheme::observe::Observer;
use crate::scheme::taylor::blocks::{hull, reading, Block};
use crate::scheme::taylor::rest::{moving_range, moving_runs};
use crate::scheme::taylor::scratch::Scratch;
use std::ops::Range;

/// What a first step tells the second.
pub(super) struct FirstStep {
    /// The block's sources that are not at rest at t^n (global indices).
    pub(super) active: Range<usize>,
    /// The block's virtual particles not at rest at the half step (local
    /// indices).
    pub(super) moving_half: Range<usize>,
    /// Whether the block is pristine: no source is active, and κ^n and D^n
    /// are +0 and none has failed at every source and every real particle of
    /// the block (every block they lie in is pristine, `State::rates`), so
    /// that the quiet steps take κ, D and failed as constants.
    pub(super) pristine: bool,
}

/// The first step, eq. 19 and 33: U^{n+1/2} at the block's virtual particles.
#[inline(always)]
pub(super) fn first_step<const D: usize, const INELASTIC: bool, Z: Models, O: Observer<D>>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
) -> FirstStep
where
    Dim<D>: Dimension<D>,
{
    let nv = block.virtuals.len();
    gather_fields(cx, block, scratch);
    let mut first = FirstStep {
        active: 0..0,
        moving_half: 0..0,
        pristine: false,
    };
    if !INELASTIC {
        elastic_half_step(cx, scratch, nv, |_, _| true);
        return first;
    }
    // The sources that are not at rest at t^n, from the rates the state keeps.
    first.active = kept_active(&cx.rates.active, block.sources.clone(), cx.block_len);
    let read = hull(block.sources.clone(), block.reals.clone());
    first.pristine =
        first.active.is_empty() && all_pristine(&cx.rates.pristine, read, cx.block_len);
    // A pristine block needs no κ at its virtual particles (they are +0, a
    // gather of +0s) unless a point there flows or is stiff.
    if first.pristine && quiet_half_step::<D, Z, O, true>(cx, block, scratch) {
        return first;
    }
    gather_kappa(cx, block, scratch);
    let quiet = first.active.is_empty() && !first.pristine;
    if quiet && quiet_half_step::<D, Z, O, false>(cx, block, scratch) {
        return first;
    }
    let near = gather_internal(cx, block, scratch, first.active.clone());
    // Over `near`, then, where the damage and the rates are zeros, outside it.
    for (range, near) in near_first(&near, nv) {
        half_step_pass(cx, block, scratch, nv, (range, near));
    }
    let models = Local::virtuals(cx.material, block.virtuals.start);
    first.moving_half = half_step_model(models, scratch, nv);
    first
}

/// The stress and the velocity at t^n, with their gradients, at the block's
/// virtual particles (eq. 33).
#[inline(always)]
fn gather_fields<const D: usize, Z, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
) where
    Dim<D>: Dimension<D>,
{
    let (state, sources) = (cx.state, block.sources.clone());
    let stress: PerStress<D, &[f64]> = parts(&state.stress, sources.clone());
    let velocity: [&[f64]; D] = parts(&state.velocity, sources.clone());
    gather_stress_and_velocity(
        cx.real_to_virtual,
        block.virtuals.clone(),
        (sources.start, stress.as_ref(), &velocity),
        (&mut scratch.stress, &mut scratch.grad_stress),
        (&mut scratch.velocity, &mut scratch.grad_v),
    );
}

/// The first step (eq. 19) of an elastic body at the block's `nv` virtual
/// particles, from the gathered fields; returns whether `at_rest(k, σ)`
/// holds at every point k, σ its half-step stress.
#[inline(always)]
fn elastic_half_step<const D: usize, Z, O>(
    cx: &StepContext<'_, D, Z, O>,
    scratch: &mut Scratch,
    nv: usize,
    at_rest: impl Fn(usize, Tensor<D>) -> bool,
) -> bool
where
    Dim<D>: Dimension<D>,
{
    let s = scratch;
    half_step_elastic(
        (cx.balance, 0.5 * cx.dt, nv),
        Gathered::new([&s.stress, &s.velocity, &s.grad_v, &s.grad_stress], nv),
        (
            parts_mut(&mut s.stress_half, 0..nv),
            parts_mut(&mut s.velocity_half, 0..nv),
        ),
        at_rest,
    )
}

/// κ^n at the block's virtual particles (eq. 33).
#[inline(always)]
fn gather_kappa<const D: usize, Z, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
) where
    Dim<D>: Dimension<D>,
{
    let nv = block.virtuals.len();
    values(
        cx.real_to_virtual,
        block.virtuals.clone(),
        block.sources.start,
        [&cx.state.kappa[block.sources.clone()]],
        [&mut scratch.kappa[..nv]],
    );
}

/// The first step of a block whose sources are all at rest at t^n (κ^n
/// gathered at its virtual particles by [`gather_kappa`], or, where
/// `PRISTINE`, +0 there and not read), if it leaves every virtual particle at
/// rest: then it is the elastic step (at a quiet source D^n = 0 and the rates
/// vanish, so the inelastic update gives the elastic bits), κ^{n+1/2} =
/// κ^n, and the half-step damage and rates are zeros that no one reads, the
/// second step's gathers of them stopping where no virtual particle moves.
/// Returns whether it did; where it did not (a point starts to flow, or one
/// is stiff), the caller takes the step again point by point from the same
/// gathers.
#[inline(always)]
fn quiet_half_step<const D: usize, Z: Models, O, const PRISTINE: bool>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
) -> bool
where
    Dim<D>: Dimension<D>,
{
    let nv = block.virtuals.len();
    let models = Local::virtuals(cx.material, block.virtuals.start);
    if any_stiff::<D, Z, PRISTINE>(models, &scratch.kappa[..nv], 0..nv, cx.horizon) {
        return false;
    }
    // The test in the update's loop, on the stress it has just computed.
    // κ taken out of the scratch while the step borrows the rest of it.
    let kappa = std::mem::take(&mut scratch.kappa);
    let kappa_half = &kappa[..nv];
    let quiet = elastic_half_step(cx, scratch, nv, |k, stress| {
        let point = Point {
            stress,
            kappa: or_zero::<PRISTINE>(kappa_half, k),
            damage: 0.0,
        };
        models.at(k).at_rest(&point)
    });
    scratch.kappa = kappa;
    quiet
}

/// The damage and the rates kept at t^n at the block's virtual particles
/// where one may read a source of `active`, the range returned (local
/// indices); elsewhere the damage is zero and the rates are not read.
#[inline(always)]
fn gather_internal<const D: usize, Z, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
    active: Range<usize>,
) -> Range<usize>
where
    Dim<D>: Dimension<D>,
{
    let (state, rates, rv) = (cx.state, cx.rates, cx.real_to_virtual);
    let sources = block.sources.clone();
    let (s0, v0, nv) = (sources.start, block.virtuals.start, block.virtuals.len());
    let near = reading(active, block.reach[0], block.virtuals.clone());
    let near_local = near.start - v0..near.end - v0;
    let (damage, kappa_rate) = (&mut scratch.damage[..nv], &mut scratch.kappa_rate[..nv]);
    // A point outside `near` may start to flow at the half step: it reads
    // D^n = 0 there (the scratch holds another block's damage).
    damage[..near_local.start].fill(0.0);
    damage[near_local.end..].fill(0.0);
    values(
        rv,
        near.clone(),
        s0,
        [
            &state.damage[sources.clone()],
            &rates.kappa[sources.clone()],
        ],
        [
            &mut damage[near_local.clone()],
            &mut kappa_rate[near_local.clone()],
        ],
    );
    for (field, source) in rates.source.iter().zip(scratch.source.iter_mut()) {
        values(
            rv,
            near.clone(),
            s0,
            [&field[sources.clone()]],
            [&mut source[near_local.clone()]],
        );
    }
    near_local
}

/// The first step of an inelastic body at the virtual points `range` of the
/// block's `nv`, every point as if at rest, the kept rates read where `near`.
#[inline(always)]
fn half_step_pass<const D: usize, Z: Models, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
    nv: usize,
    (range, near): (Range<usize>, bool),
) where
    Dim<D>: Dimension<D>,
{
    let s = scratch;
    let gathered = Gathered::new([&s.stress, &s.velocity, &s.grad_v, &s.grad_stress], nv);
    let now = (
        parts(&s.source, 0..nv),
        &s.damage[..nv],
        &s.kappa_rate[..nv],
    );
    let out = HalfOut {
        stress: parts_mut(&mut s.stress_half, 0..nv),
        velocity: parts_mut(&mut s.velocity_half, 0..nv),
        rest: &mut s.rest[..nv],
        damage: &mut s.damage_half[..nv],
        source: parts_mut(&mut s.source_half, 0..nv),
        kappa_rate: &mut s.kappa_rate_half[..nv],
    };
    let models = Local::virtuals(cx.material, block.virtuals.start);
    let kappa = &mut s.kappa[..nv];
    let stiff = any_stiff::<D, Z, false>(models, kappa, range.clone(), cx.horizon);
    let setting = (models, cx.balance, (0.5 * cx.dt, cx.horizon), range);
    match (near, stiff) {
        (true, false) => {
            half_step_inelastic::<D, Z, true, false>(setting, gathered, now, kappa, out)
        }
        (false, false) => {
            half_step_inelastic::<D, Z, false, false>(setting, gathered, now, kappa, out)
        }
        (true, true) => half_step_inelastic::<D, Z, true, true>(setting, gathered, now, kappa, out),
        (false, true) => {
            half_step_inelastic::<D, Z, false, true>(setting, gathered, now, kappa, out)
        }
    }
}

/// The model at the block's virtual points that are not at rest at the half
/// step: D^{n+1/2} and the rates there. Returns the range they span.
#[inline(always)]
fn half_step_model<const D: usize, Z: Models>(
    models: Local<'_, Z>,
    scratch: &mut Scratch,
    nv: usize,
) -> Range<usize>
where
    Dim<D>: Dimension<D>,
{
    let rest = &scratch.rest[..nv];
    let moving_half = moving_range(rest);
    let mut points = HalfPoints::<D> {
        stress: parts(&scratch.stress_half, 0..nv),
        kappa: &scratch.kappa[..nv],
        damage: &scratch.damage[..nv],
        damage_half: &mut scratch.damage_half[..nv],
        kappa_rate_half: &mut scratch.kappa_rate_half[..nv],
        source_half: parts_mut(&mut scratch.source_half, 0..nv),
    };
    let whole = dense(rest, &moving_half);
    for run in moving_runs(rest, moving_half.clone(), whole) {
        half_step_model_dense(models, run, &mut points);
    }
    moving_half
}

/// The half-step fields a first step writes at a block's virtual particles.
struct HalfOut<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    stress: PerStress<D, &'a mut [f64]>,
    velocity: [&'a mut [f64]; D],
    rest: &'a mut [u8],
    damage: &'a mut [f64],
    source: PerStress<D, &'a mut [f64]>,
    kappa_rate: &'a mut [f64],
}

/// The first step (eq. 19) of an elastic body at `n` points; returns whether
/// `at_rest(k, σ)` holds at every point k, σ its half-step stress.
#[inline(always)]
fn half_step_elastic<const D: usize>(
    (balance, half_dt, n): (&Balance<D>, f64, usize),
    f: Gathered<'_, D>,
    (mut stress_half, velocity_half): (PerStress<D, &mut [f64]>, [&mut [f64]; D]),
    at_rest: impl Fn(usize, Tensor<D>) -> bool,
) -> bool
where
    Dim<D>: Dimension<D>,
{
    let stiffness = balance.stiffness();
    // `&=`, not `all`: no early exit, no branch.
    let mut quiet = true;
    for k in 0..n {
        let s =
            Balance::<D>::half_step_stress(half_dt, &f.stress(k), None, stiffness, &f.grad_v(k));
        let v = balance.velocity(half_dt, &f.velocity(k), &f.div_stress(k));
        for (c, s) in s.as_ref().iter().enumerate() {
            stress_half[c][k] = *s;
        }
        for (a, v) in v.iter().enumerate() {
            velocity_half[a][k] = *v;
        }
        quiet &= at_rest(k, s);
    }
    quiet
}

/// The first step (eq. 19) of an inelastic body at the points `range`, every
/// point as if at rest, with the interpolated rates at t^n `(source, damage,
/// κ̇)`, read where `NEAR`, else all zero: κ becomes κ^{n+1/2} (κ + 0 is κ, a
/// gather is never -0), and `out.rest` says which points are at rest. Where
/// `STIFF`, a point stiff over `horizon` takes backward Euler from its elastic
/// predictor instead (eq. I1), and the rates at t^n are not read there.
#[inline(always)]
fn half_step_inelastic<const D: usize, Z: Models, const NEAR: bool, const STIFF: bool>(
    (models, balance, (half_dt, horizon), range): (
        Local<'_, Z>,
        &Balance<D>,
        (f64, f64),
        Range<usize>,
    ),
    f: Gathered<'_, D>,
    (source, damage, kappa_rate): (PerStress<D, &[f64]>, &[f64], &[f64]),
    kappa: &mut [f64],
    mut out: HalfOut<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    for k in range {
        let d = if NEAR { damage[k] } else { 0.0 };
        let model = models.at(k);
        let (s, kappa_half) = if STIFF && model.stiff::<D>(kappa[k], horizon) {
            let predictor = Point {
                stress: Balance::<D>::half_step_stress(
                    half_dt,
                    &f.stress(k),
                    None,
                    &balance.damaged(d),
                    &f.grad_v(k),
                ),
                kappa: kappa[k],
                damage: d,
            };
            let relaxed = model.relax(&predictor, half_dt);
            (relaxed.stress, relaxed.kappa)
        } else {
            let s_n = Tensor::<D>::from_fn(|c| if NEAR { source[c][k] } else { 0.0 });
            let s = Balance::<D>::half_step_stress(
                half_dt,
                &f.stress(k),
                Some(&s_n),
                &balance.damaged(d),
                &f.grad_v(k),
            );
            (
                s,
                if NEAR {
                    kappa[k] + half_dt * kappa_rate[k]
                } else {
                    kappa[k]
                },
            )
        };
        let v = balance.velocity(half_dt, &f.velocity(k), &f.div_stress(k));
        kappa[k] = kappa_half;
        let point = Point {
            stress: s,
            kappa: kappa[k],
            damage: d,
        };
        // At rest D(κ) = 0 and the rates vanish.
        out.rest[k] = u8::from(model.at_rest(&point));
        out.damage[k] = 0.0f64.max(d).min(1.0);
        out.kappa_rate[k] = 0.0;
        for (c, s) in s.as_ref().iter().enumerate() {
            out.stress[c][k] = *s;
            out.source[c][k] = 0.0;
        }
        for (a, v) in v.iter().enumerate() {
            out.velocity[a][k] = *v;
        }
    }
}

/// Whether every block (of `len` particles) that holds a particle of
/// `particles` (not empty) is pristine by the flags `pristine` of a state's
/// blocks.
fn all_pristine(pristine: &[bool], particles: Range<usize>, len: usize) -> bool {
    let blocks = particles.start / len..(particles.end - 1) / len + 1;
    !pristine[blocks].contains(&false)
}

/// The particles of `sources` that the kept rates say are not at rest: the
/// hull of the active ranges of the blocks (of `len` particles) that meet
/// them, clipped to them (empty if none).
fn kept_active(active: &[Range<usize>], sources: Range<usize>, len: usize) -> Range<usize> {
    if sources.is_empty() {
        return 0..0;
    }
    let first = sources.start / len;
    let last = (sources.end - 1) / len;
    let mut hulled = 0..0;
    for (b, range) in active.iter().enumerate().take(last + 1).skip(first) {
        let global = b * len + range.start..b * len + range.end;
        let clipped = global.start.max(sources.start)..global.end.min(sources.end);
        if !clipped.is_empty() {
            hulled = hull(hulled, clipped);
        }
    }
    hulled
}
