//! The stencils of a target set: storage and the queries the schemes make.

use super::neighbours::CellGrid;
use super::uniform::Uniform;
use super::{Interpolation, OperatorError};
use crate::kernel::Kernel;
use crate::particles::ParticleSet;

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
/// On a uniform lattice the interior stencils are all alike: a contiguous range
/// of targets whose stencils equal that of the middle target (same index shifts
/// j - i, weights within a relative 1e-13) shares one stored copy, and only the
/// targets outside it keep their own. This is what makes the memory of a bar
/// O(1) per particle for the stencils, and its interior loops plain.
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

/// One neighbour of a stencil: source index, interpolation weight, gradient weight.
pub type Neighbour<const D: usize> = (usize, f64, [f64; D]);

impl<const D: usize> Stencils<D> {
    /// Builds the corrected stencils of every target particle from the source
    /// particles within the kernel support `kernel.support() * h`. A contiguous
    /// range of targets whose stencils equal that of the middle target shares
    /// one stored copy ([`Stencils::uniform_range`]).
    pub fn build<K: Kernel<D>>(
        targets: &ParticleSet<D>,
        sources: &ParticleSet<D>,
        kernel: K,
        h: f64,
        interpolation: Interpolation,
    ) -> Result<Self, OperatorError> {
        let radius = kernel.support() * h;
        let grid = CellGrid::new(&sources.positions, radius);
        let mut found = Vec::new();
        let mut build_one = |st: &mut Stencils<D>, target: usize| -> Result<(), OperatorError> {
            let x_i = targets.positions[target];
            found.clear();
            grid.neighbours_within(&sources.positions, x_i, radius, &mut found);
            found.sort_unstable();
            st.push_target(target, x_i, &found, sources, (kernel, h, radius))?;
            if interpolation == Interpolation::Linear {
                st.correct_linearly(x_i, sources);
            }
            Ok(())
        };
        // The candidate uniform stencil: that of the middle target.
        let middle = targets.len() / 2;
        let candidate = if targets.len() >= Uniform::<D>::MIN_TARGETS {
            let mut canonical = Self::empty();
            build_one(&mut canonical, middle)?;
            Some(canonical)
        } else {
            None
        };
        let tolerance = candidate
            .as_ref()
            .map_or(0.0, |c| Uniform::tolerance(c, middle, targets, sources));
        let mut stencils = Self::empty();
        stencils.offsets.reserve(targets.len());
        let mut range: Option<(usize, usize)> = None;
        for target in 0..targets.len() {
            build_one(&mut stencils, target)?;
            let extends = range.is_none_or(|(_, hi)| hi == target);
            if let Some(canonical) = candidate.as_ref().filter(|_| extends) {
                if stencils.last_matches(target, canonical, middle, tolerance) {
                    stencils.pop_last();
                    range = Some(range.map_or((target, target + 1), |(lo, _)| (lo, target + 1)));
                }
            }
        }
        stencils.len = targets.len();
        stencils.shrink_to_fit();
        stencils.uniform = range
            .zip(candidate)
            .map(|(range, canonical)| Uniform::new(range, &canonical, middle));
        Ok(stencils)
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

    /// The explicit index of target i, or `None` inside the uniform range.
    #[inline]
    fn explicit(&self, i: usize) -> Option<usize> {
        match &self.uniform {
            Some(u) if i >= u.lo && i < u.hi => None,
            Some(u) if i >= u.hi => Some(i - (u.hi - u.lo)),
            _ => Some(i),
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
            None => {
                let u = self.uniform.as_ref().expect("a uniform range");
                for ((&shift, &w), g) in u.shift.iter().zip(&u.value).zip(&u.gradient) {
                    f((i as isize + shift) as usize, w, g);
                }
                u.self_gradient
            }
            Some(e) => {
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

    /// The targets `lo..hi` that share one stored stencil, if any.
    pub fn uniform_range(&self) -> Option<std::ops::Range<usize>> {
        self.uniform.as_ref().map(|u| u.lo..u.hi)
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
            + self
                .uniform
                .as_ref()
                .map_or(0, |u| u.shift.len() * (u.hi - u.lo))
    }

    /// Bytes held on the heap by the stencils.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.offsets.capacity() * size_of::<usize>()
            + self.neighbours.capacity() * size_of::<u32>()
            + self.value.capacity() * size_of::<f64>()
            + (self.gradient.capacity() + self.self_gradient.capacity()) * size_of::<[f64; D]>()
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

    /// For a target in the uniform range of a 1D set whose sources are
    /// consecutive: the first source index, the interpolation and derivative
    /// weights of the window of sources that starts there, and the self weight.
    /// `None` elsewhere, and in more than one dimension.
    #[inline]
    pub fn window(&self, i: usize) -> Option<(usize, &[f64], &[f64], f64)> {
        let u = self.uniform.as_ref().filter(|_| D == 1)?;
        if i < u.lo || i >= u.hi {
            return None;
        }
        let start = (i as isize + u.window?) as usize;
        Some((start, &u.value, &u.gradient_x, u.self_gradient[0]))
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
