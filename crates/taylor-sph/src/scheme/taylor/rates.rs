//! The material rates the scheme keeps from one step to the next: what the
//! step that wrote a state found there (S and κ̇ at its points that are not
//! at rest, which blocks are pristine), read by the next step's first stage
//! instead of calling the model again at every point. They belong to the
//! scheme, not to the state: they are kept with the revision of the state
//! they were found at, and found again for a state of another (an edited
//! one, a restored one).

use super::blocks::Block;
use super::rest::moving_range;
use crate::dimension::{Dim, Dimension};
use crate::material::{Model, Models};
use crate::state::State;
use std::ops::Range;

/// The material rates of a state: at the particles of `active` (one range
/// per block), the source S and κ̇ of the material at each particle (zero at
/// a failed one); every other particle is at rest, with no rates.
#[derive(Debug, Clone, Default)]
pub(crate) struct MaterialRates {
    pub(crate) source: Vec<Vec<f64>>,
    pub(crate) kappa: Vec<f64>,
    pub(crate) active: Vec<Range<usize>>,
    /// Per block, of an inelastic body: whether κ and D are +0 and no
    /// particle has failed at every particle of the block
    /// ([`crate::state::pristine`]), so that its internal variables need not
    /// be read, nor written again where they stay so. All `false` for an
    /// elastic body.
    pub(crate) pristine: Vec<bool>,
}

impl MaterialRates {
    /// Arrays for the rates of `n` particles in `blocks` blocks, all zero;
    /// none for an elastic body (`inelastic` false).
    pub(crate) fn zeros<const D: usize>(n: usize, blocks: usize, inelastic: bool) -> Self
    where
        Dim<D>: Dimension<D>,
    {
        let n = if inelastic { n } else { 0 };
        Self {
            source: (0..Dim::<D>::STRESS.len())
                .filter(|_| inelastic)
                .map(|_| vec![0.0; n])
                .collect(),
            kappa: vec![0.0; n],
            active: vec![0..0; blocks],
            pristine: vec![false; blocks],
        }
    }

    /// Bytes held on the heap.
    pub(crate) fn heap_bytes(&self) -> usize {
        let arrays: usize = self.source.iter().map(|a| a.capacity() * 8).sum();
        arrays + self.kappa.capacity() * 8
    }
}

/// The rates of the state being stepped and of the one being built.
#[derive(Debug, Clone)]
pub(crate) struct KeptRates {
    /// The rates of the state of revision `of`.
    pub(crate) now: MaterialRates,
    /// The rates of the next state, written by the step.
    pub(crate) next: MaterialRates,
    /// The revision of the state `now` belongs to, if any.
    pub(crate) of: Option<u64>,
}

impl KeptRates {
    /// Rates for `n` particles in `blocks` blocks, of no state yet.
    pub(crate) fn new<const D: usize>(n: usize, blocks: usize, inelastic: bool) -> Self
    where
        Dim<D>: Dimension<D>,
    {
        Self {
            now: MaterialRates::zeros::<D>(n, blocks, inelastic),
            next: MaterialRates::zeros::<D>(n, blocks, inelastic),
            of: None,
        }
    }

    /// The rates of `state`: those kept, if they are its, else found anew.
    pub(crate) fn of<const D: usize, Z: Models>(
        &mut self,
        models: &Z,
        state: &State<D>,
        blocks: &[Block],
    ) -> &MaterialRates
    where
        Dim<D>: Dimension<D>,
    {
        if self.of != Some(state.revision) {
            find_rates(models, state, blocks, &mut self.now);
            self.of = Some(state.revision);
        }
        &self.now
    }

    /// After a step to the state of revision `revision`: its rates, written
    /// into `next`, become the kept ones.
    pub(crate) fn advance(&mut self, revision: u64) {
        std::mem::swap(&mut self.now, &mut self.next);
        self.of = Some(revision);
    }
}

/// Finds the material rates of `state` into `rates`: the particles that are
/// not at rest, block by block, the rates of those that have not failed, and
/// which blocks are pristine.
fn find_rates<const D: usize, Z: Models>(
    models: &Z,
    state: &State<D>,
    blocks: &[Block],
    rates: &mut MaterialRates,
) where
    Dim<D>: Dimension<D>,
{
    let mut rest = Vec::new();
    for source in rates.source.iter_mut() {
        source.fill(0.0);
    }
    rates.kappa.fill(0.0);
    for (b, block) in blocks.iter().enumerate() {
        let reals = block.reals.clone();
        rest.clear();
        rest.extend(
            reals
                .clone()
                .map(|i| u8::from(!state.failed[i] & models.real(i).at_rest(&state.point(i)))),
        );
        let moving = moving_range(&rest);
        for m in moving.clone() {
            let i = reals.start + m;
            if rest[m] == 0 && !state.failed[i] {
                let r = models.real(i).rates(&state.point(i));
                rates.kappa[i] = r.kappa;
                for (c, source) in rates.source.iter_mut().enumerate() {
                    source[i] = r.source[c];
                }
            }
        }
        rates.active[b] = moving;
        rates.pristine[b] = state.is_pristine(reals);
    }
}
