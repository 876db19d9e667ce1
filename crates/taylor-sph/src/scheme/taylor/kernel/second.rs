//! The second step, eq. 23 and 34: the gathers at a block's real particles
//! and the new state there.

use super::finish::{clear_rates, outside};
use super::first::FirstStep;
use super::model::{any_stiff, dense, new_state_model_dense, or_zero, NewPoints};
use super::slices::{
    at, cut, gather_stress_and_velocity, grid, near_first, parts, reborrow, Gathered, Grid,
};
use super::traction::{inelastic_traction_gradients, traction_gradients};
use super::{Local, Out, PerStrain, PerStress, StepContext};
use crate::balance::{Balance, HalfStepTerms};
use crate::boundary::Field;
use crate::dimension::{Components, Dim, Dimension, Strain, Tensor};
use crate::material::{Model, Models, Point};
use crate::scheme::gather::values;
use crate::scheme::observe::Observer;
use crate::scheme::taylor::blocks::{hull, reading, Block};
use crate::scheme::taylor::rest::{moving_range, moving_runs};
use crate::scheme::taylor::scratch::Scratch;
use crate::state::pristine as pristine_fields;
use std::ops::Range;

/// The second step, eq. 23 and 34: U^{n+1} at the block's real particles,
/// into `out`; the failure of each particle that flows, from what
/// [`super::first::first_step`] returned.
#[inline(always)]
pub(super) fn second_step<const D: usize, const INELASTIC: bool, Z: Models, O: Observer<D>>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
    out: &mut Out<'_, D>,
    first: FirstStep,
) where
    Dim<D>: Dimension<D>,
{
    let FirstStep {
        active,
        moving_half,
        pristine,
    } = first;
    let (state, dt) = (cx.state, cx.dt);
    let (reals, nr) = (block.reals.clone(), block.reals.len());
    // Whether the arrays of `out` hold a pristine block's internal variables
    // now; false until the new state is found to be one.
    let kept = std::mem::replace(out.pristine, false);
    gather_fields(cx, block, scratch);
    let near = if INELASTIC {
        let near = gather_internal(cx, block, scratch, (active, moving_half));
        if cx.traction_rates {
            inelastic_traction_gradients(cx, block, scratch, &near);
        }
        Some(near)
    } else {
        if cx.traction_rates {
            traction_gradients(cx, block, &mut scratch.at_real.grad_v, |_, _, rate| rate);
        }
        None
    };
    let r = &scratch.at_real;
    let half = Gathered::new([&r.stress, &r.velocity, &r.grad_v, &r.grad_stress], nr);
    full_step_kinematics(
        (cx.balance, dt, nr),
        &half,
        (
            parts(&state.velocity, reals.clone()),
            parts(&state.strain, reals.clone()),
        ),
        (
            reborrow::<D, _>(&mut out.velocity),
            reborrow::<D, _>(out.strain.as_mut()),
        ),
    );
    let Some(near) = near else {
        full_step_elastic(
            (cx.balance, dt, nr),
            &half.grad_v,
            parts(&state.stress, reals),
            reborrow::<D, _>(out.stress.as_mut()),
            |_, _| {},
        );
        return;
    };
    drop(half);
    let quiet = near.is_empty()
        && if pristine {
            quiet_full_step::<D, Z, O, true>(cx, block, scratch, out, kept)
        } else {
            quiet_full_step::<D, Z, O, false>(cx, block, scratch, out, false)
        };
    if !quiet {
        // Over `near`, then, where the damage and the rates are zeros, outside it.
        for (range, near) in near_first(&near, nr) {
            full_step_pass(cx, block, scratch, out, (range, near));
        }
    }
    new_state_model(cx, block, scratch, out);
    // At rest everywhere, the model wrote nothing: κ, D and failed are the
    // quiet step's constants; else they are read while in cache.
    *out.pristine = quiet && pristine && Range::is_empty(out.active)
        || pristine_fields(&out.kappa[..nr], &out.damage[..nr], &out.failed[..nr]);
}

