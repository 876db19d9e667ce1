//! The stencils of a target set: storage and the queries the schemes make.

use super::neighbours::CellGrid;
use super::uniform::{Candidate, Corners, Run, Uniform};
use super::{Interpolation, OperatorError};
use crate::kernel::Kernel;
use crate::particles::ParticleSet;
use rayon::prelude::*;
use std::ops::Range;

/// The corrected interpolation and gradient from a source set onto a target set,
/// stored contiguously: the neighbours of target `i` are
/// `neighbours[offsets[i]..offsets[i + 1]]`.
///
/// * Interpolation, eq. 27-28: f_I = sum_J Omega_J f_J W~_IJ, with Shepard weights
///   `value[k] = Omega_J W_IJ / sum_K Omega_K W_IK`, or linearly corrected ones
///   ([`Interpolation::Linear`]).
/// * Gradient, eq. 31-32 in D dimensions: grad f_I = sum_J g_IJ (f_J - f_I), with
///   `g_IJ = Omega_J B_I^{-1} grad W_IJ` and the correction matrix
///   `B_I = sum_J Omega_J grad W_IJ (x_J - x_I)^T`, so that the gradient of every
///   linear field is exact. Written as `sum_J g_IJ f_J + s_I f_I`, the self weight is
///   `s_I = -sum_J g_IJ`.
///
/// On a uniform lattice the interior stencils are all alike: the targets whose
/// stencils equal that of the middle target (the same index shifts j - i up to
/// one offset per run of consecutive targets, weights within a relative 1e-13)
/// share one stored copy, and only the others keep their own: a bar's ends, a
/// rectangle's edges. This is what makes the stencils' memory grow with the
/// boundary, not the body, and the interior loops plain.
#[derive(Debug, Clone, PartialEq)]
pub struct Stencils<const D: usize> {
    pub(super) len: usize,
    pub(super) uniform: Option<Uniform<D>>,
    /// The explicit stencils, of the targets outside the uniform range, in order.
    pub(super) offsets: Vec<usize>,
    pub(super) neighbours: Vec<u32>,
    pub(super) value: Vec<f64>,
    pub(super) gradient: Vec<[f64; D]>,
    pub(super) self_gradient: Vec<[f64; D]>,
}

/// The target whose stencil is the candidate for the uniform one: the middle
/// index of a bar; in more dimensions, of the targets nearest the centroid
/// (the middle index of a lattice may lie on its edge), the nearest with the
/// most neighbours, which `neighbours` counts: a hole at the centre puts the
/// nearest on its face.
fn middle_target<const D: usize>(
    targets: &ParticleSet<D>,
    neighbours: impl FnMut(usize) -> usize,
) -> usize {
    /// How many of the targets nearest the centroid are looked at.
    const NEAREST: usize = 64;
    let n = targets.len();
    if D == 1 || n == 0 {
        return n / 2;
    }
    let mut centre = [0.0; D];
    for p in &targets.positions {
        for (c, x) in centre.iter_mut().zip(p) {
            *c += x / n as f64;
        }
    }
    let distance =
        |p: &[f64; D]| -> f64 { p.iter().zip(&centre).map(|(x, c)| (x - c).powi(2)).sum() };
    let mut order: Vec<usize> = (0..n).collect();
    let by_distance = |a: &usize, b: &usize| {
        distance(&targets.positions[*a])
            .total_cmp(&distance(&targets.positions[*b]))
            .then(a.cmp(b))
    };
    let nearest = NEAREST.min(n);
    if nearest < n {
        order.select_nth_unstable_by(nearest - 1, by_distance);
    }
    order.truncate(nearest);
    order.sort_unstable_by(by_distance);
    let counts: Vec<usize> = order.iter().copied().map(neighbours).collect();
    let most = counts.iter().copied().max().unwrap_or(0);
    order[counts.iter().position(|&c| c == most).unwrap_or(0)]
}

/// The parts of a range of targets, in or between the runs of the uniform
/// stencil ([`Stencils::segments`]).
#[derive(Debug, Clone)]
pub struct Segments<'a> {
    /// The runs from the first that ends after `at`.
    runs: &'a [Run],
    at: usize,
    end: usize,
}

