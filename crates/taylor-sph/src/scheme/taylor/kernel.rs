//! Both steps of the Taylor scheme for the real particles of one block, fused:
//! the gathers of eq. 33 at the block's virtual particles, the first step
//! (eq. 19) there, the gathers of eq. 34 at its real particles and the second
//! step (eq. 23), each pointwise update the one of [`crate::balance`].
//!
//! Each gather and each pointwise update is a plain loop over the block. An
//! inelastic update runs in two passes: the first treats every point as at
//! rest (no rates, no damage) and vectorises; the second calls the model at
//! the points that are not, and only there. The damage and the rates are
//! gathered only where a point may read a source that is not at rest;
//! elsewhere they are zeros, which is what a gather of zeros gives (+0): the
//! bits do not depend on where the gathers stop.

use super::blocks::{hull, reading, Block};
use super::rest::{moving_points, moving_range};
use super::scratch::Scratch;
use crate::balance::{Balance, HalfStepTerms};
use crate::boundary::Field;
use crate::dimension::{Components, Dim, Dimension, Strain, Tensor};
use crate::material::{Model, Point};
use crate::operators::Stencils;
use crate::scheme::gather::{value_and_gradient, values};
use crate::scheme::observe::{BlockView, Observer};
use crate::scheme::step::fails_within;
use crate::state::State;
use std::ops::Range;

/// One `T` per stress component of D dimensions.
pub(super) type PerStress<const D: usize, T> = <Dim<D> as Dimension<D>>::PerStress<T>;
/// One `T` per strain component of D dimensions.
pub(super) type PerStrain<const D: usize, T> = <Dim<D> as Dimension<D>>::PerStrain<T>;

/// A prescribed field at one real particle over a step: its value centred
/// between t^n and t^{n+1} (exact at C = 1, `NOTES.md`), and at t^{n+1}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Constraint {
    pub(super) particle: usize,
    pub(super) field: Field,
    pub(super) centred: f64,
    pub(super) next: f64,
}

/// What every block of one step reads.
pub(super) struct StepContext<'a, const D: usize, M, O>
where
    Dim<D>: Dimension<D>,
{
    pub(super) dt: f64,
    pub(super) material: &'a M,
    pub(super) balance: &'a Balance<D>,
    pub(super) real_to_virtual: &'a Stencils<D>,
    pub(super) virtual_to_real: &'a Stencils<D>,
    pub(super) state: &'a State<D>,
    /// The prescribed fields, sorted by particle.
    pub(super) constraints: &'a [Constraint],
    pub(super) bounds: (f64, f64),
    /// What watches each block of the new state, if anything.
    pub(super) observer: Option<&'a O>,
}

/// The next state of one block's real particles, with its material rates.
pub(super) struct Out<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    pub(super) velocity: [&'a mut [f64]; D],
    pub(super) stress: PerStress<D, &'a mut [f64]>,
    pub(super) strain: PerStrain<D, &'a mut [f64]>,
    pub(super) kappa: &'a mut [f64],
    pub(super) damage: &'a mut [f64],
    pub(super) failed: &'a mut [bool],
    /// The rates kept with the state: zero outside `active`.
    pub(super) source: PerStress<D, &'a mut [f64]>,
    pub(super) kappa_rate: &'a mut [f64],
    /// The block's particles that are not at rest: on entry those of the
    /// state these arrays held before (two steps back), on return those of the
    /// new state (local indices).
    pub(super) active: &'a mut Range<usize>,
}

impl<const D: usize, M, O> StepContext<'_, D, M, O>
where
    Dim<D>: Dimension<D>,
{
    /// The prescribed fields at the real particles `reals`.
    fn constraints_in(&self, reals: &Range<usize>) -> &[Constraint] {
        let lo = self
            .constraints
            .partition_point(|c| c.particle < reals.start);
        let hi = self.constraints.partition_point(|c| c.particle < reals.end);
        &self.constraints[lo..hi]
    }
}

/// What the checks of one block found in its new values.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Outcome<S> {
    /// All finite and within bounds.
    pub(super) finite: bool,
    /// A particle failed in this step.
    pub(super) failures: bool,
    /// What the observer made of the block, if it was asked.
    pub(super) summary: S,
}

/// The slices `range` of component arrays, one per component.
#[inline(always)]
fn parts<'a, C: Components<&'a [f64]>>(arrays: &'a [Vec<f64>], range: Range<usize>) -> C {
    C::from_fn(|c| &arrays[c][range.clone()])
}

