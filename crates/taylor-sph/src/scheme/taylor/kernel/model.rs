//! The model's pass of each step: the rates and the damage at the points that
//! are not at rest, in loops of their own over a dense range.

use super::slices::{cut, cut_mut, reborrow, shared};
use super::{Local, PerStrain, PerStress};
use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::material::fails_at_rate;
use crate::material::{Model, Models, Point};
use std::ops::Range;

/// Whether most points of `range` are not at rest: then the model runs at
/// every point of the range, in one run of the loops the compiler vectorises,
/// rather than over each run of moving points alone (`rest::moving_runs`).
/// At a point at rest it gives what the pass as if at rest gave, to the bit:
/// no rates, D(κ) = 0, no failure.
#[inline(always)]
pub(super) fn dense(rest: &[u8], range: &Range<usize>) -> bool {
    let at_rest: usize = rest[range.clone()].iter().map(|&r| usize::from(r)).sum();
    2 * at_rest < range.len()
}

/// Whether a point of `range` with accumulated strain `kappa` may be stiff
/// over `horizon` (eq. I2): then a step's pass tests each point, and takes the
/// branch to backward Euler at those that are. Never where the horizon is 0,
/// the explicit source. One model everywhere answers from the least and the
/// largest κ of the range ([`Model::may_be_stiff`]); zones, point by point.
/// Where `PRISTINE`, every κ of the range is +0 and `kappa` is not read.
#[inline(always)]
pub(super) fn any_stiff<const D: usize, Z: Models, const PRISTINE: bool>(
    models: Local<'_, Z>,
    kappa: &[f64],
    range: Range<usize>,
    horizon: f64,
) -> bool
where
    Dim<D>: Dimension<D>,
{
    if horizon == 0.0 || range.is_empty() {
        return false;
    }
    let kappa = if PRISTINE {
        &[][..]
    } else {
        &kappa[range.clone()]
    };
    if let Some(model) = models.uniform() {
        let extremes = if PRISTINE {
            (0.0, 0.0)
        } else {
            extremes(kappa)
        };
        return model.may_be_stiff::<D>(extremes, horizon);
    }
    let models = models.from(range.start);
    // A fold with `|`, not `any`: no early exit, so that the loop vectorises.
    (0..range.len()).fold(false, |stiff, k| {
        stiff
            | models
                .at(k)
                .stiff::<D>(or_zero::<PRISTINE>(kappa, k), horizon)
    })
}

/// `values[k]`, or +0 where `PRISTINE` (every value is +0, and `values` is
/// not read): a constant the compiler folds into the tests.
#[inline(always)]
pub(super) fn or_zero<const PRISTINE: bool>(values: &[f64], k: usize) -> f64 {
    if PRISTINE {
        0.0
    } else {
        values[k]
    }
}

/// Lanes of [`extremes`].
const LANES: usize = 4;

/// The least and the largest of `values` (not empty, never NaN), in
/// [`LANES`] lanes: selects, one vector instruction each, where a fold of
/// `min` and `max` would run point by point.
#[inline(always)]
fn extremes(values: &[f64]) -> (f64, f64) {
    let (chunks, rest) = values.as_chunks::<LANES>();
    let (mut lo, mut hi) = ([values[0]; LANES], [values[0]; LANES]);
    for chunk in chunks {
        for k in 0..LANES {
            lo[k] = if chunk[k] < lo[k] { chunk[k] } else { lo[k] };
            hi[k] = if chunk[k] > hi[k] { chunk[k] } else { hi[k] };
        }
    }
    for &v in rest {
        lo[0] = if v < lo[0] { v } else { lo[0] };
        hi[0] = if v > hi[0] { v } else { hi[0] };
    }
    (
        lo.into_iter().fold(lo[0], f64::min),
        hi.into_iter().fold(hi[0], f64::max),
    )
}

/// The fewest points of a pass that looks for the short path of the damage
/// law, and of a new state's pass that takes its parts in loops of their own:
/// in shorter passes (section 4.3's bar has them) the scans cost more than
/// they save, and the code of more loops is fetched for lanes seldom filled.
const FEW: usize = 64;

/// The one model of the points whose accumulated strains are `kappa`, if
/// their damage may take the short path ([`Model::damage_is_short`] at the
/// largest): a pass then needs no test of the other ranges of the damage law.
#[inline(always)]
fn short_damage<'a, Z: Models>(models: Local<'a, Z>, kappa: &[f64]) -> Option<&'a Z::Model> {
    let model = models.uniform()?;
    // A model without damage has no short path: no scan of κ for it.
    let short = model.damage_limits().is_some()
        && kappa.len() >= FEW
        && model.damage_is_short(extremes(kappa).1);
    short.then_some(model)
}