impl Iterator for Segments<'_> {
    type Item = (std::ops::Range<usize>, Option<isize>);

    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        if self.at >= self.end {
            return None;
        }
        let at = self.at;
        match self.runs.first().filter(|r| r.lo < self.end) {
            Some(run) if run.lo > at => {
                self.at = run.lo;
                Some((at..run.lo, None))
            }
            Some(run) => {
                self.at = run.hi.min(self.end);
                self.runs = &self.runs[1..];
                Some((at..self.at, Some(run.delta)))
            }
            None => {
                self.at = self.end;
                Some((at..self.end, None))
            }
        }
    }
}

/// The run of the uniform stencil in a bar's range of targets
/// ([`Stencils::one_run`]).
#[derive(Debug, Clone)]
pub struct OneRun<'a> {
    /// The targets of the run in the range (empty where it has none).
    pub run: std::ops::Range<usize>,
    /// The window of sources that the run's first target reads, if its
    /// sources are consecutive.
    pub window: Option<Window<'a>>,
}

/// The window of consecutive sources of a target of a 1D run: target
/// `run.start + t` reads the sources `start + t ..`.
#[derive(Debug, Clone, Copy)]
pub struct Window<'a> {
    /// The first source of the run's first target.
    pub start: usize,
    /// Interpolation weights.
    pub value: &'a [f64],
    /// Derivative weights.
    pub gradient: &'a [f64],
    /// The self weight of the derivative.
    pub self_gradient: f64,
}

/// The stencil that the runs of [`Stencils::uniform_runs`] share.
#[derive(Debug, Clone, Copy)]
pub struct UniformStencil<'a, const D: usize> {
    /// Source index minus target index minus the run's offset, per neighbour.
    pub shift: &'a [isize],
    /// Interpolation weights.
    pub value: &'a [f64],
    /// Gradient weights.
    pub gradient: &'a [[f64; D]],
    /// The self weight of the gradient.
    pub self_gradient: [f64; D],
    /// The stencil in the symmetric form of a cell's corners, where it has it.
    pub corners: Option<&'a Corners<D>>,
}

/// Targets per task of [`Stencils::build`].
const CHUNK: usize = 4096;

/// The stencils of consecutive targets: the explicit stencils of those that
/// do not match the candidate for the shared stencil, in order, and for each
/// target the offset by which it matches, if it does.
struct Chunk<const D: usize> {
    targets: Range<usize>,
    explicit: Stencils<D>,
    matches: Vec<Option<isize>>,
}

/// One neighbour of a stencil: source index, interpolation weight, gradient weight.
pub type Neighbour<const D: usize> = (usize, f64, [f64; D]);

