//! The blocks of a fused step: ranges of real particles advanced together,
//! with the virtual particles their second step reads and the real particles
//! the first step of those reads.

use crate::operators::Stencils;
use std::ops::Range;

/// Real particles per block of the fused step in `D` dimensions, on a
/// lattice of `counts` sites along its axes (a bar's and a plane body's
/// blocks do not depend on them).
///
/// In 1D, 1024: a block's fields at its virtual particles (up to 13 arrays of
/// about 1024 values) stay in the core's cache. In 2D, 4096: a block of a
/// lattice is rows of it, and its steps reach a row of virtual and of real
/// particles beyond each side, which the next block computes again; and each
/// block runs through the step's code anew, about 50 KB, more than the
/// first-level instruction cache holds. Blocks of 1024 stepped a body 1000
/// particles wide as one row each, with two virtual particles per real one at
/// the half step. Blocks of 4096 take 11 % fewer instructions per
/// particle-step than those of 1024 on a body 300 wide, 25 % fewer on one 1000
/// wide, and run `tsph bench`'s 2D rows at 1e6 particles 1.16-1.41 times as
/// fast (`docs/performance.md`, "The plane-strain body").
///
/// In 3D, whole planes of the lattice across z, as many as make 4096 real
/// particles at least: a block's real particles read the cells of the planes
/// below and above, so that a block of m planes takes its half step at m + 1
/// planes of virtual particles (with cut-outs, which leave planes short of
/// particles, runs of a whole plane's length). A run of 4096 indices, under
/// half a plane of a 101³ lattice, read two planes of cells (24 500 virtual
/// particles, six per real one); one plane reads two, and `tsph bench` ran the
/// 101³ cube up to 1.9 times as fast (`docs/performance.md`, "The solid").
pub fn block_len<const D: usize>(counts: [usize; D]) -> usize {
    match D {
        1 => 1024,
        2 => 4096,
        _ => {
            let plane = counts[..2].iter().product::<usize>().max(1);
            plane * 4096usize.div_ceil(plane)
        }
    }
}

/// A block: its real particles, the virtual particles its second step reads
/// and the real particles their first step reads.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Block {
    pub(super) reals: Range<usize>,
    pub(super) virtuals: Range<usize>,
    pub(super) sources: Range<usize>,
    /// The reach of the first and of the second step's stencils ([`extent`]).
    pub(super) reach: [Reach; 2],
}

/// Target i of a block reads only sources in [i - behind, i + ahead].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Reach {
    behind: isize,
    ahead: isize,
}

/// The smallest range that holds both `a` and `b`; `a` if `b` is empty.
pub(super) fn hull(a: Range<usize>, b: Range<usize>) -> Range<usize> {
    match (a.is_empty(), b.is_empty()) {
        (_, true) => a,
        (true, false) => b,
        _ => a.start.min(b.start)..a.end.max(b.end),
    }
}

/// The targets of `targets` whose stencils (of reach `reach`) may read a source
/// of `sources`, as a range (empty at `targets.start` if none).
pub(super) fn reading(sources: Range<usize>, reach: Reach, targets: Range<usize>) -> Range<usize> {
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
fn extent<const D: usize>(stencils: &Stencils<D>, targets: Range<usize>) -> (Range<usize>, Reach) {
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

/// The blocks of `nr` real particles, `len` to a block.
pub(super) fn blocks<const D: usize>(
    nr: usize,
    len: usize,
    real_to_virtual: &Stencils<D>,
    virtual_to_real: &Stencils<D>,
) -> Vec<Block> {
    (0..nr)
        .step_by(len)
        .map(|a| {
            let reals = a..(a + len).min(nr);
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
