//! One stored copy of the interior stencil of a uniform lattice.
//!
//! On a uniform lattice the interior stencils are all alike: the targets whose
//! stencils equal that of the middle target (the same index shifts j - i up to
//! one offset, weights within a relative tolerance) share one copy. They come
//! in runs of consecutive targets with one offset each: one run in a bar, one
//! per row of a rectangle, whose rows differ in the offset between the target
//! and the source numbering.

use super::Stencils;
use crate::kernel::norm;
use crate::particles::ParticleSet;

/// Consecutive targets `lo..hi` of the shared stencil: target i has the
/// neighbours i + `delta` + `shift[k]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Run {
    pub(super) lo: usize,
    pub(super) hi: usize,
    pub(super) delta: isize,
    /// The targets of the runs before this one.
    pub(super) before: usize,
}

/// The stencil shared by the targets of `runs`: target i of a run has the
/// neighbours i + delta + `shift[k]` with weights `value[k]` and `gradient[k]`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Uniform<const D: usize> {
    /// In order of their targets.
    pub(super) runs: Vec<Run>,
    pub(super) shift: Vec<isize>,
    /// The first shift when the shifts are consecutive (a window of sources).
    pub(super) window: Option<isize>,
    /// The first gradient component of each neighbour, contiguous.
    pub(super) gradient_x: Vec<f64>,
    pub(super) value: Vec<f64>,
    pub(super) gradient: Vec<[f64; D]>,
    pub(super) self_gradient: [f64; D],
    /// The stencil in the form of a cell's corners, where it has it.
    pub(super) corners: Option<Corners<D>>,
}

/// A stencil of the `2^D` corners of a cell in its symmetric form: every
/// neighbour has the interpolation weight `weight`, and along axis a the
/// gradient weight `slope[a]` (> 0) where it lies above the target and
/// `-slope[a]` where below, so that the self weight of the gradient is 0.
/// Then the gathered value is `weight` times the sum of the corners' values,
/// and the gradient along a `slope[a]` times the sum of the upper corners'
/// values less that of the lower ones (`crate::scheme::gather`), in 18
/// additions in 3D where the weights of each neighbour take 64 operations.
///
/// The corrected stencil of a cell's centre or of an interior site has this
/// form exactly; computed from positions that carry round-off, its weights
/// differ from it by round-off (by up to 4e-14 of the weight on the 47³ cube
/// of `tsph bench`), as the stencils of a run differ from the one they
/// share. The form takes the means of the weights and of the slopes, and is
/// found where every weight lies within the tolerances of a run's stencil of
/// them ([`Candidate::tolerances`]).
///
/// Found only in 3D: the interior stencils of a lattice at h/dx = 0.6 have
/// this form in 2D too, but the 2D results are held to their bits (the
/// golden tests), which the sums in another order change.
#[derive(Debug, Clone, PartialEq)]
pub struct Corners<const D: usize> {
    /// The neighbour at corner c: bit a of c set where it lies above the
    /// target along axis a.
    pub by_corner: Vec<usize>,
    /// The interpolation weight of every neighbour.
    pub weight: f64,
    /// The magnitude of the gradient weights along each axis.
    pub slope: [f64; D],
}

impl<const D: usize> Corners<D> {
    /// The symmetric form of the stencil of interpolation weights `value`,
    /// gradient weights `gradient` and self weight `self_gradient`, if it has
    /// one within the tolerances `(value, gradient)` (in 3D).
    fn of(
        (value, gradient, self_gradient): (&[f64], &[[f64; D]], [f64; D]),
        (value_tolerance, gradient_tolerance): (f64, f64),
    ) -> Option<Self> {
        let k = 1usize << D;
        if D != 3 || value.len() != k {
            return None;
        }
        let weight = value.iter().sum::<f64>() / k as f64;
        let slope: [f64; D] =
            std::array::from_fn(|a| gradient.iter().map(|g| g[a].abs()).sum::<f64>() / k as f64);
        let mut by_corner = vec![usize::MAX; k];
        for (m, (w, g)) in value.iter().zip(gradient).enumerate() {
            let far =
                (0..D).any(|a| g[a] == 0.0 || (g[a].abs() - slope[a]).abs() > gradient_tolerance);
            if (w - weight).abs() > value_tolerance || far {
                return None;
            }
            let c = (0..D).filter(|&a| g[a] > 0.0).fold(0, |c, a| c | 1 << a);
            if by_corner[c] != usize::MAX {
                return None;
            }
            by_corner[c] = m;
        }
        // The self weight of the symmetric form is 0; the stencil's must be
        // within the round-off of the sum of its gradient weights.
        if self_gradient
            .iter()
            .any(|s| s.abs() > k as f64 * gradient_tolerance)
        {
            return None;
        }
        Some(Corners {
            by_corner,
            weight,
            slope,
        })
    }
}