/// The second step of a block none of whose real points reads a half-step
/// rate or moved at t^n (`near` empty), if none is stiff: then D^n = 0 there
/// and every rate vanishes, so the inelastic update of
/// [`full_step_inelastic`] gives the bits of the elastic one, as at the half
/// step (`quiet_half_step` of [`super::first`]); κ^{n+1} = κ^n + dt 0 and
/// D^{n+1} = max(0, D^n) as there, then which points are at rest. Where
/// `PRISTINE`, κ^n and D^n are +0 and none has failed
/// ([`FirstStep::pristine`]): they are not read, and where `kept`, the arrays
/// of `out` hold those constants already and are not written. Returns
/// whether it did; where it did not, the caller takes the general passes.
#[inline(always)]
fn quiet_full_step<const D: usize, Z: Models, O, const PRISTINE: bool>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
    out: &mut Out<'_, D>,
    kept: bool,
) -> bool
where
    Dim<D>: Dimension<D>,
{
    let (state, dt, reals, nr) = (cx.state, cx.dt, block.reals.clone(), block.reals.len());
    let models = Local::reals(cx.material, reals.start);
    let (kappa_now, damage_now) = (&state.kappa[reals.clone()], &state.damage[reals.clone()]);
    if any_stiff::<D, Z, PRISTINE>(models, kappa_now, 0..nr, cx.horizon) {
        return false;
    }
    // At a pristine block κ^{n+1} = +0 + dt 0 = +0 and D^{n+1} = max(0, +0)
    // = +0, and none has failed: arrays that hold them already are left as
    // they are.
    let write = !(PRISTINE && kept && (dt * 0.0).to_bits() == 0);
    if write {
        let (kappa, damage) = (&mut out.kappa[..nr], &mut out.damage[..nr]);
        for m in 0..nr {
            kappa[m] = or_zero::<PRISTINE>(kappa_now, m) + dt * 0.0;
            damage[m] = 0.0f64.max(or_zero::<PRISTINE>(damage_now, m));
        }
        out.failed[..nr].fill(false);
    }
    // Which points are at rest after the step (as `mark_rest` finds), in the
    // update's loop, on the stress it has just computed.
    let (kappa, failed_now) = (&out.kappa[..nr], &state.failed[reals.clone()]);
    let rest = &mut scratch.rest[..nr];
    full_step_elastic(
        (cx.balance, dt, nr),
        &grid::<D>(&scratch.at_real.grad_v, 0..nr),
        parts(&state.stress, reals),
        reborrow::<D, _>(out.stress.as_mut()),
        |m, stress| {
            let now = (
                or_zero::<PRISTINE>(damage_now, m),
                !PRISTINE && failed_now[m],
            );
            rest[m] = rest_flag(models.at(m), stress, or_zero::<PRISTINE>(kappa, m), now);
        },
    );
    true
}

/// The stress and the velocity at the half step, with their gradients, at the
/// block's real particles (eq. 34); at a prescribed field, its self-value in
/// its gradient is its value centred over the step.
#[inline(always)]
fn gather_fields<const D: usize, Z, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
) where
    Dim<D>: Dimension<D>,
{
    let vr = cx.virtual_to_real;
    let (v0, nv, a) = (
        block.virtuals.start,
        block.virtuals.len(),
        block.reals.start,
    );
    let r = &mut scratch.at_real;
    let half_stress: PerStress<D, &[f64]> = parts(&scratch.stress_half, 0..nv);
    let half_velocity: [&[f64]; D] = parts(&scratch.velocity_half, 0..nv);
    gather_stress_and_velocity(
        vr,
        block.reals.clone(),
        (v0, half_stress.as_ref(), &half_velocity),
        (&mut r.stress, &mut r.grad_stress),
        (&mut r.velocity, &mut r.grad_v),
    );
    for constraint in cx.constraints_in(&block.reals) {
        let m = constraint.particle - a;
        let (values, gradients, half) = match constraint.field {
            Field::Velocity(d) => (&mut r.velocity[d], &mut r.grad_v[d * D..], half_velocity[d]),
            Field::Stress(c) => (
                &mut r.stress[c],
                &mut r.grad_stress[c * D..],
                half_stress[c],
            ),
        };
        let mut sums = [0.0; D];
        let s = vr.for_each_neighbour(constraint.particle, |j, _, g| {
            for (sum, g) in sums.iter_mut().zip(g) {
                *sum += g * half[j - v0];
            }
        });
        values[m] = constraint.centred;
        // Along the other axes the gradient keeps the interpolated value as
        // the particle's own, as gathered.
        for b in (0..D).filter(|b| constraint.axes >> b & 1 == 1) {
            gradients[b][m] = sums[b] + s[b] * values[m];
        }
    }
}