impl<const D: usize> Stencils<D> {
    /// Builds the corrected stencils of every target particle from the source
    /// particles within the kernel support `kernel.support() * h`. The targets
    /// whose stencils equal that of the middle target, up to an offset of the
    /// source indices, share one stored copy, in runs of consecutive targets
    /// ([`Stencils::uniform_runs`]).
    pub fn build<K: Kernel<D>>(
        targets: &ParticleSet<D>,
        sources: &ParticleSet<D>,
        kernel: K,
        h: f64,
        interpolation: Interpolation,
    ) -> Result<Self, OperatorError> {
        let radius = kernel.support() * h;
        let grid = CellGrid::new(&sources.positions, radius);
        let one = |st: &mut Stencils<D>, target: usize, found: &mut Vec<u32>| {
            let x_i = targets.positions[target];
            found.clear();
            grid.neighbours_within(&sources.positions, x_i, radius, found);
            found.sort_unstable();
            st.push_target(target, x_i, found, sources, (kernel, h, radius))?;
            if interpolation == Interpolation::Linear {
                st.correct_linearly(x_i, sources);
            }
            Ok::<(), OperatorError>(())
        };
        // The candidate uniform stencil: that of the middle target.
        let middle = middle_target(targets, |target| {
            let mut near = Vec::new();
            grid.neighbours_within(
                &sources.positions,
                targets.positions[target],
                radius,
                &mut near,
            );
            near.len()
        });
        let candidate = if targets.len() >= Uniform::<D>::MIN_TARGETS {
            let mut canonical = Self::empty();
            one(&mut canonical, middle, &mut Vec::new())?;
            Some(canonical)
        } else {
            None
        };
        let matching = candidate
            .as_ref()
            .map(|c| Candidate::new(c, middle, targets, sources));
        // Each chunk's stencils, on the caller's rayon pool where it has
        // threads: a pure function of the chunk's targets, so the result does
        // not depend on the threads.
        let chunk = |range: Range<usize>| -> Result<Chunk<D>, OperatorError> {
            let (mut found, mut explicit) = (Vec::new(), Self::empty());
            let mut matches = Vec::with_capacity(range.len());
            for target in range.clone() {
                one(&mut explicit, target, &mut found)?;
                let delta = matching
                    .as_ref()
                    .and_then(|m| explicit.last_matches(target, m));
                if delta.is_some() {
                    explicit.pop_last();
                }
                matches.push(delta);
            }
            Ok(Chunk {
                targets: range,
                explicit,
                matches,
            })
        };
        let n = targets.len();
        let ranges = (0..n).step_by(CHUNK).map(|a| a..(a + CHUNK).min(n));
        let chunks: Vec<_> = if n > CHUNK && rayon::current_num_threads() > 1 {
            ranges
                .collect::<Vec<_>>()
                .into_par_iter()
                .map(chunk)
                .collect()
        } else {
            ranges.map(chunk).collect()
        };
        let tolerances = matching.as_ref().map(Candidate::tolerances);
        let (mut stencils, mut runs) =
            Self::from_chunks(chunks, |st, target| one(st, target, &mut Vec::new()))?;
        stencils.len = n;
        stencils.shrink_to_fit();
        runs.shrink_to_fit();
        stencils.uniform = candidate
            .zip(tolerances)
            .filter(|_| !runs.is_empty())
            .map(|(canonical, tolerances)| Uniform::new(runs, &canonical, middle, tolerances));
        Ok(stencils)
    }

    /// The explicit stencils and the runs of the shared stencil from the
    /// chunks' stencils, target by target in order; the first error in
    /// order. A target that matches a run that has ended keeps its own
    /// stencil, which `again` computes.
    fn from_chunks(
        chunks: Vec<Result<Chunk<D>, OperatorError>>,
        mut again: impl FnMut(&mut Self, usize) -> Result<(), OperatorError>,
    ) -> Result<(Self, Vec<Run>), OperatorError> {
        let mut stencils = Self::empty();
        let mut runs: Vec<Run> = Vec::new();
        for chunk in chunks {
            let chunk = chunk?;
            let mut own = 0..chunk.explicit.self_gradient.len();
            for (target, delta) in chunk.targets.zip(chunk.matches) {
                let Some(delta) = delta else {
                    let k = own
                        .next()
                        .expect("a stencil of its own where one does not match");
                    stencils.push_copy(&chunk.explicit, k);
                    continue;
                };
                match runs.last_mut() {
                    Some(run) if run.delta == delta && run.hi == target => run.hi += 1,
                    // A run that has ended is not resumed: in a bar the one
                    // run is the interior between the ends' own stencils.
                    Some(run) if run.delta == delta => again(&mut stencils, target)?,
                    last => {
                        let before = last.map_or(0, |r| r.before + (r.hi - r.lo));
                        runs.push(Run {
                            lo: target,
                            hi: target + 1,
                            delta,
                            before,
                        });
                    }
                }
            }
        }
        Ok((stencils, runs))
    }

    /// Appends the explicit stencil `k` of `other`.
    fn push_copy(&mut self, other: &Stencils<D>, k: usize) {
        let range = other.offsets[k]..other.offsets[k + 1];
        self.neighbours
            .extend_from_slice(&other.neighbours[range.clone()]);
        self.value.extend_from_slice(&other.value[range.clone()]);
        self.gradient.extend_from_slice(&other.gradient[range]);
        self.self_gradient.push(other.self_gradient[k]);
        self.offsets.push(self.neighbours.len());
    }