/// The slices `range` of component arrays, one per component, to write.
#[inline(always)]
fn parts_mut<'a, C: Components<&'a mut [f64]>>(
    arrays: &'a mut [Vec<f64>],
    range: Range<usize>,
) -> C {
    let mut arrays = arrays.iter_mut();
    C::from_fn(|_| &mut arrays.next().expect("one array per component")[range.clone()])
}

/// A field's gradient at a block's points: `grid[a][b][k]` = ∂f_a/∂x_b at k.
type Grid<'a, const D: usize> = [[&'a [f64]; D]; D];

/// The slices `range` of the D x D arrays of a gradient of D components.
#[inline(always)]
fn grid<const D: usize>(arrays: &[Vec<f64>], range: Range<usize>) -> [[&[f64]; D]; D] {
    std::array::from_fn(|a| std::array::from_fn(|b| &arrays[a * D + b][range.clone()]))
}

/// The gradient at point k of a D x D grid of arrays.
#[inline(always)]
fn at<const D: usize>(grid: &[[&[f64]; D]; D], k: usize) -> [[f64; D]; D] {
    grid.map(|row| row.map(|g| g[k]))
}

/// Value and gradient of each of the component fields `fields` (of the
/// sources from `base`) at the targets, into `values` and `gradients`
/// (component c's gradient along b in `gradients[c * D + b]`).
#[inline(always)]
fn gather_components<const D: usize>(
    stencils: &Stencils<D>,
    targets: Range<usize>,
    (base, fields): (usize, &[&[f64]]),
    values: &mut [Vec<f64>],
    gradients: &mut [Vec<f64>],
) {
    let n = targets.len();
    for ((field, value), gradient) in fields.iter().zip(values).zip(gradients.chunks_mut(D)) {
        value_and_gradient(
            stencils,
            targets.clone(),
            base,
            field,
            &mut value[..n],
            parts_mut(gradient, 0..n),
        );
    }
}

/// Both steps for the real particles of `block`, into `out`. `INELASTIC =
/// false` leaves out the source, the damage and the internal variables, which
/// vanish for the elastic material; the arithmetic of the rest is the same, so
/// an inelastic body below its yield stress gives the elastic bits.
///
/// Compiled also for x86-64 with AVX2 and chosen at run time where the
/// processor has it: the plain loops then run four lanes wide. Rust never fuses
/// a multiply and an add, so both versions give the same bits.
#[multiversion::multiversion(targets("x86_64+avx2"))]
pub(super) fn advance<const D: usize, const INELASTIC: bool, M: Model, O: Observer<D>>(
    cx: &StepContext<'_, D, M, O>,
    block: &Block,
    scratch: &mut Scratch,
    out: &mut Out<'_, D>,
) -> Outcome<O::Summary>
where
    Dim<D>: Dimension<D>,
{
    let (active, moving_half) = first_step::<D, INELASTIC, M, O>(cx, block, scratch);
    second_step::<D, INELASTIC, M, O>(cx, block, scratch, out, (active, moving_half));
    let constrained = constrain::<D, INELASTIC, M, O>(cx, block, out);
    if INELASTIC {
        keep_rates::<D, M, O>(cx, block, scratch, out, constrained);
    }
    check::<D, INELASTIC, O>(cx, block, scratch, out)
}