/// The damage and the rates at the half step, and ∇v^n, at the real particles
/// that may read a virtual one not at rest at the half step (of
/// `moving_half`), or that were not at rest at t^n themselves (of `active`;
/// the sources are the real particles): the range returned (local indices).
/// Elsewhere they are zeros, and not read.
#[inline(always)]
fn gather_internal<const D: usize, Z, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
    (active, moving_half): (Range<usize>, Range<usize>),
) -> Range<usize>
where
    Dim<D>: Dimension<D>,
{
    let vr = cx.virtual_to_real;
    let (v0, nv) = (block.virtuals.start, block.virtuals.len());
    let (a, nr) = (block.reals.start, block.reals.len());
    let moving_half = v0 + moving_half.start..v0 + moving_half.end;
    let near = reading(moving_half, block.reach[1], block.reals.clone());
    let was_active = active.start.max(a)..active.end.min(a + nr);
    let near = if was_active.is_empty() {
        near
    } else {
        hull(near, was_active)
    };
    let near_local = near.start - a..near.end - a;
    let r = &mut scratch.at_real;
    values(
        vr,
        near.clone(),
        v0,
        [&scratch.damage_half[..nv], &scratch.kappa_rate_half[..nv]],
        [
            &mut r.damage[near_local.clone()],
            &mut r.kappa_rate[near_local.clone()],
        ],
    );
    let halves = scratch.source_half.iter().zip(r.source.iter_mut());
    let gradients = scratch.grad_v.iter().zip(r.grad_v_now.iter_mut());
    for (from, to) in halves.chain(gradients) {
        values(
            vr,
            near.clone(),
            v0,
            [&from[..nv]],
            [&mut to[near_local.clone()]],
        );
    }
    near_local
}

/// The second step of an inelastic body at the real points `range` of the
/// block, every point as if at rest, the half-step rates read where `near`.
#[inline(always)]
fn full_step_pass<const D: usize, Z: Models, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
    out: &mut Out<'_, D>,
    (range, near): (Range<usize>, bool),
) where
    Dim<D>: Dimension<D>,
{
    let (state, reals, nr) = (cx.state, block.reals.clone(), block.reals.len());
    let r = &scratch.at_real;
    let grads = (
        &grid::<D>(&r.grad_v, 0..nr),
        &grid::<D>(&r.grad_v_now, 0..nr),
    );
    let stress_now: PerStress<D, &[f64]> = parts(&state.stress, reals.clone());
    let halves = (
        parts(&r.source, 0..nr),
        &r.damage[..nr],
        &r.kappa_rate[..nr],
    );
    let out = FullOut::of(out, &mut scratch.rest[..nr]);
    let models = Local::reals(cx.material, reals.start);
    let now = (
        &state.failed[reals.clone()],
        &state.kappa[reals.clone()],
        &state.damage[reals],
    );
    let stiff = any_stiff::<D, Z, false>(models, now.1, range.clone(), cx.horizon);
    let setting = (models, cx.balance, (cx.dt, cx.horizon), range);
    let (g, h) = (grads, halves);
    match (near, stiff) {
        (true, false) => {
            full_step_inelastic::<D, Z, true, false>(setting, g, stress_now, h, now, out)
        }
        (false, false) => {
            full_step_inelastic::<D, Z, false, false>(setting, g, stress_now, h, now, out)
        }
        (true, true) => {
            full_step_inelastic::<D, Z, true, true>(setting, g, stress_now, h, now, out)
        }
        (false, true) => {
            full_step_inelastic::<D, Z, false, true>(setting, g, stress_now, h, now, out)
        }
    }
}

/// The model at the block's real points that are not at rest after the second
/// step: failed ones frozen, the rest through the model, whose rates at the
/// new state are kept for the next step; `out.active` becomes their range.
#[inline(always)]
fn new_state_model<const D: usize, Z: Models, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
    out: &mut Out<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    let (state, reals, nr) = (cx.state, block.reals.clone(), block.reals.len());
    let rest = &scratch.rest[..nr];
    let moving = moving_range(rest);
    let old = std::mem::replace(out.active, moving.clone());
    let dense = dense(rest, &moving);
    // The rates kept by the state of two steps back, where this one keeps
    // none; where it does, every point of `moving` is written when dense.
    for part in outside(old, &moving) {
        clear_rates::<D>(out, part);
    }
    let dissipation = &mut scratch.at_real.dissipation[..nr];
    if !dense {
        clear_rates::<D>(out, moving.clone());
        dissipation[moving.clone()].fill(0.0);
    }
    let elastic = cx.material.body().elastic();
    let models = Local::reals(cx.material, reals.start);
    let mut points = NewPoints {
        moduli: (elastic.young_modulus, elastic.poisson()),
        dt: cx.dt,
        strain_now: parts(&state.strain, reals.clone()),
        kappa_now: &state.kappa[reals.clone()],
        damage_now: &state.damage[reals.clone()],
        failed_now: &state.failed[reals],
        stress: reborrow::<D, _>(out.stress.as_mut()),
        strain: reborrow::<D, _>(out.strain.as_mut()),
        kappa: &mut *out.kappa,
        damage: &mut *out.damage,
        failed: &mut *out.failed,
        source: reborrow::<D, _>(out.source.as_mut()),
        kappa_rate: &mut *out.kappa_rate,
        dissipation,
        damage_rate: &mut scratch.at_real.damage_rate[..nr],
    };
    for run in moving_runs(rest, moving, dense) {
        new_state_model_dense(models, run, &mut points);
    }
}

