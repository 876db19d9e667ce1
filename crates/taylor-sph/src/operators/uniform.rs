//! One stored copy of the interior stencil of a uniform lattice.
//!
//! On a uniform lattice the interior stencils are all alike: the targets of a
//! contiguous range whose stencils equal that of the middle target (the same
//! index shifts j - i, weights within a relative tolerance) share one copy.

use super::Stencils;
use crate::kernel::norm;
use crate::particles::ParticleSet;

/// The stencil shared by the targets `lo..hi`: target i has the neighbours
/// i + `shift[k]` with weights `value[k]` and `gradient[k]`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Uniform<const D: usize> {
    pub(super) lo: usize,
    pub(super) hi: usize,
    pub(super) shift: Vec<isize>,
    /// The first shift when the shifts are consecutive (a window of sources).
    pub(super) window: Option<isize>,
    /// The first gradient component of each neighbour, contiguous.
    pub(super) gradient_x: Vec<f64>,
    pub(super) value: Vec<f64>,
    pub(super) gradient: Vec<[f64; D]>,
    pub(super) self_gradient: [f64; D],
}

/// Relative tolerance within which a stencil counts as the uniform one, beyond
/// the round-off that positions carry ([`Uniform::tolerance`]).
const UNIFORM_TOLERANCE: f64 = 1e-13;

impl<const D: usize> Uniform<D> {
    /// Fewer targets than this keep their own stencils.
    pub(super) const MIN_TARGETS: usize = 16;

    /// The shared stencil of the targets `lo..hi`, that of target `middle`,
    /// the only one of `canonical`.
    pub(super) fn new((lo, hi): (usize, usize), canonical: &Stencils<D>, middle: usize) -> Self {
        let k = canonical.offsets[1];
        let shift: Vec<isize> = canonical.neighbours[..k]
            .iter()
            .map(|&j| j as isize - middle as isize)
            .collect();
        let window = shift
            .windows(2)
            .all(|p| p[1] == p[0] + 1)
            .then(|| shift.first().copied())
            .flatten();
        Uniform {
            lo,
            hi,
            window,
            gradient_x: canonical.gradient[..k].iter().map(|g| g[0]).collect(),
            shift,
            value: canonical.value[..k].to_vec(),
            gradient: canonical.gradient[..k].to_vec(),
            self_gradient: canonical.self_gradient[0],
        }
    }

    /// The relative tolerance within which a stencil is that of `canonical`
    /// (of target `middle`). Positions carry a round-off of eps |x|; their
    /// differences, which the weights depend on, carry it relative to the
    /// spacing. Stencils that differ by no more than that are the same
    /// stencil: 16 eps max|x| / r_min on top of [`UNIFORM_TOLERANCE`].
    pub(super) fn tolerance(
        canonical: &Stencils<D>,
        middle: usize,
        targets: &ParticleSet<D>,
        sources: &ParticleSet<D>,
    ) -> f64 {
        let x_max = targets
            .positions
            .iter()
            .chain(&sources.positions)
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let x_mid = targets.positions[middle];
        let r_min = canonical
            .neighbours
            .iter()
            .map(|&j| {
                let y = sources.positions[j as usize];
                norm(std::array::from_fn::<f64, D, _>(|a| y[a] - x_mid[a]))
            })
            .filter(|r| *r > 0.0)
            .fold(f64::INFINITY, f64::min);
        UNIFORM_TOLERANCE + 16.0 * f64::EPSILON * x_max / r_min
    }
}

impl<const D: usize> Stencils<D> {
    /// `middle` in `canonical` up to the shift of indices.
    pub(super) fn last_matches(
        &self,
        target: usize,
        canonical: &Stencils<D>,
        middle: usize,
        tolerance: f64,
    ) -> bool {
        let n = self.self_gradient.len();
        let range = self.offsets[n - 1]..self.offsets[n];
        let k = canonical.offsets[1];
        if range.len() != k {
            return false;
        }
        let scale = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let wscale = scale(&canonical.value[..k]);
        let gscale = canonical.gradient[..k]
            .iter()
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let close = |a: f64, b: f64, s: f64| (a - b).abs() <= tolerance * s;
        for (m, at) in range.enumerate() {
            let shift = self.neighbours[at] as isize - target as isize;
            if shift != canonical.neighbours[m] as isize - middle as isize
                || !close(self.value[at], canonical.value[m], wscale)
                || (0..D).any(|a| !close(self.gradient[at][a], canonical.gradient[m][a], gscale))
            {
                return false;
            }
        }
        (0..D).all(|a| {
            close(
                self.self_gradient[n - 1][a],
                canonical.self_gradient[0][a],
                gscale,
            )
        })
    }

    /// Removes the last explicit stencil.
    pub(super) fn pop_last(&mut self) {
        let n = self.self_gradient.len();
        let start = self.offsets[n - 1];
        self.neighbours.truncate(start);
        self.value.truncate(start);
        self.gradient.truncate(start);
        self.self_gradient.truncate(n - 1);
        self.offsets.truncate(n);
    }
}
