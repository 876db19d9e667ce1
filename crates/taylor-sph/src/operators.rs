//! Corrected SPH operators from one particle set to another, stored as compact stencils.
//!
//! With a Lagrangian kernel (paper, section 3.2.1) the neighbours never change,
//! so every weight of the corrected interpolation (eq. 27-28) and of the
//! first-order corrected gradient (eq. 31-32) is computed once, here.

use crate::kernel::{norm, Kernel};
use crate::particles::ParticleSet;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use thiserror::Error;

/// Which correction the interpolation carries.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// Shepard's zeroth-order correction, eq. 27-28: exact for constant fields.
    /// On a stencil that is not symmetric (near the ends of a bar) it is first
    /// order only, which limits the global accuracy to O(dx) on fine grids.
    #[default]
    Shepard,
    /// First-order correction: weights Omega_J W_IJ (alpha + beta . (x_J - x_I))
    /// with alpha, beta chosen so that linear fields are exact. Identical to
    /// Shepard on a symmetric stencil; where the neighbours cannot fix a linear
    /// field (a single neighbour, or all on one line in 2D), it falls back to
    /// Shepard.
    Linear,
}

/// Why a set of corrected weights could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OperatorError {
    /// The kernel support of a target particle holds no source particle with a
    /// positive weight, so the Shepard denominator of eq. 28 vanishes.
    #[error("particle {target} at {position:?} has no neighbour inside the kernel support (radius {radius:.6e} m)")]
    NoNeighbours {
        target: usize,
        position: Vec<f64>,
        radius: f64,
    },
    /// The gradient correction matrix of eq. 32 is singular: the neighbours do
    /// not span the D directions (too few of them, or all on one line or plane).
    #[error("particle {target} at {position:?} has {neighbours} neighbours that do not span every direction: the gradient correction (eq. 32) is singular")]
    SingularCorrection {
        target: usize,
        position: Vec<f64>,
        neighbours: usize,
    },
}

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
    len: usize,
    uniform: Option<Uniform<D>>,
    /// The explicit stencils, of the targets outside the uniform range, in order.
    offsets: Vec<usize>,
    neighbours: Vec<u32>,
    value: Vec<f64>,
    gradient: Vec<[f64; D]>,
    self_gradient: Vec<[f64; D]>,
}

/// The stencil shared by the targets `lo..hi`: target i has the neighbours
/// i + shift[k] with weights value[k] and gradient[k].
#[derive(Debug, Clone, PartialEq)]
struct Uniform<const D: usize> {
    lo: usize,
    hi: usize,
    shift: Vec<isize>,
    /// The first shift when the shifts are consecutive (a window of sources).
    window: Option<isize>,
    /// The first gradient component of each neighbour, contiguous.
    gradient_x: Vec<f64>,
    value: Vec<f64>,
    gradient: Vec<[f64; D]>,
    self_gradient: [f64; D],
}

/// One neighbour of a stencil: source index, interpolation weight, gradient weight.
pub type Neighbour<const D: usize> = (usize, f64, [f64; D]);

/// Relative tolerance within which a stencil counts as the uniform one, beyond
/// the round-off that positions carry (see `Stencils::build`).
const UNIFORM_TOLERANCE: f64 = 1e-13;

