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
//!
//! The first step is in `first`, the second in `second`, the model's passes
//! of both in `model`, the prescribed fields and the checks that end a block
//! in `finish`, and the slicing of the scratch arrays in `slices`.

mod finish;
mod first;
mod model;
mod second;
mod slices;
mod traction;

use super::blocks::Block;
use super::rates::MaterialRates;
use super::scratch::Scratch;
use crate::balance::Balance;
use crate::boundary::Field;
use crate::dimension::{Dim, Dimension};
use crate::material::Models;
use crate::operators::Stencils;
use crate::scheme::observe::Observer;
use crate::state::State;
use finish::{check, constrain, keep_rates};
use first::first_step;
use second::second_step;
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
    /// (next - value at t^n) / dt: the rate of a prescribed traction.
    pub(super) rate: f64,
    /// The axes (bit a for axis a) along which the gradient takes `centred`
    /// as the particle's own value ([`crate::boundary::Prescribed::axes`]).
    pub(super) axes: u8,
}

/// The models of a block's points by their index in the block: the real
/// particles' or the virtual particles' from `first` on.
pub(super) struct Local<'a, Z> {
    models: &'a Z,
    first: usize,
    virtuals: bool,
}

// Copy and Clone by hand: `Z` need not be either.
impl<Z> Clone for Local<'_, Z> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<Z> Copy for Local<'_, Z> {}

impl<'a, Z: Models> Local<'a, Z> {
    /// The models of the real particles from `first` on.
    #[inline(always)]
    pub(super) fn reals(models: &'a Z, first: usize) -> Self {
        Self {
            models,
            first,
            virtuals: false,
        }
    }

    /// The models of the virtual particles from `first` on.
    #[inline(always)]
    pub(super) fn virtuals(models: &'a Z, first: usize) -> Self {
        Self {
            models,
            first,
            virtuals: true,
        }
    }

    /// The same models numbered from `offset` on.
    #[inline(always)]
    pub(super) fn from(self, offset: usize) -> Self {
        Self {
            first: self.first + offset,
            ..self
        }
    }

    /// The model of point `k`.
    #[inline(always)]
    pub(super) fn at(&self, k: usize) -> &'a Z::Model {
        if self.virtuals {
            self.models.virtual_(self.first + k)
        } else {
            self.models.real(self.first + k)
        }
    }

    /// The model of every point, if they all have the same.
    #[inline(always)]
    pub(super) fn uniform(&self) -> Option<&'a Z::Model> {
        self.models.uniform()
    }
}

/// What every block of one step reads.
pub(super) struct StepContext<'a, const D: usize, Z, O>
where
    Dim<D>: Dimension<D>,
{
    pub(super) dt: f64,
    /// Real particles per block ([`crate::scheme::Problem::block_len`]).
    pub(super) block_len: usize,
    /// The horizon of [`crate::material::Model::stiff`]: where a point's
    /// relaxation time is shorter, its source is integrated by backward Euler
    /// ([`crate::material::SourceIntegration::horizon`]).
    pub(super) horizon: f64,
    /// The models of the points: one, or one per zone.
    pub(super) material: &'a Z,
    pub(super) balance: &'a Balance<D>,
    pub(super) real_to_virtual: &'a Stencils<D>,
    pub(super) virtual_to_real: &'a Stencils<D>,
    pub(super) state: &'a State<D>,
    /// The material rates of `state`.
    pub(super) rates: &'a MaterialRates,
    /// The prescribed fields, sorted by particle.
    pub(super) constraints: &'a [Constraint],
    pub(super) bounds: (f64, f64),
    /// [`crate::scheme::Problem::traction_rates`].
    pub(super) traction_rates: bool,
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
    /// Whether κ and D are +0 and none has failed across the block: on entry
    /// of the state these arrays held before, on return of the new state.
    pub(super) pristine: &'a mut bool,
}

impl<const D: usize, Z, O> StepContext<'_, D, Z, O>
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

impl<S> Outcome<S> {
    /// The outcome of two consecutive parts of the body, `self` first.
    pub(super) fn then<const D: usize, O: Observer<D, Summary = S>>(self, next: Self) -> Self
    where
        Dim<D>: Dimension<D>,
    {
        Outcome {
            finite: self.finite & next.finite,
            failures: self.failures | next.failures,
            summary: O::then(self.summary, next.summary),
        }
    }
}

/// Both steps for the real particles of `block`, into `out`. `INELASTIC =
/// false` leaves out the source, the damage and the internal variables, which
/// vanish for the elastic material; the arithmetic of the rest is the same, so
/// an inelastic body below its yield stress gives the elastic bits.
///
/// Compiled also for x86-64 with AVX2 and FMA and chosen at run time where the
/// processor has them: the plain loops then run four lanes wide, and the
/// damage law's `mul_add`s are single instructions. Rust never fuses a
/// multiply and an add of its own, and `mul_add` rounds once in both
/// versions, so both give the same bits.
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
pub(super) fn advance<const D: usize, const INELASTIC: bool, Z: Models, O: Observer<D>>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
    out: &mut Out<'_, D>,
) -> Outcome<O::Summary>
where
    Dim<D>: Dimension<D>,
{
    let first = first_step::<D, INELASTIC, Z, O>(cx, block, scratch);
    second_step::<D, INELASTIC, Z, O>(cx, block, scratch, out, first);
    let constrained = constrain::<D, INELASTIC, Z, O>(cx, block, out);
    if INELASTIC {
        keep_rates::<D, Z, O>(cx, block, scratch, out, constrained);
    }
    check::<D, INELASTIC, O>(cx, block, scratch, out)
}