/// v^{n+1} and ε^{n+1} (eq. 23, 34) at `n` points, from the half-step
/// gradients `half` and the fields at t^n.
#[inline(always)]
fn full_step_kinematics<const D: usize>(
    (balance, dt, n): (&Balance<D>, f64, usize),
    half: &Gathered<'_, D>,
    (velocity_now, strain_now): ([&[f64]; D], PerStrain<D, &[f64]>),
    (velocity, mut strain): ([&mut [f64]; D], PerStrain<D, &mut [f64]>),
) where
    Dim<D>: Dimension<D>,
{
    for m in 0..n {
        let v_n: [f64; D] = std::array::from_fn(|a| velocity_now[a][m]);
        let v = balance.velocity(dt, &v_n, &half.div_stress(m));
        let e_n = Strain::<D>::from_fn(|c| strain_now[c][m]);
        let e = Balance::<D>::strain(dt, &e_n, &half.grad_v(m));
        for (a, v) in v.iter().enumerate() {
            velocity[a][m] = *v;
        }
        for (c, e) in e.as_ref().iter().enumerate() {
            strain[c][m] = *e;
        }
    }
}

/// σ^{n+1} (eq. 23) of an elastic body at `n` points; `then(m, σ)` is
/// called in the same loop with each point's new stress.
#[inline(always)]
fn full_step_elastic<const D: usize>(
    (balance, dt, n): (&Balance<D>, f64, usize),
    grad_v_half: &[[&[f64]; D]; D],
    stress_now: PerStress<D, &[f64]>,
    mut stress: PerStress<D, &mut [f64]>,
    mut then: impl FnMut(usize, Tensor<D>),
) where
    Dim<D>: Dimension<D>,
{
    let stiffness = balance.stiffness();
    for m in 0..n {
        let sigma = Tensor::<D>::from_fn(|c| stress_now[c][m]);
        let s = Balance::<D>::full_step_stress(dt, &sigma, None, stiffness, &at(grad_v_half, m));
        for (c, s) in s.as_ref().iter().enumerate() {
            stress[c][m] = *s;
        }
        then(m, s);
    }
}

/// The new state a second step writes at a block's real particles.
struct FullOut<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    stress: PerStress<D, &'a mut [f64]>,
    kappa: &'a mut [f64],
    damage: &'a mut [f64],
    failed: &'a mut [bool],
    rest: &'a mut [u8],
}

impl<'a, const D: usize> FullOut<'a, D>
where
    Dim<D>: Dimension<D>,
{
    /// The parts of a block's new state `out` that a second step writes, with
    /// the block's flags of rest `rest`.
    #[inline(always)]
    fn of(out: &'a mut Out<'_, D>, rest: &'a mut [u8]) -> Self {
        FullOut {
            stress: reborrow::<D, _>(out.stress.as_mut()),
            kappa: &mut *out.kappa,
            damage: &mut *out.damage,
            failed: &mut *out.failed,
            rest,
        }
    }
}