impl<const D: usize> Stencils<D> {
    /// Builds the corrected stencils of every target particle from the source
    /// particles within the kernel support `kernel.support() * h`.
    pub fn build<K: Kernel<D>>(
        targets: &ParticleSet<D>,
        sources: &ParticleSet<D>,
        kernel: K,
        h: f64,
        interpolation: Interpolation,
    ) -> Result<Self, OperatorError> {
        let radius = kernel.support() * h;
        let grid = CellGrid::new(&sources.positions, radius);
        let empty = || Stencils {
            len: 0,
            uniform: None,
            offsets: vec![0],
            neighbours: Vec::new(),
            value: Vec::new(),
            gradient: Vec::new(),
            self_gradient: Vec::new(),
        };
        let mut found = Vec::new();
        let mut build_one = |st: &mut Stencils<D>, target: usize| -> Result<(), OperatorError> {
            let x_i = targets.positions[target];
            found.clear();
            grid.neighbours_within(&sources.positions, x_i, radius, &mut found);
            found.sort_unstable();
            st.push_target(target, x_i, &found, sources, kernel, h, radius)?;
            if interpolation == Interpolation::Linear {
                st.correct_linearly(x_i, sources);
            }
            Ok(())
        };
        // The candidate uniform stencil: that of the middle target.
        let middle = targets.len() / 2;
        let mut canonical = empty();
        if targets.len() >= 16 {
            build_one(&mut canonical, middle)?;
        }
        // Positions carry a round-off of eps |x|; their differences, which the
        // weights depend on, carry it relative to the spacing. Stencils that differ
        // by no more than that are the same stencil: 16 eps max|x| / r_min.
        let x_max = targets
            .positions
            .iter()
            .chain(&sources.positions)
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let r_min = if targets.len() >= 16 {
            let x_mid = targets.positions[middle];
            canonical
                .neighbours
                .iter()
                .map(|&j| {
                    let y = sources.positions[j as usize];
                    norm(std::array::from_fn::<f64, D, _>(|a| y[a] - x_mid[a]))
                })
                .filter(|r| *r > 0.0)
                .fold(f64::INFINITY, f64::min)
        } else {
            f64::INFINITY
        };
        let tolerance = UNIFORM_TOLERANCE + 16.0 * f64::EPSILON * x_max / r_min;
        let mut stencils = empty();
        stencils.offsets.reserve(targets.len());
        let mut range: Option<(usize, usize)> = None;
        for target in 0..targets.len() {
            build_one(&mut stencils, target)?;
            let extends = match range {
                None => true,
                Some((_, hi)) => hi == target,
            };
            if targets.len() >= 16
                && extends
                && stencils.last_matches(target, &canonical, middle, tolerance)
            {
                stencils.pop_last();
                range = Some(range.map_or((target, target + 1), |(lo, _)| (lo, target + 1)));
            }
        }
        stencils.len = targets.len();
        stencils.offsets.shrink_to_fit();
        stencils.neighbours.shrink_to_fit();
        stencils.value.shrink_to_fit();
        stencils.gradient.shrink_to_fit();
        stencils.self_gradient.shrink_to_fit();
        if let Some((lo, hi)) = range {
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
            stencils.uniform = Some(Uniform {
                lo,
                hi,
                window,
                gradient_x: canonical.gradient[..k].iter().map(|g| g[0]).collect(),
                shift,
                value: canonical.value[..k].to_vec(),
                gradient: canonical.gradient[..k].to_vec(),
                self_gradient: canonical.self_gradient[0],
            });
        }
        Ok(stencils)
    }

