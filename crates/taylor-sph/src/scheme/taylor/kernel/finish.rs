//! What ends a block's step: the prescribed fields at t^{n+1}, the rates kept
//! at them, and the checks of the new values with the observer's view.

use super::{Out, Outcome, PerStress, StepContext};
use crate::boundary::Field;
use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::material::{Model, Models, Point};
use crate::scheme::observe::{BlockView, Observer};
use crate::scheme::taylor::blocks::{hull, Block};
use crate::scheme::taylor::scratch::Scratch;
use std::ops::Range;

/// The parts of `range` outside `inner` (empty ranges where none).
pub(super) fn outside(range: Range<usize>, inner: &Range<usize>) -> [Range<usize>; 2] {
    if inner.is_empty() {
        return [range, 0..0];
    }
    let before = range.start..range.end.min(inner.start);
    let after = range.start.max(inner.end)..range.end;
    [before, after].map(|r| if r.is_empty() { 0..0 } else { r })
}

/// Zeros the rates kept at the particles `range` of the block.
pub(super) fn clear_rates<const D: usize>(out: &mut Out<'_, D>, range: Range<usize>)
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
pub(super) fn constrain<const D: usize, const INELASTIC: bool, Z: Models, O: Observer<D>>(
    cx: &StepContext<'_, D, Z, O>,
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
/// were found by [`super::second::second_step`].
pub(super) fn keep_rates<const D: usize, Z: Models, O: Observer<D>>(
    cx: &StepContext<'_, D, Z, O>,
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
    let elastic = cx.material.body().elastic();
    let moduli = (elastic.young_modulus, elastic.poisson());
    let a = block.reals.start;
    for constraint in cx.constraints_in(&block.reals) {
        let m = constraint.particle - a;
        // A prescribed velocity leaves the point as the second step found it:
        // at rest there, it is at rest now (D^n = 0, not failed, so the model
        // left its D and failed as they were). A prescribed stress of the same
        // particle has an entry of its own.
        let velocity = matches!(constraint.field, Field::Velocity(_));
        if velocity && scratch.rest[m] == 1 && !out.active.contains(&m) {
            continue;
        }
        let material = cx.material.real(constraint.particle);
        let point = Point {
            stress: Tensor::<D>::from_fn(|c| out.stress[c][m]),
            kappa: out.kappa[m],
            damage: out.damage[m],
        };
        let quiet = out.failed[m] || material.at_rest(&point);
        if quiet && !out.active.contains(&m) {
            // At rest, with no rates kept, as the range outside the active one.
            continue;
        }
        let rates = if quiet {
            Default::default()
        } else {
            material.rates(&point)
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
pub(super) fn check<const D: usize, const INELASTIC: bool, O: Observer<D>>(
    cx: &StepContext<'_, D, impl Models, O>,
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
        & (!INELASTIC || *out.pristine || within(out.kappa, f64::MAX));
    // A pristine block's κ is +0 and none of its particles has failed.
    let failures = INELASTIC
        && !*out.pristine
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