/// σ^{n+1} and κ^{n+1} (eq. 23) of an inelastic body at the points `range`,
/// every point as if at rest (D(κ) = 0, no failure), with the gradients
/// `(∇v^{n+1/2}, ∇v^n)`, the interpolated half-step `(S, D, κ̇)` (and ∇v^n)
/// read where `NEAR`, else all zero, and the state at t^n `(failed, κ, D)`;
/// `out.rest` says which points are at rest. Where `STIFF`, a point stiff
/// over `horizon` takes backward Euler from its elastic predictor
/// σ^n + dt (1 - D^n) C : sym(∇v^{n+1/2}) instead (eq. I1), and the
/// half-step rates are not read there.
#[inline(always)]
fn full_step_inelastic<const D: usize, Z: Models, const NEAR: bool, const STIFF: bool>(
    (models, balance, (dt, horizon), range): (Local<'_, Z>, &Balance<D>, (f64, f64), Range<usize>),
    (grad_v_half, grad_v_now): (&Grid<'_, D>, &Grid<'_, D>),
    stress_now: PerStress<D, &[f64]>,
    (source_half, damage_half, kappa_rate_half): (PerStress<D, &[f64]>, &[f64], &[f64]),
    (failed_now, kappa_now, damage_now): (&[bool], &[f64], &[f64]),
    mut out: FullOut<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    for m in range.clone() {
        let sigma = Tensor::<D>::from_fn(|c| stress_now[c][m]);
        let model = models.at(m);
        let (s, kappa) = if STIFF && model.stiff::<D>(kappa_now[m], horizon) {
            let predictor = Point {
                stress: Balance::<D>::full_step_stress(
                    dt,
                    &sigma,
                    None,
                    &balance.damaged(damage_now[m]),
                    &at(grad_v_half, m),
                ),
                kappa: kappa_now[m],
                damage: damage_now[m],
            };
            let relaxed = model.relax(&predictor, dt);
            (relaxed.stress, relaxed.kappa)
        } else {
            let s_half = Tensor::<D>::from_fn(|c| if NEAR { source_half[c][m] } else { 0.0 });
            let grad_now = if NEAR {
                at(grad_v_now, m)
            } else {
                [[0.0; D]; D]
            };
            let half = HalfStepTerms {
                source: &s_half,
                stiffness: &balance.damaged(if NEAR { damage_half[m] } else { 0.0 }),
                grad_v: &grad_now,
            };
            let s = Balance::<D>::full_step_stress(
                dt,
                &sigma,
                Some(half),
                &balance.damaged(damage_now[m]),
                &at(grad_v_half, m),
            );
            (
                s,
                kappa_now[m] + dt * if NEAR { kappa_rate_half[m] } else { 0.0 },
            )
        };
        for (c, s) in s.as_ref().iter().enumerate() {
            out.stress[c][m] = *s;
        }
        out.kappa[m] = kappa;
        out.damage[m] = 0.0f64.max(damage_now[m]);
    }
    settle_rest(models, range, (damage_now, failed_now), out);
}

/// The end of a second step at the points `range`, their stress and κ
/// written: none has failed in it (the model decides that after it), and
/// `out.rest` says which are at rest.
#[inline(always)]
fn settle_rest<const D: usize, Z: Models>(
    models: Local<'_, Z>,
    range: Range<usize>,
    (damage_now, failed_now): (&[f64], &[bool]),
    out: FullOut<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    out.failed[range.clone()].fill(false);
    let stress = PerStress::<D, &[f64]>::from_fn(|c| &*out.stress[c]);
    mark_rest(
        models,
        range,
        (stress, out.kappa),
        (damage_now, failed_now),
        out.rest,
    );
}

/// Which points of `range` are at rest after the second step, into `rest`
/// ([`rest_flag`]). A loop of its own over slices cut to the range, with no
/// bounds checks, which the compiler vectorises.
#[inline(always)]
fn mark_rest<const D: usize, Z: Models>(
    models: Local<'_, Z>,
    range: Range<usize>,
    (stress, kappa): (PerStress<D, &[f64]>, &[f64]),
    (damage, failed): (&[f64], &[bool]),
    rest: &mut [u8],
) where
    Dim<D>: Dimension<D>,
{
    let n = range.len();
    let models = models.from(range.start);
    let stress = cut(cut(stress, &range), &(0..n));
    let (kappa, damage) = (&kappa[range.clone()][..n], &damage[range.clone()][..n]);
    let (failed, rest) = (&failed[range.clone()][..n], &mut rest[range][..n]);
    for k in 0..n {
        let stress = Tensor::<D>::from_fn(|c| stress[c][k]);
        rest[k] = rest_flag(models.at(k), stress, kappa[k], (damage[k], failed[k]));
    }
}

/// Whether a point is at rest after the second step, as a flag of
/// `Scratch::rest`: not failed at t^n, and at rest for its model at
/// (σ^{n+1}, κ^{n+1}, D^n).
#[inline(always)]
fn rest_flag<const D: usize, M: Model>(
    model: &M,
    stress: Tensor<D>,
    kappa: f64,
    (damage, failed): (f64, bool),
) -> u8
where
    Dim<D>: Dimension<D>,
{
    let point = Point {
        stress,
        kappa,
        damage,
    };
    // `&`, not `&&`: no branch, so that a loop over points vectorises.
    u8::from(!failed & model.at_rest(&point))
}