/// D = max(D(κ), D before) at the points of a pass, at most 1 where
/// `CAPPED`: from their accumulated strains `kappa` and their damage `before`
/// into `damage`, by the short path where every point may take it
/// ([`short_damage`]). Plain loops, not closures: a closure not inlined into
/// the step is compiled without its AVX2 and FMA.
#[inline(always)]
fn damage_pass<Z: Models, const CAPPED: bool>(
    models: Local<'_, Z>,
    kappa: &[f64],
    before: &[f64],
    damage: &mut [f64],
) {
    let n = damage.len();
    let (kappa, before) = (&kappa[..n], &before[..n]);
    if let Some(model) = short_damage(models, kappa) {
        for k in 0..n {
            damage[k] = grown::<_, true, CAPPED>(model, kappa[k], before[k]);
        }
    } else {
        for k in 0..n {
            damage[k] = grown::<_, false, CAPPED>(models.at(k), kappa[k], before[k]);
        }
    }
}

/// max(D(κ), `before`) of `material`, at most 1 where `CAPPED`; D(κ) by
/// [`Model::damage_short`] where `SHORT`.
#[inline(always)]
fn grown<M: Model, const SHORT: bool, const CAPPED: bool>(
    material: &M,
    kappa: f64,
    before: f64,
) -> f64 {
    let law = if SHORT {
        material.damage_short(kappa)
    } else {
        material.damage(kappa)
    };
    let damage = law.max(before);
    if CAPPED {
        damage.min(1.0)
    } else {
        damage
    }
}

/// The virtual points of a block at the half step, for the model pass.
pub(super) struct HalfPoints<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    pub(super) stress: PerStress<D, &'a [f64]>,
    pub(super) kappa: &'a [f64],
    /// D^n interpolated.
    pub(super) damage: &'a [f64],
    pub(super) damage_half: &'a mut [f64],
    pub(super) kappa_rate_half: &'a mut [f64],
    pub(super) source_half: PerStress<D, &'a mut [f64]>,
}

impl<'a, const D: usize> HalfPoints<'a, D>
where
    Dim<D>: Dimension<D>,
{
    /// The points `range`, numbered from 0, borrowed for one pass, every
    /// slice of the range's length: a loop over them then needs no bounds
    /// checks, and vectorises.
    #[inline(always)]
    fn cut(&mut self, range: Range<usize>) -> HalfPoints<'_, D> {
        HalfPoints {
            stress: cut(shared(self.stress.as_ref()), &range),
            kappa: &self.kappa[range.clone()],
            damage: &self.damage[range.clone()],
            damage_half: &mut self.damage_half[range.clone()],
            kappa_rate_half: &mut self.kappa_rate_half[range.clone()],
            source_half: cut_mut(reborrow::<D, _>(self.source_half.as_mut()), &range),
        }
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

/// The model at every virtual point of `range` at the half step: the damage,
/// then the rates, in a loop of their own.
#[inline(always)]
pub(super) fn half_step_model_dense<const D: usize, Z: Models>(
    models: Local<'_, Z>,
    range: Range<usize>,
    points: &mut HalfPoints<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    let n = range.len();
    let models = models.from(range.start);
    let mut points = points.cut(range);
    // D^{n+1/2} = max(D(κ^{n+1/2}), D^n), at most 1.
    damage_pass::<_, true>(models, points.kappa, points.damage, points.damage_half);
    for k in 0..n {
        points.rates_at(models.at(k), k);
    }
}

/// The real points of a block after the second step, for the model pass.
pub(super) struct NewPoints<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// Young's modulus and Poisson's ratio, for the dissipation.
    pub(super) moduli: (f64, f64),
    pub(super) dt: f64,
    pub(super) strain_now: PerStrain<D, &'a [f64]>,
    pub(super) kappa_now: &'a [f64],
    pub(super) damage_now: &'a [f64],
    pub(super) failed_now: &'a [bool],
    pub(super) stress: PerStress<D, &'a mut [f64]>,
    pub(super) strain: PerStrain<D, &'a mut [f64]>,
    pub(super) kappa: &'a mut [f64],
    pub(super) damage: &'a mut [f64],
    pub(super) failed: &'a mut [bool],
    pub(super) source: PerStress<D, &'a mut [f64]>,
    pub(super) kappa_rate: &'a mut [f64],
    pub(super) dissipation: &'a mut [f64],
    /// The damage rate at the new state, between two passes.
    pub(super) damage_rate: &'a mut [f64],
}