    /// Whether the last explicit stencil, of `target`, equals the stencil of
    /// `middle` in `canonical` up to the shift of indices.
    fn last_matches(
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
    fn pop_last(&mut self) {
        let n = self.self_gradient.len();
        let start = self.offsets[n - 1];
        self.neighbours.truncate(start);
        self.value.truncate(start);
        self.gradient.truncate(start);
        self.self_gradient.truncate(n - 1);
        self.offsets.truncate(n);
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

    #[allow(clippy::too_many_arguments)]
    fn push_target<K: Kernel<D>>(
        &mut self,
        target: usize,
        x_i: [f64; D],
        found: &[u32],
        sources: &ParticleSet<D>,
        kernel: K,
        h: f64,
        radius: f64,
    ) -> Result<(), OperatorError> {
        let start = self.neighbours.len();
        let mut shepard = 0.0;
        let mut correction = SMatrix::<f64, D, D>::zeros();
        for &j in found {
            let j_us = j as usize;
            let x_j = sources.positions[j_us];
            let omega = sources.volumes[j_us];
            let x_ij: [f64; D] = std::array::from_fn(|a| x_i[a] - x_j[a]);
            let w = omega * kernel.value(norm(x_ij), h);
            let grad_w = SVector::<f64, D>::from(kernel.gradient(x_ij, h)) * omega;
            let x_ji = -SVector::<f64, D>::from(x_ij);
            correction += grad_w * x_ji.transpose();
            shepard += w;
            self.neighbours.push(j);
            self.value.push(w);
            self.gradient.push(grad_w.into());
        }
        let position = || x_i.to_vec();
        if shepard <= 0.0 {
            return Err(OperatorError::NoNeighbours {
                target,
                position: position(),
                radius,
            });
        }
        // A condition number (Frobenius) above 1e10 leaves fewer than six
        // significant digits in the weights: treat it as singular.
        let inverse = correction
            .try_inverse()
            .filter(|inv| (inv.norm() * correction.norm()).is_finite())
            .filter(|inv| inv.norm() * correction.norm() < 1e10)
            .ok_or_else(|| OperatorError::SingularCorrection {
                target,
                position: position(),
                neighbours: found.len(),
            })?;
        let mut self_weight = SVector::<f64, D>::zeros();
        for k in start..self.neighbours.len() {
            self.value[k] /= shepard;
            let g = inverse * SVector::<f64, D>::from(self.gradient[k]);
            self_weight -= g;
            self.gradient[k] = g.into();
        }
        self.self_gradient.push(self_weight.into());
        self.offsets.push(self.neighbours.len());
        Ok(())
    }

    /// Replaces the Shepard weights of `target` by first-order corrected ones,
    /// phi_J = w_J (alpha + beta . d_J) with d_J = x_J - x_I and w_J the Shepard
    /// weights: sum phi_J = 1 and sum phi_J d_J = 0 give, with the moments
    /// m0 = sum w, m1 = sum w d, M2 = sum w d d^T,
    /// alpha = 1 / (m0 - m1^T M2^-1 m1) and beta = -alpha M2^-1 m1.
    fn correct_linearly(&mut self, x_i: [f64; D], sources: &ParticleSet<D>) {
        let e = self.self_gradient.len() - 1;
        let range = self.offsets[e]..self.offsets[e + 1];
        let offset = |k: usize| {
            let x_j = sources.positions[self.neighbours[k] as usize];
            SVector::<f64, D>::from(std::array::from_fn(|a| x_j[a] - x_i[a]))
        };
        let (mut m0, mut m1, mut m2) = (
            0.0,
            SVector::<f64, D>::zeros(),
            SMatrix::<f64, D, D>::zeros(),
        );
        for k in range.clone() {
            let (w, d) = (self.value[k], offset(k));
            m0 += w;
            m1 += d * w;
            m2 += d * d.transpose() * w;
        }
        let Some(inverse) = m2.try_inverse().filter(|inv| inv.norm() * m2.norm() < 1e10) else {
            return;
        };
        let schur = m0 - (m1.transpose() * inverse * m1)[0];
        if schur.is_nan() || schur <= 1e-10 * m0 {
            return;
        }
        let alpha = 1.0 / schur;
        let beta = inverse * m1 * (-alpha);
        for k in range {
            self.value[k] *= alpha + beta.dot(&offset(k));
        }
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
}

impl Stencils<1> {
    /// For a target in the uniform range whose sources are consecutive: the first
    /// source index, the interpolation and derivative weights of the window of
    /// sources that starts there, and the self weight. `None` elsewhere.
    #[inline]
    pub fn window(&self, i: usize) -> Option<(usize, &[f64], &[f64], f64)> {
        let u = self.uniform.as_ref()?;
        if i < u.lo || i >= u.hi {
            return None;
        }
        let start = (i as isize + u.window?) as usize;
        Some((start, &u.value, &u.gradient_x, u.self_gradient[0]))
    }

    /// Corrected derivative d/dx at target `i` in 1D (eq. 31).
    #[inline]
    pub fn derivative_at(&self, i: usize, source: &[f64], at_target: f64) -> f64 {
        let mut g = 0.0;
        let s = self.for_each_neighbour(i, |j, _, w| g += w[0] * source[j]);
        g + s[0] * at_target
    }
}

/// A uniform grid of cells of the kernel radius over the source particles, to find
/// neighbours in O(1) per particle. In 1D, sources sorted along x (a bar) need no
/// grid: a binary search finds the window of the support.
struct CellGrid<const D: usize> {
    cell: f64,
    cells: HashMap<[i64; D], Vec<u32>>,
    /// The 1D sources are sorted: search them directly.
    sorted: bool,
}

impl<const D: usize> CellGrid<D> {
    fn new(points: &[[f64; D]], cell: f64) -> Self {
        if D == 1 && points.windows(2).all(|p| p[0][0] <= p[1][0]) {
            return Self {
                cell,
                cells: HashMap::new(),
                sorted: true,
            };
        }
        let mut cells: HashMap<[i64; D], Vec<u32>> = HashMap::new();
        for (j, &x) in points.iter().enumerate() {
            let j = u32::try_from(j).expect("particle sets hold fewer than 2^32 particles");
            cells.entry(Self::key(x, cell)).or_default().push(j);
        }
        Self {
            cell,
            cells,
            sorted: false,
        }
    }

    fn key(x: [f64; D], cell: f64) -> [i64; D] {
        x.map(|c| (c / cell).floor() as i64)
    }

    fn neighbours_within(&self, points: &[[f64; D]], x: [f64; D], radius: f64, out: &mut Vec<u32>) {
        if self.sorted {
            let first = points.partition_point(|p| p[0] <= x[0] - radius);
            for (j, y) in points.iter().enumerate().skip(first) {
                let r = (x[0] - y[0]).abs();
                if y[0] >= x[0] + radius {
                    break;
                }
                if r < radius {
                    out.push(j as u32);
                }
            }
            return;
        }
        let centre = Self::key(x, self.cell);
        let count = 3usize.pow(D as u32);
        for flat in 0..count {
            let mut rest = flat;
            let key: [i64; D] = std::array::from_fn(|a| {
                let d = (rest % 3) as i64 - 1;
                rest /= 3;
                centre[a] + d
            });
            let Some(members) = self.cells.get(&key) else {
                continue;
            };
            for &j in members {
                let y = points[j as usize];
                let r = norm(std::array::from_fn::<f64, D, _>(|a| x[a] - y[a]));
                if r < radius {
                    out.push(j);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::CubicBSpline;

    /// A lattice and the same lattice shifted by half a spacing along every axis
    /// (the D-dimensional analogue of the real and virtual particles of the bar).
    fn staggered<const D: usize>(n: usize) -> (ParticleSet<D>, ParticleSet<D>) {
        let sources = ParticleSet::lattice([0.0; D], 0.1, [n; D]);
        let targets = ParticleSet::lattice([0.05; D], 0.1, [n - 1; D]);
        (sources, targets)
    }

    fn check_linear_reproduction<const D: usize>(n: usize, h_over_dx: f64) {
        let (sources, targets) = staggered::<D>(n);
        let b: [f64; D] = std::array::from_fn(|a| 0.7 - 1.3 * a as f64);
        let linear = |x: [f64; D]| 2.5 + (0..D).map(|a| b[a] * x[a]).sum::<f64>();
        // Both directions: sources -> targets and targets -> sources, the end
        // particles (lattice corners, whose stencils are one-sided) included.
        for (from, to) in [(&sources, &targets), (&targets, &sources)] {
            let st = Stencils::build(
                to,
                from,
                CubicBSpline,
                h_over_dx * 0.1,
                Interpolation::Shepard,
            )
            .unwrap();
            let f: Vec<f64> = from.positions.iter().map(|&x| linear(x)).collect();
            let ones = vec![1.0; from.len()];
            for (i, &x) in to.positions.iter().enumerate() {
                // Shepard interpolation reproduces constants everywhere (eq. 27).
                assert!((st.interpolate_at(i, &ones) - 1.0).abs() < 1e-12);
                // The corrected gradient of a linear field is exact everywhere (eq. 31).
                let g = st.gradient_at(i, &f, linear(x));
                for a in 0..D {
                    assert!((g[a] - b[a]).abs() < 1e-12, "D={D} i={i}: {g:?} vs {b:?}");
                }
                let g0 = st.gradient_at(i, &ones, 1.0);
                assert!(g0.iter().all(|c| c.abs() < 1e-12));
            }
        }
    }

    #[test]
    fn operators_reproduce_constant_and_linear_fields_in_1d() {
        for h in [0.3, 0.6, 1.0, 1.5, 2.5] {
            check_linear_reproduction::<1>(21, h);
        }
    }

    #[test]
    fn operators_reproduce_constant_and_linear_fields_in_2d() {
        for h in [0.9, 1.0, 1.5] {
            check_linear_reproduction::<2>(9, h);
        }
    }

    #[test]
    fn operators_reproduce_constant_and_linear_fields_in_3d() {
        for h in [0.9, 1.0, 1.3] {
            check_linear_reproduction::<3>(6, h);
        }
    }

    #[test]
    fn interpolation_reproduces_linear_fields_where_the_stencil_is_symmetric() {
        let (sources, targets) = staggered::<2>(9);
        // 2h = 0.12 reaches the four corners of each cell (0.0707 away) and no further (0.158).
        let st = Stencils::build(
            &targets,
            &sources,
            CubicBSpline,
            0.06,
            Interpolation::Shepard,
        )
        .unwrap();
        let f: Vec<f64> = sources
            .positions
            .iter()
            .map(|x| 1.0 + 3.0 * x[0] - x[1])
            .collect();
        // Every target of the staggered lattice sits at the centre of its 2 x 2 stencil.
        for (i, x) in targets.positions.iter().enumerate() {
            assert!((st.interpolate_at(i, &f) - (1.0 + 3.0 * x[0] - x[1])).abs() < 1e-12);
        }
    }

    #[test]
    fn a_support_that_reaches_no_source_is_an_error_not_a_nan() {
        let (sources, targets) = staggered::<1>(11);
        // 2h = 0.04 < 0.05, the distance to the nearest source.
        let err = Stencils::build(
            &targets,
            &sources,
            CubicBSpline,
            0.02,
            Interpolation::Shepard,
        )
        .unwrap_err();
        assert!(
            matches!(err, OperatorError::NoNeighbours { target: 0, .. }),
            "{err}"
        );
    }

    #[test]
    fn a_lattice_corner_with_a_single_neighbour_cannot_correct_a_2d_gradient() {
        let (sources, targets) = staggered::<2>(9);
        // 2h = 0.12: the corner source (0, 0) sees only the target (0.05, 0.05).
        let err = Stencils::build(
            &sources,
            &targets,
            CubicBSpline,
            0.06,
            Interpolation::Shepard,
        )
        .unwrap_err();
        assert!(
            matches!(
                err,
                OperatorError::SingularCorrection {
                    target: 0,
                    neighbours: 1,
                    ..
                }
            ),
            "{err}"
        );
    }

    #[test]
    fn neighbours_on_one_line_cannot_correct_a_2d_gradient() {
        let sources = ParticleSet::<2>::lattice([0.0, 0.0], 0.1, [5, 1]);
        let targets = ParticleSet::<2>::lattice([0.2, 0.0], 0.1, [1, 1]);
        let err = Stencils::build(
            &targets,
            &sources,
            CubicBSpline,
            0.1,
            Interpolation::Shepard,
        )
        .unwrap_err();
        assert!(
            matches!(err, OperatorError::SingularCorrection { .. }),
            "{err}"
        );
    }

    #[test]
    fn nearest_neighbour_stencils_of_the_bar_are_centred_differences() {
        let bar = crate::particles::BarParticles::new(1.0, 11);
        let dx = bar.dx;
        let st = Stencils::build(
            &bar.virtual_,
            &bar.real,
            CubicBSpline,
            0.7 * dx,
            Interpolation::Shepard,
        )
        .unwrap();
        assert_eq!(st.max_neighbours(), 2);
        let f: Vec<f64> = (0..11).map(|i| (i * i) as f64).collect();
        for i in 0..10 {
            let mid = st.interpolate_at(i, &f);
            assert!(
                (mid - 0.5 * (f[i] + f[i + 1])).abs() < 1e-13 * f[i + 1],
                "{i}: {mid}"
            );
            let d = st.derivative_at(i, &f, mid);
            let centred = (f[i + 1] - f[i]) / dx;
            assert!(
                (d - centred).abs() < 1e-13 * centred,
                "{i}: {d} vs {centred}"
            );
        }
    }
}
