//! The corrected weights of one target (eq. 27-32): Shepard's interpolation,
//! the first-order corrected gradient and, optionally, the linearly corrected
//! interpolation.

use super::{OperatorError, Stencils};
use crate::kernel::{norm, Kernel};
use crate::particles::ParticleSet;
use nalgebra::{SMatrix, SVector};

/// The inverse of the correction matrix of eq. 32. A condition number
/// (Frobenius) above 1e10 leaves fewer than six significant digits in the
/// weights: that counts as singular.
fn full_inverse<const D: usize>(m: &SMatrix<f64, D, D>) -> Option<SMatrix<f64, D, D>> {
    m.try_inverse()
        .filter(|inv| (inv.norm() * m.norm()).is_finite())
        .filter(|inv| inv.norm() * m.norm() < 1e10)
}

/// The inverse of the diagonal of a singular correction matrix whose every
/// axis is spanned (each diagonal entry positive): the correction of a target
/// whose neighbours all lie in one quadrant, a corner of a lattice with
/// nearest-neighbour stencils, which reads one cell. Each axis then takes its
/// one-sided difference, (f_J - f_I) / (x_J - x_I) along it, which is what
/// mirroring the cell across both edges gives (`docs/theory.md`). In one
/// dimension the matrix is its diagonal: this is never reached there.
fn diagonal_inverse<const D: usize>(m: &SMatrix<f64, D, D>) -> Option<SMatrix<f64, D, D>> {
    let largest = m.diagonal().amax();
    let spanned = (0..D).all(|a| m[(a, a)].is_finite() && m[(a, a)] > 1e-8 * largest);
    (largest > 0.0 && spanned)
        .then(|| SMatrix::<f64, D, D>::from_diagonal(&m.diagonal().map(|d| 1.0 / d)))
}

/// Whether `sources` neighbours at distances from `nearest` to `farthest` are
/// some of the 2^D corners (or cell centres) of the lattice about a target,
/// all at one distance, in a set with the `correction` matrix that
/// is not symmetric along every axis: a concave corner of a cut-out's
/// staircase, which keeps 3 of its 4 cells (7, 6 or 5 of 8 in 3D). Its
/// correction matrix is then not diagonal, and its full inverse weighs the
/// cells unevenly (-1, 0.8 and 0.2 of 1/dx along x for three cells of a
/// square), so that the divergence of the cells' stress at the corner is not
/// the transpose of the cells' gradient of the velocities: it pushes the
/// mode that alternates from particle to particle, which the cells cannot
/// see and so no stress resists (`tests/integration/hourglass.rs`). The
/// inverse of the diagonal gives each cell 2 / (n dx_a) along axis a, n the
/// cells kept: the summation by parts of the cells' gradient over the
/// particle's share of them, the rest of its boundary free of traction
/// (`docs/theory.md`, section 4). Faces, convex corners and the interior have
/// a diagonal matrix already and keep their weights to the bit.
fn lopsided_cells<const D: usize>(
    sources: usize,
    [nearest, farthest]: [f64; 2],
    correction: &SMatrix<f64, D, D>,
) -> bool {
    let one_ring = sources < 1 << D && farthest - nearest <= 1e-9 * farthest;
    let scale = |a: usize, b: usize| correction[(a, a)].abs().max(correction[(b, b)].abs());
    let diagonal =
        (0..D).all(|a| (0..D).all(|b| a == b || correction[(a, b)].abs() <= 1e-12 * scale(a, b)));
    one_ring && !diagonal
}

impl<const D: usize> Stencils<D> {
    /// Appends the corrected stencil of `target` at `x_i` from the sources
    /// `found`, with the kernel, its smoothing length h and its support radius.
    pub(super) fn push_target<K: Kernel<D>>(
        &mut self,
        target: usize,
        x_i: [f64; D],
        found: &[u32],
        sources: &ParticleSet<D>,
        (kernel, h, radius): (K, f64, f64),
    ) -> Result<(), OperatorError> {
        let start = self.neighbours.len();
        let mut shepard = 0.0;
        let mut correction = SMatrix::<f64, D, D>::zeros();
        let mut distances = [f64::INFINITY, 0.0f64];
        for &j in found {
            let j_us = j as usize;
            let x_j = sources.positions[j_us];
            let omega = sources.volumes[j_us];
            let x_ij: [f64; D] = std::array::from_fn(|a| x_i[a] - x_j[a]);
            let r = norm(x_ij);
            distances = [distances[0].min(r), distances[1].max(r)];
            let w = omega * kernel.value(r, h);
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
        let full = if lopsided_cells(found.len(), distances, &correction) {
            None
        } else {
            full_inverse(&correction)
        };
        let inverse = full
            .or_else(|| diagonal_inverse(&correction))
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
    pub(super) fn correct_linearly(&mut self, x_i: [f64; D], sources: &ParticleSet<D>) {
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
}
