//! What watches a step's new state while the step writes it: a diagnostic
//! (the energy account) sees each block of the new state while it is in the
//! core's cache, without the scheme knowing what it computes.

use crate::dimension::{Dim, Dimension};
use std::ops::Range;

/// One block of the new state of a step, as the step hands it to an
/// [`Observer`]: consecutive real particles from `start`.
#[derive(Debug)]
pub struct BlockView<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// The index of the block's first particle.
    pub start: usize,
    /// Whether the material is inelastic; if not, the internal variables are
    /// not read.
    pub inelastic: bool,
    /// The velocity components.
    pub velocity: [&'a [f64]; D],
    /// The stress components.
    pub stress: <Dim<D> as Dimension<D>>::PerStress<&'a [f64]>,
    /// κ.
    pub kappa: &'a [f64],
    /// D.
    pub damage: &'a [f64],
    /// Whether each particle has failed.
    pub failed: &'a [bool],
    /// The rate of energy dissipated per unit volume at the particles of
    /// `flowing` (0 at those at rest and the failed ones there).
    pub dissipation: &'a [f64],
    /// The particles outside which none flows (block indices).
    pub flowing: Range<usize>,
}

/// What watches each block of a step's new state and sums up the blocks.
pub trait Observer<const D: usize>: Sync
where
    Dim<D>: Dimension<D>,
{
    /// What it makes of a block.
    type Summary: Copy + Default + Send;
    /// Watches one block.
    fn block(&self, view: &BlockView<'_, D>) -> Self::Summary;
    /// The summary of two consecutive parts of the body, `first` first.
    fn then(first: Self::Summary, next: Self::Summary) -> Self::Summary;
}

/// An observer that watches nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unobserved;

impl<const D: usize> Observer<D> for Unobserved
where
    Dim<D>: Dimension<D>,
{
    type Summary = ();
    fn block(&self, _view: &BlockView<'_, D>) {}
    fn then(_first: (), _next: ()) {}
}