/// Relative tolerance within which a stencil counts as the uniform one, beyond
/// the round-off that positions carry ([`Uniform::tolerance`]).
const UNIFORM_TOLERANCE: f64 = 1e-13;

impl<const D: usize> Uniform<D> {
    /// Fewer targets than this keep their own stencils.
    pub(super) const MIN_TARGETS: usize = 16;

    /// The shared stencil of the targets of `runs`, that of target `middle`,
    /// the only one of `canonical`.
    pub(super) fn new(
        runs: Vec<Run>,
        canonical: &Stencils<D>,
        middle: usize,
        tolerances: (f64, f64),
    ) -> Self {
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
        let (value, gradient) = (&canonical.value[..k], &canonical.gradient[..k]);
        Uniform {
            runs,
            window,
            corners: Corners::of((value, gradient, canonical.self_gradient[0]), tolerances),
            gradient_x: canonical.gradient[..k].iter().map(|g| g[0]).collect(),
            shift,
            value: canonical.value[..k].to_vec(),
            gradient: canonical.gradient[..k].to_vec(),
            self_gradient: canonical.self_gradient[0],
        }
    }
}

/// The largest magnitude of `values`.
fn largest<'v>(values: impl Iterator<Item = &'v f64>) -> f64 {
    values.fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The candidate for the shared stencil, that of the middle target, and the
/// tolerances within which another target's stencil is the same.
pub(super) struct Candidate<'a, const D: usize> {
    /// Holds one stencil: that of `middle`.
    stencils: &'a Stencils<D>,
    middle: usize,
    /// The absolute tolerances of the interpolation weights and of the
    /// gradient weights: [`Candidate::tolerance`] times the largest of each.
    value_tolerance: f64,
    gradient_tolerance: f64,
}

impl<'a, const D: usize> Candidate<'a, D> {
    /// The absolute tolerances within which an interpolation weight and a
    /// gradient weight are those of the candidate.
    pub(super) fn tolerances(&self) -> (f64, f64) {
        (self.value_tolerance, self.gradient_tolerance)
    }

    /// The candidate `canonical`, the stencil of target `middle`.
    pub(super) fn new(
        canonical: &'a Stencils<D>,
        middle: usize,
        targets: &ParticleSet<D>,
        sources: &ParticleSet<D>,
    ) -> Self {
        let tolerance = Self::tolerance(canonical, middle, targets, sources);
        let k = canonical.offsets[1];
        let value_scale = largest(canonical.value[..k].iter());
        let gradient_scale = largest(canonical.gradient[..k].iter().flatten());
        Candidate {
            stencils: canonical,
            middle,
            value_tolerance: tolerance * value_scale,
            gradient_tolerance: tolerance * gradient_scale,
        }
    }

    /// The relative tolerance within which a stencil is that of `canonical`
    /// (of target `middle`). Positions carry a round-off of eps |x|; their
    /// differences, which the weights depend on, carry it relative to the
    /// spacing. Stencils that differ by no more than that are the same
    /// stencil: 16 eps max|x| / r_min on top of [`UNIFORM_TOLERANCE`].
    fn tolerance(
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
    /// The run containing target i, or the last one before it.
    #[inline]
    pub(super) fn run_at(&self, i: usize) -> Option<&Run> {
        let runs = &self.uniform.as_ref()?.runs;
        let after = runs.partition_point(|r| r.lo <= i);
        after.checked_sub(1).map(|r| &runs[r])
    }

    /// The offset `delta` by which the last explicit stencil, of `target`, is
    /// that of the candidate (j - target = j' - middle + delta for every
    /// neighbour), if it is.
    pub(super) fn last_matches(
        &self,
        target: usize,
        candidate: &Candidate<'_, D>,
    ) -> Option<isize> {
        let (canonical, middle) = (candidate.stencils, candidate.middle);
        let n = self.self_gradient.len();
        let range = self.offsets[n - 1]..self.offsets[n];
        let k = canonical.offsets[1];
        if range.len() != k {
            return None;
        }
        let delta = (self.neighbours[range.start] as isize - target as isize)
            - (canonical.neighbours[0] as isize - middle as isize);
        let close = |a: f64, b: f64, tolerance: f64| (a - b).abs() <= tolerance;
        let (tv, tg) = (candidate.value_tolerance, candidate.gradient_tolerance);
        for (m, at) in range.enumerate() {
            let shift = self.neighbours[at] as isize - target as isize;
            if shift != canonical.neighbours[m] as isize - middle as isize + delta
                || !close(self.value[at], canonical.value[m], tv)
                || (0..D).any(|a| !close(self.gradient[at][a], canonical.gradient[m][a], tg))
            {
                return None;
            }
        }
        (0..D)
            .all(|a| {
                close(
                    self.self_gradient[n - 1][a],
                    canonical.self_gradient[0][a],
                    tg,
                )
            })
            .then_some(delta)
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