    /// No target yet.
    fn empty() -> Self {
        Stencils {
            len: 0,
            uniform: None,
            offsets: vec![0],
            neighbours: Vec::new(),
            value: Vec::new(),
            gradient: Vec::new(),
            self_gradient: Vec::new(),
        }
    }

    fn shrink_to_fit(&mut self) {
        self.offsets.shrink_to_fit();
        self.neighbours.shrink_to_fit();
        self.value.shrink_to_fit();
        self.gradient.shrink_to_fit();
        self.self_gradient.shrink_to_fit();
    }

    /// The explicit index of target i (`Ok`), or the offset of its run of the
    /// uniform stencil (`Err`).
    #[inline]
    fn explicit(&self, i: usize) -> Result<usize, isize> {
        match self.run_at(i) {
            Some(run) if i < run.hi => Err(run.delta),
            Some(run) => Ok(i - (run.before + (run.hi - run.lo))),
            None => Ok(i),
        }
    }

    /// Calls `f(j, w_ij, g_ij)` for every neighbour j of target i and returns the
    /// self weight s_i of the gradient.
    #[inline]
    pub fn for_each_neighbour(
        &self,
        i: usize,
        mut f: impl FnMut(usize, f64, &[f64; D]),
    ) -> [f64; D] {
        match self.explicit(i) {
            Err(delta) => {
                let u = self.uniform.as_ref().expect("a uniform stencil");
                let at = i as isize + delta;
                for ((&shift, &w), g) in u.shift.iter().zip(&u.value).zip(&u.gradient) {
                    f((at + shift) as usize, w, g);
                }
                u.self_gradient
            }
            Ok(e) => {
                let range = self.offsets[e]..self.offsets[e + 1];
                for ((&j, &w), g) in self.neighbours[range.clone()]
                    .iter()
                    .zip(&self.value[range.clone()])
                    .zip(&self.gradient[range])
                {
                    f(j as usize, w, g);
                }
                self.self_gradient[e]
            }
        }
    }

    /// The stencil of target i: (neighbour, interpolation weight, gradient weight)
    /// and the self weight of the gradient.
    pub fn stencil(&self, i: usize) -> (Vec<Neighbour<D>>, [f64; D]) {
        let mut out = Vec::new();
        let s = self.for_each_neighbour(i, |j, w, g| out.push((j, w, *g)));
        (out, s)
    }

