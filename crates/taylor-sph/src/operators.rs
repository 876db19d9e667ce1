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
#[derive(Debug, Clone, PartialEq)]
pub struct Stencils<const D: usize> {
    offsets: Vec<usize>,
    neighbours: Vec<u32>,
    value: Vec<f64>,
    gradient: Vec<[f64; D]>,
    self_gradient: Vec<[f64; D]>,
}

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
        let mut stencils = Stencils {
            offsets: Vec::with_capacity(targets.len() + 1),
            neighbours: Vec::new(),
            value: Vec::new(),
            gradient: Vec::new(),
            self_gradient: Vec::with_capacity(targets.len()),
        };
        stencils.offsets.push(0);
        let mut found = Vec::new();
        for (target, &x_i) in targets.positions.iter().enumerate() {
            found.clear();
            grid.neighbours_within(&sources.positions, x_i, radius, &mut found);
            found.sort_unstable();
            stencils.push_target(target, x_i, &found, sources, kernel, h, radius)?;
            if interpolation == Interpolation::Linear {
                stencils.correct_linearly(target, x_i, sources);
            }
        }
        Ok(stencils)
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
    fn correct_linearly(&mut self, target: usize, x_i: [f64; D], sources: &ParticleSet<D>) {
        let range = self.offsets[target]..self.offsets[target + 1];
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
        self.self_gradient.len()
    }

    /// Whether there is no target particle.
    pub fn is_empty(&self) -> bool {
        self.self_gradient.is_empty()
    }

    /// Source indices in the stencil of target `i`.
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.neighbours[self.offsets[i]..self.offsets[i + 1]]
    }

    /// The smallest number of neighbours of any target.
    pub fn min_neighbours(&self) -> usize {
        self.offsets
            .windows(2)
            .map(|w| w[1] - w[0])
            .min()
            .unwrap_or(0)
    }

    /// Bytes held on the heap by the stencils.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.offsets.capacity() * size_of::<usize>()
            + self.neighbours.capacity() * size_of::<u32>()
            + self.value.capacity() * size_of::<f64>()
            + (self.gradient.capacity() + self.self_gradient.capacity()) * size_of::<[f64; D]>()
    }

    /// The largest number of neighbours of any target.
    pub fn max_neighbours(&self) -> usize {
        self.offsets
            .windows(2)
            .map(|w| w[1] - w[0])
            .max()
            .unwrap_or(0)
    }

    /// Total number of stored (target, source) pairs.
    pub fn pairs(&self) -> usize {
        self.neighbours.len()
    }

    /// Corrected interpolation of a source field at the target `i` (eq. 27).
    #[inline]
    pub fn interpolate_at(&self, i: usize, source: &[f64]) -> f64 {
        let range = self.offsets[i]..self.offsets[i + 1];
        self.neighbours[range.clone()]
            .iter()
            .zip(&self.value[range])
            .map(|(&j, &w)| w * source[j as usize])
            .sum()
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
        let range = self.offsets[i]..self.offsets[i + 1];
        let mut g = self.self_gradient[i].map(|s| s * at_target);
        for (&j, w) in self.neighbours[range.clone()]
            .iter()
            .zip(&self.gradient[range])
        {
            let f = source[j as usize];
            for a in 0..D {
                g[a] += w[a] * f;
            }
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
    /// The interpolation and derivative weights of the k-th neighbour of target `i`.
    pub fn weights(&self, i: usize, k: usize) -> (f64, f64) {
        let at = self.offsets[i] + k;
        (self.value[at], self.gradient[at][0])
    }

    /// The self weight s_I of the derivative of target `i`.
    pub fn self_weight(&self, i: usize) -> f64 {
        self.self_gradient[i][0]
    }

    /// Corrected derivative d/dx at target `i` in 1D (eq. 31).
    #[inline]
    pub fn derivative_at(&self, i: usize, source: &[f64], at_target: f64) -> f64 {
        let range = self.offsets[i]..self.offsets[i + 1];
        let mut g = self.self_gradient[i][0] * at_target;
        for (&j, w) in self.neighbours[range.clone()]
            .iter()
            .zip(&self.gradient[range])
        {
            g += w[0] * source[j as usize];
        }
        g
    }
}

/// A uniform grid of cells of the kernel radius over the source particles, to find
/// neighbours in O(1) per particle.
struct CellGrid<const D: usize> {
    cell: f64,
    cells: HashMap<[i64; D], Vec<u32>>,
}

impl<const D: usize> CellGrid<D> {
    fn new(points: &[[f64; D]], cell: f64) -> Self {
        let mut cells: HashMap<[i64; D], Vec<u32>> = HashMap::new();
        for (j, &x) in points.iter().enumerate() {
            let j = u32::try_from(j).expect("particle sets hold fewer than 2^32 particles");
            cells.entry(Self::key(x, cell)).or_default().push(j);
        }
        Self { cell, cells }
    }

    fn key(x: [f64; D], cell: f64) -> [i64; D] {
        x.map(|c| (c / cell).floor() as i64)
    }

    fn neighbours_within(&self, points: &[[f64; D]], x: [f64; D], radius: f64, out: &mut Vec<u32>) {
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