/// The first step, eq. 19 and 33: U^{n+1/2} at the block's virtual particles.
/// Returns the block's sources that are not at rest at t^n (global indices)
/// and its virtual particles not at rest at the half step (local indices).
#[inline(always)]
fn first_step<const D: usize, const INELASTIC: bool, M: Model, O: Observer<D>>(
    cx: &StepContext<'_, D, M, O>,
    block: &Block,
    scratch: &mut Scratch,
) -> (Range<usize>, Range<usize>)
where
    Dim<D>: Dimension<D>,
{
    let (state, rv, half_dt) = (cx.state, cx.real_to_virtual, 0.5 * cx.dt);
    let sources = block.sources.clone();
    let s0 = sources.start;
    let (v0, nv) = (block.virtuals.start, block.virtuals.len());
    let virtuals = block.virtuals.clone();
    let stress_s: PerStress<D, &[f64]> = parts(&state.stress, sources.clone());
    let velocity_s: [&[f64]; D] = parts(&state.velocity, sources.clone());
    gather_components(
        rv,
        virtuals.clone(),
        (s0, stress_s.as_ref()),
        &mut scratch.stress,
        &mut scratch.grad_stress,
    );
    gather_components(
        rv,
        virtuals.clone(),
        (s0, &velocity_s),
        &mut scratch.velocity,
        &mut scratch.grad_v,
    );
    let gathered = Gathered {
        stress: parts(&scratch.stress, 0..nv),
        velocity: parts(&scratch.velocity, 0..nv),
        grad_v: grid::<D>(&scratch.grad_v, 0..nv),
        grad_stress: PerStress::<D, [&[f64]; D]>::from_fn(|c| {
            parts(&scratch.grad_stress[c * D..], 0..nv)
        }),
    };
    if !INELASTIC {
        half_step_elastic(
            (cx.balance, half_dt, nv),
            gathered,
            parts_mut(&mut scratch.stress_half, 0..nv),
            parts_mut(&mut scratch.velocity_half, 0..nv),
        );
        return (0..0, 0..0);
    }

    // The sources that are not at rest at t^n, from the rates the state keeps,
    // and the virtual particles that may read them; elsewhere the damage and
    // the rates gather zeros.
    let active = kept_active(&state.rates.active, sources.clone());
    let near = reading(active.clone(), block.reach[0], virtuals.clone());
    let near_local = near.start - v0..near.end - v0;
    let kappa_s = &state.kappa[sources.clone()];
    values(
        rv,
        virtuals.clone(),
        s0,
        [kappa_s],
        [&mut scratch.kappa[..nv]],
    );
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
            &state.rates.kappa[sources.clone()],
        ],
        [
            &mut damage[near_local.clone()],
            &mut kappa_rate[near_local.clone()],
        ],
    );
    for (field, source) in state.rates.source.iter().zip(scratch.source.iter_mut()) {
        values(
            rv,
            near.clone(),
            s0,
            [&field[sources.clone()]],
            [&mut source[near_local.clone()]],
        );
    }
    drop(gathered);
    // Over `near`, then, where the damage and the rates are zeros, outside it.
    for (range, near) in [
        (near_local.clone(), true),
        (0..near_local.start, false),
        (near_local.end..nv, false),
    ] {
        let gathered = Gathered {
            stress: parts(&scratch.stress, 0..nv),
            velocity: parts(&scratch.velocity, 0..nv),
            grad_v: grid::<D>(&scratch.grad_v, 0..nv),
            grad_stress: PerStress::<D, [&[f64]; D]>::from_fn(|c| {
                parts(&scratch.grad_stress[c * D..], 0..nv)
            }),
        };
        let now = (
            parts(&scratch.source, 0..nv),
            &scratch.damage[..nv],
            &scratch.kappa_rate[..nv],
        );
        let out = HalfOut {
            stress: parts_mut(&mut scratch.stress_half, 0..nv),
            velocity: parts_mut(&mut scratch.velocity_half, 0..nv),
            rest: &mut scratch.rest[..nv],
            damage: &mut scratch.damage_half[..nv],
            source: parts_mut(&mut scratch.source_half, 0..nv),
            kappa_rate: &mut scratch.kappa_rate_half[..nv],
        };
        let setting = (cx.material, cx.balance, half_dt, range);
        let kappa = &mut scratch.kappa[..nv];
        if near {
            half_step_inelastic::<D, M, true>(setting, gathered, now, kappa, out);
        } else {
            half_step_inelastic::<D, M, false>(setting, gathered, now, kappa, out);
        }
    }
    let (damage, kappa) = (&scratch.damage[..nv], &scratch.kappa[..nv]);
    let stress_half: PerStress<D, &[f64]> = parts(&scratch.stress_half, 0..nv);
    let rest = &scratch.rest[..nv];
    let damage_half = &mut scratch.damage_half[..nv];
    let kappa_rate_half = &mut scratch.kappa_rate_half[..nv];
    let source_half: PerStress<D, &mut [f64]> = parts_mut(&mut scratch.source_half, 0..nv);
    // The others through the model.
    let moving_half = moving_range(rest);
    let mut points = HalfPoints {
        stress: stress_half,
        kappa,
        damage,
        damage_half,
        kappa_rate_half,
        source_half,
    };
    if dense(rest, &moving_half) {
        half_step_model_dense(cx.material, moving_half.clone(), points);
    } else {
        for k in moving_points(rest, moving_half.clone()) {
            points.damage_at(cx.material, k);
            points.rates_at(cx.material, k);
        }
    }
    (active, moving_half)
}