    /// The runs of consecutive targets that share the stored uniform stencil,
    /// in order, each with the offset `delta` of its sources: target i of a
    /// run reads the sources i + delta + the shifts of [`Stencils::uniform_stencil`].
    pub fn uniform_runs(&self) -> impl Iterator<Item = (std::ops::Range<usize>, isize)> + '_ {
        self.uniform
            .iter()
            .flat_map(|u| u.runs.iter().map(|r| (r.lo..r.hi, r.delta)))
    }

    /// The parts of `targets` in order: a part of a run of the uniform
    /// stencil with the run's offset (`Some(delta)`), or a part between runs,
    /// whose targets keep their own stencils (`None`).
    #[inline]
    pub fn segments(&self, targets: std::ops::Range<usize>) -> Segments<'_> {
        let runs = self.uniform.as_ref().map_or(&[][..], |u| &u.runs[..]);
        let first = runs.partition_point(|r| r.hi <= targets.start);
        Segments {
            runs: &runs[first..],
            at: targets.start,
            end: targets.end,
        }
    }

    /// The uniform stencil: the index shifts of its sources, their
    /// interpolation and gradient weights, and the self weight of the
    /// gradient; `None` if no target shares it.
    pub fn uniform_stencil(&self) -> Option<UniformStencil<'_, D>> {
        self.uniform.as_ref().map(|u| UniformStencil {
            shift: &u.shift,
            value: &u.value,
            gradient: &u.gradient,
            self_gradient: u.self_gradient,
            corners: u.corners.as_ref(),
        })
    }

    /// Number of target particles.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is no target particle.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn counts(&self) -> impl Iterator<Item = usize> + '_ {
        let explicit = self.offsets.windows(2).map(|w| w[1] - w[0]);
        let uniform = self.uniform.iter().map(|u| u.shift.len());
        explicit.chain(uniform)
    }

    /// The smallest number of neighbours of any target.
    pub fn min_neighbours(&self) -> usize {
        self.counts().min().unwrap_or(0)
    }

    /// The largest number of neighbours of any target.
    pub fn max_neighbours(&self) -> usize {
        self.counts().max().unwrap_or(0)
    }

    /// Total number of (target, source) pairs.
    pub fn pairs(&self) -> usize {
        self.neighbours.len()
            + self.uniform.as_ref().map_or(0, |u| {
                u.shift.len() * u.runs.iter().map(|r| r.hi - r.lo).sum::<usize>()
            })
    }

    /// Bytes held on the heap by the stencils.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.offsets.capacity() * size_of::<usize>()
            + self.neighbours.capacity() * size_of::<u32>()
            + self.value.capacity() * size_of::<f64>()
            + (self.gradient.capacity() + self.self_gradient.capacity()) * size_of::<[f64; D]>()
            + self
                .uniform
                .as_ref()
                .map_or(0, |u| u.runs.capacity() * size_of::<Run>())
    }

    /// Corrected interpolation of a source field at the target `i` (eq. 27).
    #[inline]
    pub fn interpolate_at(&self, i: usize, source: &[f64]) -> f64 {
        let mut sum = 0.0;
        self.for_each_neighbour(i, |j, w, _| sum += w * source[j]);
        sum
    }

    /// Corrected interpolation of a source field at every target (eq. 27).
    pub fn interpolate(&self, source: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate().take(self.len()) {
            *o = self.interpolate_at(i, source);
        }
    }

    /// Corrected gradient at target `i` of a source field whose value at the
    /// target itself is `at_target` (eq. 31).
    #[inline]
    pub fn gradient_at(&self, i: usize, source: &[f64], at_target: f64) -> [f64; D] {
        let mut g = [0.0; D];
        let s = self.for_each_neighbour(i, |j, _, w| {
            for a in 0..D {
                g[a] += w[a] * source[j];
            }
        });
        for a in 0..D {
            g[a] += s[a] * at_target;
        }
        g
    }

    /// Corrected gradient at every target (eq. 31); `at_targets[i]` is the value of
    /// the field at target `i`.
    pub fn gradient(&self, source: &[f64], at_targets: &[f64], out: &mut [[f64; D]]) {
        for (i, o) in out.iter_mut().enumerate().take(self.len()) {
            *o = self.gradient_at(i, source, at_targets[i]);
        }
    }

    /// A bar's targets `targets` where the uniform stencil has one run (the
    /// interior, between the targets near the ends): the run's part in
    /// `targets`, and the window its first target reads if its sources are
    /// consecutive. `None` in more than one dimension or where the runs are
    /// not one.
    #[inline]
    pub fn one_run(&self, targets: &std::ops::Range<usize>) -> Option<OneRun<'_>> {
        let u = self.uniform.as_ref().filter(|_| D == 1)?;
        let [run] = &u.runs[..] else {
            return None;
        };
        let lo = run.lo.clamp(targets.start, targets.end);
        let hi = run.hi.clamp(lo, targets.end);
        let window = u.window.filter(|_| lo < hi).map(|w| Window {
            start: (lo as isize + run.delta + w) as usize,
            value: &u.value,
            gradient: &u.gradient_x,
            self_gradient: u.self_gradient[0],
        });
        Some(OneRun {
            run: lo..hi,
            window,
        })
    }
}

impl Stencils<1> {
    /// Corrected derivative d/dx at target `i` in 1D (eq. 31).
    #[inline]
    pub fn derivative_at(&self, i: usize, source: &[f64], at_target: f64) -> f64 {
        let mut g = 0.0;
        let s = self.for_each_neighbour(i, |j, _, w| g += w[0] * source[j]);
        g + s[0] * at_target
    }
}