impl<'a, const D: usize> NewPoints<'a, D>
where
    Dim<D>: Dimension<D>,
{
    /// The points `range`, numbered from 0, as [`HalfPoints::cut`].
    #[inline(always)]
    fn cut(&mut self, range: Range<usize>) -> NewPoints<'_, D> {
        NewPoints {
            moduli: self.moduli,
            dt: self.dt,
            strain_now: cut(shared(self.strain_now.as_ref()), &range),
            kappa_now: &self.kappa_now[range.clone()],
            damage_now: &self.damage_now[range.clone()],
            failed_now: &self.failed_now[range.clone()],
            stress: cut_mut(reborrow::<D, _>(self.stress.as_mut()), &range),
            strain: cut_mut(reborrow::<D, _>(self.strain.as_mut()), &range),
            kappa: &mut self.kappa[range.clone()],
            damage: &mut self.damage[range.clone()],
            failed: &mut self.failed[range.clone()],
            source: cut_mut(reborrow::<D, _>(self.source.as_mut()), &range),
            kappa_rate: &mut self.kappa_rate[range.clone()],
            dissipation: &mut self.dissipation[range.clone()],
            damage_rate: &mut self.damage_rate[range.clone()],
        }
    }

    /// The rates at point m of the new state with its D^{n+1}, as if it lived
    /// on, with the dissipation and the damage rate. No test of `failed`
    /// here: [`NewPoints::settle_at`] zeroes the rates of every dead point,
    /// failed before or now (one that had failed has D = 1 and no rates
    /// anyway), and the loop is of the shape of the half step's, which
    /// vectorises.
    #[inline(always)]
    fn rates_at<M: Model>(&mut self, material: &M, m: usize) {
        let point = Point {
            stress: Tensor::<D>::from_fn(|c| self.stress[c][m]),
            kappa: self.kappa[m],
            damage: self.damage[m],
        };
        let rates = material.rates(&point);
        for c in 0..Dim::<D>::STRESS.len() {
            self.source[c][m] = rates.source[c];
        }
        self.kappa_rate[m] = rates.kappa;
        self.damage_rate[m] = rates.damage;
        self.dissipation[m] = rates.dissipation(&point.stress, point.damage, self.moduli);
    }

    /// The new state at point m: one that had failed, or fails within the
    /// next step and fails now ([`fails_at_rate`]), is dead, with no stress,
    /// no rates and D = 1; the rates of the others, which the next step and
    /// the energy account read, are kept.
    #[inline(always)]
    fn settle_at<M: Model>(&mut self, material: &M, m: usize) {
        let (kappa, damage) = (self.kappa[m], self.damage[m]);
        let dead = self.failed_now[m]
            | fails_at_rate(material, (kappa, damage), self.damage_rate[m], self.dt);
        for c in 0..Dim::<D>::STRESS.len() {
            let (stress, source) = (self.stress[c][m], self.source[c][m]);
            self.stress[c][m] = if dead { 0.0 } else { stress };
            self.source[c][m] = if dead { 0.0 } else { source };
        }
        let (kappa_rate, dissipation) = (self.kappa_rate[m], self.dissipation[m]);
        self.damage[m] = if dead { 1.0 } else { damage };
        self.failed[m] = dead;
        self.kappa_rate[m] = if dead { 0.0 } else { kappa_rate };
        self.dissipation[m] = if dead { 0.0 } else { dissipation };
    }

    /// A point that had failed stays frozen, its strain and κ with it.
    #[inline(always)]
    fn freeze_at(&mut self, m: usize) {
        let frozen = self.failed_now[m];
        // Both values read before one is chosen: a select, not a branch.
        for c in 0..Dim::<D>::STRAIN.len() {
            let (now, new) = (self.strain_now[c][m], self.strain[c][m]);
            self.strain[c][m] = if frozen { now } else { new };
        }
        let (now, new) = (self.kappa_now[m], self.kappa[m]);
        self.kappa[m] = if frozen { now } else { new };
    }
}

/// The model at every real point of `range` after the second step, in loops
/// of their own: the damage and the rates as if every point lived on, which
/// vectorise; then which points are dead, and the frozen ones, if the range
/// has any. In one loop with the choices of the dead points the rates stay
/// scalar: LLVM's cost model does not find four lanes of it worth their cost.
#[inline(always)]
pub(super) fn new_state_model_dense<const D: usize, Z: Models>(
    models: Local<'_, Z>,
    range: Range<usize>,
    points: &mut NewPoints<'_, D>,
) where
    Dim<D>: Dimension<D>,
{
    let n = range.len();
    let models = models.from(range.start);
    let mut points = points.cut(range);
    // D^{n+1} = max(D(κ^{n+1}), D^n): 1 where the point had failed, for it
    // failed with D = 1. No test of `failed` here: the loop vectorises.
    damage_pass::<_, false>(models, points.kappa, points.damage_now, points.damage);
    if n < FEW {
        // A short pass fetches less code, and scans nothing, in one loop.
        for m in 0..n {
            let model = models.at(m);
            points.rates_at(model, m);
            points.settle_at(model, m);
            points.freeze_at(m);
        }
        return;
    }
    for m in 0..n {
        points.rates_at(models.at(m), m);
    }
    for m in 0..n {
        points.settle_at(models.at(m), m);
    }
    if points.failed_now.iter().any(|&f| f) {
        for m in 0..n {
            points.freeze_at(m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::extremes;
    use proptest::prelude::*;

    proptest! {
        /// Any length, whole chunks of lanes or not, the extremes anywhere.
        #[test]
        fn the_extremes_are_the_least_and_the_largest_value(
            values in proptest::collection::vec(-1e3f64..1e3, 1..40),
        ) {
            let least = values.iter().copied().fold(f64::INFINITY, f64::min);
            let largest = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            prop_assert_eq!(extremes(&values), (least, largest));
        }
    }
}