/// The fields interpolated at a block's points, and their gradients, to read.
struct Gathered<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    stress: PerStress<D, &'a [f64]>,
    velocity: [&'a [f64]; D],
    grad_v: [[&'a [f64]; D]; D],
    grad_stress: PerStress<D, [&'a [f64]; D]>,
}

impl<const D: usize> Gathered<'_, D>
where
    Dim<D>: Dimension<D>,
{
    /// σ at point k.
    #[inline(always)]
    fn stress(&self, k: usize) -> Tensor<D> {
        Tensor::<D>::from_fn(|c| self.stress[c][k])
    }

    /// v at point k.
    #[inline(always)]
    fn velocity(&self, k: usize) -> [f64; D] {
        std::array::from_fn(|a| self.velocity[a][k])
    }

    /// ∇v at point k.
    #[inline(always)]
    fn grad_v(&self, k: usize) -> [[f64; D]; D] {
        at(&self.grad_v, k)
    }

    /// div σ at point k.
    #[inline(always)]
    fn div_stress(&self, k: usize) -> [f64; D] {
        Dim::<D>::divergence(&PerStress::<D, [f64; D]>::from_fn(|c| {
            std::array::from_fn(|b| self.grad_stress[c][b][k])
        }))
    }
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

/// The first step (eq. 19) of an elastic body at `n` points.
#[inline(always)]
fn half_step_elastic<const D: usize>(
    (balance, half_dt, n): (&Balance<D>, f64, usize),
    f: Gathered<'_, D>,
    mut stress_half: PerStress<D, &mut [f64]>,
    velocity_half: [&mut [f64]; D],
) where
    Dim<D>: Dimension<D>,
{
    let stiffness = balance.stiffness();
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
    }
}

/// The first step (eq. 19) of an inelastic body at the points `range`, every
/// point as if at rest, with the interpolated rates at t^n `(source, damage,
/// κ̇)`, read where `NEAR`, else all zero: κ becomes κ^{n+1/2} (κ + 0 is κ, a
/// gather is never -0), and `out.rest` says which points are at rest.
#[inline(always)]
fn half_step_inelastic<const D: usize, M: Model, const NEAR: bool>(
    (material, balance, half_dt, range): (&M, &Balance<D>, f64, Range<usize>),
    f: Gathered<'_, D>,
    (source, damage, kappa_rate): (PerStress<D, &[f64]>, &[f64], &[f64]),
    kappa: &mut [f64],
    mut out: HalfOut<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    for k in range {
        let s_n = Tensor::<D>::from_fn(|c| if NEAR { source[c][k] } else { 0.0 });
        let d = if NEAR { damage[k] } else { 0.0 };
        let s = Balance::<D>::half_step_stress(
            half_dt,
            &f.stress(k),
            Some(&s_n),
            &balance.damaged(d),
            &f.grad_v(k),
        );
        let v = balance.velocity(half_dt, &f.velocity(k), &f.div_stress(k));
        if NEAR {
            kappa[k] += half_dt * kappa_rate[k];
        }
        let point = Point {
            stress: s,
            kappa: kappa[k],
            damage: d,
        };
        // At rest D(κ) = 0 and the rates vanish.
        out.rest[k] = u8::from(material.at_rest(&point));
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

/// The particles of `sources` that the kept rates say are not at rest: the
/// hull of the blocks' active ranges that meet them, clipped to them (empty
/// if none).
fn kept_active(active: &[Range<usize>], sources: Range<usize>) -> Range<usize> {
    if sources.is_empty() {
        return 0..0;
    }
    let first = sources.start / super::BLOCK;
    let last = (sources.end - 1) / super::BLOCK;
    let mut hulled = 0..0;
    for (b, range) in active.iter().enumerate().take(last + 1).skip(first) {
        let global = b * super::BLOCK + range.start..b * super::BLOCK + range.end;
        let clipped = global.start.max(sources.start)..global.end.min(sources.end);
        if !clipped.is_empty() {
            hulled = hull(hulled, clipped);
        }
    }
    hulled
}

/// The second step, eq. 23 and 34: U^{n+1} at the block's real particles,
/// into `out`; the failure of each particle that flows.
#[inline(always)]
fn second_step<const D: usize, const INELASTIC: bool, M: Model, O: Observer<D>>(
    cx: &StepContext<'_, D, M, O>,
    block: &Block,
    scratch: &mut Scratch,
    out: &mut Out<'_, D>,
    (active, moving_half): (Range<usize>, Range<usize>),
) where
    Dim<D>: Dimension<D>,
{
    let (state, vr, dt) = (cx.state, cx.virtual_to_real, cx.dt);
    let (v0, nv) = (block.virtuals.start, block.virtuals.len());
    let (a, nr) = (block.reals.start, block.reals.len());
    let reals = block.reals.clone();
    let r = &mut scratch.at_real;
    let half_stress: PerStress<D, &[f64]> = parts(&scratch.stress_half, 0..nv);
    let half_velocity: [&[f64]; D] = parts(&scratch.velocity_half, 0..nv);
    gather_components(
        vr,
        reals.clone(),
        (v0, half_stress.as_ref()),
        &mut r.stress,
        &mut r.grad_stress,
    );
    gather_components(
        vr,
        reals.clone(),
        (v0, &half_velocity),
        &mut r.velocity,
        &mut r.grad_v,
    );
    // At a prescribed field, its self-value in its gradient is its value
    // centred over the step.
    for constraint in cx.constraints_in(&reals) {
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
        for b in 0..D {
            gradients[b][m] = sums[b] + s[b] * values[m];
        }
    }
    let grad_v_half = grid::<D>(&r.grad_v, 0..nr);
    let half = Gathered {
        stress: parts(&r.stress, 0..nr),
        velocity: parts(&r.velocity, 0..nr),
        grad_v: grad_v_half,
        grad_stress: PerStress::<D, [&[f64]; D]>::from_fn(|c| {
            parts(&r.grad_stress[c * D..], 0..nr)
        }),
    };
    let velocity_now: [&[f64]; D] = parts(&state.velocity, reals.clone());
    let strain_now: PerStrain<D, &[f64]> = parts(&state.strain, reals.clone());
    let stress_now: PerStress<D, &[f64]> = parts(&state.stress, reals.clone());
    full_step_kinematics(
        (cx.balance, dt, nr),
        &half,
        (velocity_now, parts(&state.strain, reals.clone())),
        (
            reborrow::<D, _>(&mut out.velocity),
            reborrow::<D, _>(out.strain.as_mut()),
        ),
    );
    if !INELASTIC {
        full_step_elastic(
            (cx.balance, dt, nr),
            &half.grad_v,
            stress_now,
            reborrow::<D, _>(out.stress.as_mut()),
        );
        return;
    }

    // The real particles that may read a virtual one that is not at rest at
    // the half step, or that were not at rest at t^n themselves (the sources
    // are the real particles); elsewhere the damage and the rates gather
    // zeros, and so does ∇v^n.
    let near = reading(
        v0 + moving_half.start..v0 + moving_half.end,
        block.reach[1],
        reals.clone(),
    );
    let was_active = active.start.max(a)..active.end.min(a + nr);
    let near = if was_active.is_empty() {
        near
    } else {
        hull(near, was_active)
    };
    let near_local = near.start - a..near.end - a;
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
    let failed_now = &state.failed[reals.clone()];
    let kappa_now = &state.kappa[reals.clone()];
    let damage_now = &state.damage[reals.clone()];
    // Over `near`, then, where the damage and the rates are zeros, outside it.
    for (range, near) in [
        (near_local.clone(), true),
        (0..near_local.start, false),
        (near_local.end..nr, false),
    ] {
        let grads = (&half.grad_v, &grid::<D>(&r.grad_v_now, 0..nr));
        let stress_now: PerStress<D, &[f64]> = parts(&state.stress, reals.clone());
        let halves = (
            parts(&r.source, 0..nr),
            &r.damage[..nr],
            &r.kappa_rate[..nr],
        );
        let out = FullOut {
            stress: reborrow::<D, _>(out.stress.as_mut()),
            kappa: &mut *out.kappa,
            damage: &mut *out.damage,
            failed: &mut *out.failed,
            rest: &mut scratch.rest[..nr],
        };
        let setting = (cx.material, cx.balance, dt, range);
        let now = (failed_now, kappa_now, damage_now);
        if near {
            full_step_inelastic::<D, M, true>(setting, grads, stress_now, halves, now, out);
        } else {
            full_step_inelastic::<D, M, false>(setting, grads, stress_now, halves, now, out);
        }
    }
    let rest = &scratch.rest[..nr];
    // The others: failed ones frozen, the rest through the model, whose rates
    // at the new state are kept for the next step.
    let moving = moving_range(rest);
    let old = std::mem::replace(out.active, moving.clone());
    let dense = dense(rest, &moving);
    // The rates kept by the state of two steps back, where this one keeps
    // none; where it does, every point of `moving` is written when dense.
    for part in outside(old, &moving) {
        clear_rates::<D>(out, part);
    }
    let dissipation = &mut r.dissipation[..nr];
    if !dense {
        clear_rates::<D>(out, moving.clone());
        dissipation[moving.clone()].fill(0.0);
    }
    let elastic = cx.material.elastic();
    let mut points = NewPoints {
        moduli: (elastic.young_modulus, elastic.poisson()),
        dt,
        strain_now,
        kappa_now,
        damage_now,
        failed_now,
        stress: reborrow::<D, _>(out.stress.as_mut()),
        strain: reborrow::<D, _>(out.strain.as_mut()),
        kappa: &mut *out.kappa,
        damage: &mut *out.damage,
        failed: &mut *out.failed,
        source: reborrow::<D, _>(out.source.as_mut()),
        kappa_rate: &mut *out.kappa_rate,
        dissipation,
    };
    if dense {
        new_state_model_dense(cx.material, moving, points);
    } else {
        for m in moving_points(rest, moving) {
            points.damage_at(cx.material, m);
            points.finish_at(cx.material, m);
        }
    }
}

/// Whether most points of `range` are not at rest: then the model runs at
/// every point of the range, in loops the compiler vectorises, rather than at
/// the moving ones alone. At a point at rest it gives what the pass as if at
/// rest gave, to the bit: no rates, D(κ) = 0, no failure.
#[inline(always)]
fn dense(rest: &[u8], range: &Range<usize>) -> bool {
    let at_rest: usize = rest[range.clone()].iter().map(|&r| usize::from(r)).sum();
    2 * at_rest < range.len()
}

/// The virtual points of a block at the half step, for the model pass.
struct HalfPoints<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    stress: PerStress<D, &'a [f64]>,
    kappa: &'a [f64],
    /// D^n interpolated.
    damage: &'a [f64],
    damage_half: &'a mut [f64],
    kappa_rate_half: &'a mut [f64],
    source_half: PerStress<D, &'a mut [f64]>,
}

impl<const D: usize> HalfPoints<'_, D>
where
    Dim<D>: Dimension<D>,
{
    /// D^{n+1/2} = max(D(κ^{n+1/2}), D^n) at point k, at most 1.
    #[inline(always)]
    fn damage_at<M: Model>(&mut self, material: &M, k: usize) {
        self.damage_half[k] = material.damage(self.kappa[k]).max(self.damage[k]).min(1.0);
    }

    /// The rates at point k at the half step, with its D^{n+1/2} (none where
    /// failed).
    #[inline(always)]
    fn rates_at<M: Model>(&mut self, material: &M, k: usize) {
        let (kappa, d) = (self.kappa[k], self.damage_half[k]);
        let point = Point {
            stress: Tensor::<D>::from_fn(|c| self.stress[c][k]),
            kappa,
            damage: d,
        };
        let rates = material.rates(&point);
        let r = if material.has_failed(kappa, d) {
            Default::default()
        } else {
            rates
        };
        self.kappa_rate_half[k] = r.kappa;
        for c in 0..Dim::<D>::STRESS.len() {
            self.source_half[c][k] = r.source[c];
        }
    }
}

/// The model at every virtual point of `range` at the half step: the damage
/// (a library call), then the rates, in a loop of their own.
#[inline(always)]
fn half_step_model_dense<const D: usize, M: Model>(
    material: &M,
    range: Range<usize>,
    mut points: HalfPoints<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    for k in range.clone() {
        points.damage_at(material, k);
    }
    for k in range {
        points.rates_at(material, k);
    }
}

/// The real points of a block after the second step, for the model pass.
struct NewPoints<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// Young's modulus and Poisson's ratio, for the dissipation.
    moduli: (f64, f64),
    dt: f64,
    strain_now: PerStrain<D, &'a [f64]>,
    kappa_now: &'a [f64],
    damage_now: &'a [f64],
    failed_now: &'a [bool],
    stress: PerStress<D, &'a mut [f64]>,
    strain: PerStrain<D, &'a mut [f64]>,
    kappa: &'a mut [f64],
    damage: &'a mut [f64],
    failed: &'a mut [bool],
    source: PerStress<D, &'a mut [f64]>,
    kappa_rate: &'a mut [f64],
    dissipation: &'a mut [f64],
}

impl<const D: usize> NewPoints<'_, D>
where
    Dim<D>: Dimension<D>,
{
    /// D^{n+1} = max(D(κ^{n+1}), D^n) at point m; 1 where it had failed.
    #[inline(always)]
    fn damage_at<M: Model>(&mut self, material: &M, m: usize) {
        self.damage[m] = if self.failed_now[m] {
            1.0
        } else {
            material.damage(self.kappa[m]).max(self.damage_now[m])
        };
    }

    /// The rest of the new state at point m, with its D^{n+1}: a point that
    /// had failed stays frozen, its strain with it; one that fails within the
    /// next step fails now, with no stress; the rates of the others, which the
    /// next step and the energy account read, are kept.
    #[inline(always)]
    fn finish_at<M: Model>(&mut self, material: &M, m: usize) {
        let frozen = self.failed_now[m];
        let point = Point {
            stress: Tensor::<D>::from_fn(|c| self.stress[c][m]),
            kappa: self.kappa[m],
            damage: self.damage[m],
        };
        let rates = material.rates(&point);
        let dead = frozen | fails_within(material, &point, &rates, self.dt);
        let dissipation = rates.dissipation(&point.stress, point.damage, self.moduli);
        for c in 0..Dim::<D>::STRESS.len() {
            self.stress[c][m] = if dead { 0.0 } else { point.stress[c] };
            self.source[c][m] = if dead { 0.0 } else { rates.source[c] };
        }
        for c in 0..Dim::<D>::STRAIN.len() {
            self.strain[c][m] = if frozen {
                self.strain_now[c][m]
            } else {
                self.strain[c][m]
            };
        }
        self.kappa[m] = if frozen {
            self.kappa_now[m]
        } else {
            point.kappa
        };
        self.damage[m] = if dead { 1.0 } else { point.damage };
        self.failed[m] = dead;
        self.kappa_rate[m] = if dead { 0.0 } else { rates.kappa };
        self.dissipation[m] = if dead { 0.0 } else { dissipation };
    }
}

/// The model at every real point of `range` after the second step: the
/// damage (a library call), then the rest, in a loop of its own.
#[inline(always)]
fn new_state_model_dense<const D: usize, M: Model>(
    material: &M,
    range: Range<usize>,
    mut points: NewPoints<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    for m in range.clone() {
        points.damage_at(material, m);
    }
    for m in range {
        points.finish_at(material, m);
    }
}

/// Mutable slices, one per component, reborrowed from `parts`.
#[inline(always)]
fn reborrow<'b, const D: usize, C: Components<&'b mut [f64]>>(parts: &'b mut [&mut [f64]]) -> C {
    let mut parts = parts.iter_mut();
    C::from_fn(|_| &mut **parts.next().expect("one slice per component"))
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

/// σ^{n+1} (eq. 23) of an elastic body at `n` points.
#[inline(always)]
fn full_step_elastic<const D: usize>(
    (balance, dt, n): (&Balance<D>, f64, usize),
    grad_v_half: &[[&[f64]; D]; D],
    stress_now: PerStress<D, &[f64]>,
    mut stress: PerStress<D, &mut [f64]>,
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

/// σ^{n+1} and κ^{n+1} (eq. 23) of an inelastic body at the points `range`,
/// every point as if at rest (D(κ) = 0, no failure), with the gradients
/// `(∇v^{n+1/2}, ∇v^n)`, the interpolated half-step `(S, D, κ̇)` (and ∇v^n)
/// read where `NEAR`, else all zero, and the state at t^n `(failed, κ, D)`;
/// `out.rest` says which points are at rest.
#[inline(always)]
fn full_step_inelastic<const D: usize, M: Model, const NEAR: bool>(
    (material, balance, dt, range): (&M, &Balance<D>, f64, Range<usize>),
    (grad_v_half, grad_v_now): (&Grid<'_, D>, &Grid<'_, D>),
    stress_now: PerStress<D, &[f64]>,
    (source_half, damage_half, kappa_rate_half): (PerStress<D, &[f64]>, &[f64], &[f64]),
    (failed_now, kappa_now, damage_now): (&[bool], &[f64], &[f64]),
    mut out: FullOut<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    for m in range {
        let sigma = Tensor::<D>::from_fn(|c| stress_now[c][m]);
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
        let kappa = kappa_now[m] + dt * if NEAR { kappa_rate_half[m] } else { 0.0 };
        let point = Point {
            stress: s,
            kappa,
            damage: damage_now[m],
        };
        out.rest[m] = u8::from(!failed_now[m] & material.at_rest(&point));
        for (c, s) in s.as_ref().iter().enumerate() {
            out.stress[c][m] = *s;
        }
        out.kappa[m] = kappa;
        out.damage[m] = 0.0f64.max(damage_now[m]);
        out.failed[m] = false;
    }
}

/// The parts of `range` outside `inner` (empty ranges where none).
fn outside(range: Range<usize>, inner: &Range<usize>) -> [Range<usize>; 2] {
    if inner.is_empty() {
        return [range, 0..0];
    }
    let before = range.start..range.end.min(inner.start);
    let after = range.start.max(inner.end)..range.end;
    [before, after].map(|r| if r.is_empty() { 0..0 } else { r })
}

/// Zeros the rates kept at the particles `range` of the block.
fn clear_rates<const D: usize>(out: &mut Out<'_, D>, range: Range<usize>)
where
    Dim<D>: Dimension<D>,
{
    out.kappa_rate[range.clone()].fill(0.0);
    for c in 0..Dim::<D>::STRESS.len() {
        out.source[c][range.clone()].fill(0.0);
    }
}

/// Sets the prescribed fields of the block at t^{n+1}, as `end_step` sets them
/// again, so that the checks, the kept rates and the observer see the new
/// state as it will be. Returns the range of the particles constrained
/// (local indices; empty if none).
#[inline(always)]
fn constrain<const D: usize, const INELASTIC: bool, M: Model, O: Observer<D>>(
    cx: &StepContext<'_, D, M, O>,
    block: &Block,
    out: &mut Out<'_, D>,
) -> Range<usize>
where
    Dim<D>: Dimension<D>,
{
    let a = block.reals.start;
    let mut constrained = 0..0;
    for constraint in cx.constraints_in(&block.reals) {
        let m = constraint.particle - a;
        match constraint.field {
            Field::Velocity(d) => out.velocity[d][m] = constraint.next,
            Field::Stress(c) => out.stress[c][m] = constraint.next,
        }
        constrained = hull(constrained, m..m + 1);
    }
    constrained
}

/// The rates kept at the constrained particles of the block (`constrained`,
/// local indices), from their state as constrained: the rest of the block's
/// were found by [`second_step`].
fn keep_rates<const D: usize, M: Model, O: Observer<D>>(
    cx: &StepContext<'_, D, M, O>,
    block: &Block,
    scratch: &mut Scratch,
    out: &mut Out<'_, D>,
    constrained: Range<usize>,
) where
    Dim<D>: Dimension<D>,
{
    if constrained.is_empty() {
        return;
    }
    let dissipation = &mut scratch.at_real.dissipation;
    let elastic = cx.material.elastic();
    let moduli = (elastic.young_modulus, elastic.poisson());
    let a = block.reals.start;
    for constraint in cx.constraints_in(&block.reals) {
        let m = constraint.particle - a;
        let point = Point {
            stress: Tensor::<D>::from_fn(|c| out.stress[c][m]),
            kappa: out.kappa[m],
            damage: out.damage[m],
        };
        let quiet = out.failed[m] || cx.material.at_rest(&point);
        if quiet && !out.active.contains(&m) {
            // At rest, with no rates kept, as the range outside the active one.
            continue;
        }
        let rates = if quiet {
            Default::default()
        } else {
            cx.material.rates(&point)
        };
        // The particles the active range gains keep no rates and dissipate
        // nothing, but this one.
        let active = out.active.clone();
        let grown = if active.is_empty() {
            m..m + 1
        } else {
            hull(active.clone(), m..m + 1)
        };
        dissipation[grown.start..active.start.max(grown.start)].fill(0.0);
        dissipation[active.end.max(grown.start)..grown.end].fill(0.0);
        *out.active = grown;
        out.kappa_rate[m] = rates.kappa;
        for c in 0..Dim::<D>::STRESS.len() {
            out.source[c][m] = rates.source[c];
        }
        dissipation[m] = if quiet {
            0.0
        } else {
            rates.dissipation(&point.stress, point.damage, moduli)
        };
    }
}

/// The checks of the block's new values, and what the observer makes of
/// them, while they are in cache.
#[inline(always)]
fn check<const D: usize, const INELASTIC: bool, O: Observer<D>>(
    cx: &StepContext<'_, D, impl Model, O>,
    block: &Block,
    scratch: &Scratch,
    out: &Out<'_, D>,
) -> Outcome<O::Summary>
where
    Dim<D>: Dimension<D>,
{
    let (sigma_bound, v_bound) = cx.bounds;
    // |x| <= bound is false for NaN and for infinities (bound is finite).
    let within =
        |values: &[f64], bound: f64| values.iter().fold(true, |ok, x| ok & (x.abs() <= bound));
    let finite = out
        .stress
        .as_ref()
        .iter()
        .fold(true, |ok, s| ok & within(s, sigma_bound))
        & out
            .velocity
            .iter()
            .fold(true, |ok, v| ok & within(v, v_bound))
        & out
            .strain
            .as_ref()
            .iter()
            .fold(true, |ok, e| ok & within(e, f64::MAX))
        & (!INELASTIC || within(out.kappa, f64::MAX));
    let failures = INELASTIC
        && out
            .failed
            .iter()
            .zip(&cx.state.failed[block.reals.clone()])
            .fold(false, |any, (&now, &before)| any | (now & !before));
    let summary = cx.observer.map_or_else(Default::default, |observer| {
        let nr = block.reals.len();
        observer.block(&BlockView {
            start: block.reals.start,
            inelastic: INELASTIC,
            velocity: std::array::from_fn(|a| &*out.velocity[a]),
            stress: PerStress::<D, &[f64]>::from_fn(|c| &*out.stress[c]),
            kappa: out.kappa,
            damage: out.damage,
            failed: out.failed,
            dissipation: if INELASTIC {
                &scratch.at_real.dissipation[..nr]
            } else {
                &[]
            },
            flowing: if INELASTIC { out.active.clone() } else { 0..0 },
        })
    });
    Outcome {
        finite,
        failures,
        summary,
    }
}
