//! Control of the hourglass mode (scenario key `kernel.hourglass`): a
//! damping of the part of the real particles' velocity that no virtual
//! particle sees.
//!
//! With nearest-neighbour stencils a virtual particle reads the `2^D` real
//! particles at the corners of its cell with weights symmetric about the
//! cell's centre, so the patterns Γ_m,k = (-1)^|k ∧ m| over the corners k of
//! a cell, for every set m of two axes or more, are invisible to it: their
//! value and gradient there vanish (`docs/theory.md`, section 4). They are
//! the hourglass modes of the trilinear element integrated at one point: one
//! per cell in plane strain (m = xy), four in 3D (xy, yz, zx, xyz). A load
//! whose field is singular on the lattice's scale (the edges of a loaded
//! patch) fills them, and nothing in the step takes them out.
//!
//! After each step, each cell's hourglass velocities q_m = Σ_k Γ_m,k v_k / 2^D
//! are computed, and each real particle i not held by a prescribed velocity
//! loses the fraction α of its share of them,
//! v_i -= α / n_i Σ_cells Σ_m Γ_m,k(i) q_m, with n_i the cells around i and
//! α = ε c_p dt / dx: the key ε is the fraction taken per time a P wave
//! takes to cross a cell. The operator is the particle-weighted sum of the
//! cells' orthogonal projections onto their hourglass modes, so for
//! 0 <= α <= 1 it takes energy out and never puts it in at the free
//! particles; the kinetic energy it takes is returned to the energy account.
//!
//! A field constant along one of the axes of m has q_m = 0 to the bit (the
//! differences along that axis are taken first, of equal numbers): plane
//! waves, a homogeneous deformation and every field of one coordinate are
//! left as the undamped step makes them.

use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::geometry::Cells;
use crate::state::State;

/// The hourglass control of a body: its cells, its particles' shares and
/// which of their velocity components it may change.
#[derive(Debug, Clone, PartialEq)]
pub struct HourglassControl {
    /// The real particles at the `2^D` corners of each cell of the body
    /// (corner k at the offset of k's bits).
    cells: Vec<u32>,
    /// 1 / n_i, with n_i the number of the body's cells around particle i.
    share: Vec<f64>,
    /// Bit a set: particle i's velocity component a is prescribed; bit
    /// 8 + c: its stress component c.
    held: Vec<u16>,
    /// The fraction α of the hourglass velocity taken per step.
    fraction: f64,
    /// The quadrature weight of each real particle, for the energy taken.
    weights: Vec<f64>,
    /// The density, for the kinetic energy taken.
    density: f64,
    /// Young's modulus and Poisson's ratio, for the elastic energy taken.
    elastic: (f64, f64),
}

impl HourglassControl {
    /// The control of a body whose `cells` (each by its `2^D` corners) are
    /// those of its lattice, whose real particles have the quadrature
    /// `weights` and, bit a of `held[i]`, a prescribed velocity component a
    /// (bit 8 + c: stress component c), of a material of `density`, Young's
    /// modulus and Poisson's ratio `elastic`; `fraction` is α, the part of
    /// the hourglass fields taken per step.
    pub fn new(
        cells: &Cells,
        (weights, density, elastic): (&[f64], f64, (f64, f64)),
        held: Vec<u16>,
        fraction: f64,
    ) -> Self {
        let n = weights.len();
        let mut count = vec![0u32; n];
        let mut flat = Vec::with_capacity(cells.iter().map(<[usize]>::len).sum());
        for cell in cells {
            for &i in cell {
                count[i] += 1;
                flat.push(u32::try_from(i).expect("fewer than 2^32 particles"));
            }
        }
        Self {
            cells: flat,
            share: count
                .iter()
                .map(|&c| if c > 0 { 1.0 / f64::from(c) } else { 0.0 })
                .collect(),
            held,
            fraction,
            weights: weights.to_vec(),
            density,
            elastic,
        }
    }

    /// Bytes held on the heap.
    pub fn heap_bytes(&self) -> usize {
        self.cells.capacity() * 4
            + (self.share.capacity() + self.weights.capacity()) * 8
            + self.held.capacity() * 2
    }

    /// Damps the hourglass velocities and stresses of `state` (its
    /// prescribed fields already imposed; failed particles keep their zero
    /// stress); returns the kinetic and elastic energy taken out.
    pub fn apply<const D: usize>(&self, state: &mut State<D>) -> f64
    where
        Dim<D>: Dimension<D>,
    {
        let n = state.len();
        let mut change = vec![0.0; n];
        let mut taken = 0.0;
        for (a, v) in state.velocity.iter_mut().enumerate() {
            self.change_of::<D>(v, &mut change);
            for (i, v) in v.iter_mut().enumerate() {
                if change[i] == 0.0 || self.held[i] >> a & 1 == 1 {
                    continue;
                }
                let after = *v - self.fraction * self.share[i] * change[i];
                taken += 0.5 * self.density * self.weights[i] * (*v * *v - after * after);
                *v = after;
            }
        }
        let stresses = Dim::<D>::STRESS.len();
        let mut changes = vec![vec![0.0; n]; stresses];
        for (c, change) in changes.iter_mut().enumerate() {
            self.change_of::<D>(&state.stress[c], change);
        }
        let (e, nu) = self.elastic;
        for i in 0..n {
            if state.failed[i] || changes.iter().all(|c| c[i] == 0.0) {
                continue;
            }
            let before = Tensor::<D>::from_fn(|c| state.stress[c][i]);
            let after = Tensor::<D>::from_fn(|c| {
                if self.held[i] >> (8 + c) & 1 == 1 {
                    before[c]
                } else {
                    before[c] - self.fraction * self.share[i] * changes[c][i]
                }
            });
            let w = self.weights[i];
            taken += (Dim::<D>::weighted_complementary(w, &before, nu)
                - Dim::<D>::weighted_complementary(w, &after, nu))
                / (2.0 * e * (1.0 - state.damage[i]));
            for c in 0..stresses {
                state.stress[c][i] = after[c];
            }
        }
        taken
    }

    /// Σ over the cells around each particle of Σ_m Γ_m,k q_m of `field`,
    /// into `change`.
    fn change_of<const D: usize>(&self, field: &[f64], change: &mut [f64]) {
        let corners = 1usize << D;
        change.iter_mut().for_each(|c| *c = 0.0);
        for cell in self.cells.chunks_exact(corners) {
            let mut values = [0.0; 8];
            for (value, &i) in values.iter_mut().zip(cell) {
                *value = field[i as usize];
            }
            for m in (0..corners).filter(|m| m.count_ones() >= 2) {
                let q = hourglass_velocity::<D>(&values, m);
                if q != 0.0 {
                    for (k, &i) in cell.iter().enumerate() {
                        change[i as usize] += if (k & m).count_ones() % 2 == 0 { q } else { -q };
                    }
                }
            }
        }
    }
}

/// Σ_k Γ_m,k values_k / 2^D over the `2^D` corners of a cell: the
/// differences along each axis of `m` in turn, then the sum over the other
/// axes, so that a field constant along an axis of `m` gives 0 exactly.
fn hourglass_velocity<const D: usize>(values: &[f64; 8], m: usize) -> f64 {
    let corners = 1usize << D;
    let mut v = *values;
    for a in (0..D).filter(|a| m >> a & 1 == 1) {
        for k in (0..corners).filter(|k| k >> a & 1 == 0) {
            v[k] -= v[k | 1 << a];
        }
    }
    let sum: f64 = (0..corners).filter(|k| k & m == 0).map(|k| v[k]).sum();
    sum / corners as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hourglass_velocity_of_a_field_of_one_coordinate_is_zero_to_the_bit() {
        // Corner k of a cube at the offsets of k's bits; f = 0.1 + x³ (x = bit 0).
        let f = |k: usize| 0.1 + ((k & 1) as f64 * 0.37 + 0.21).powi(3);
        let values: [f64; 8] = std::array::from_fn(f);
        for m in [0b011, 0b101, 0b110, 0b111] {
            assert_eq!(hourglass_velocity::<3>(&values, m), 0.0, "mode {m:b}");
        }
        let checker: [f64; 8] =
            std::array::from_fn(|k| if k.count_ones() % 2 == 0 { 1.5 } else { -1.5 });
        assert_eq!(hourglass_velocity::<3>(&checker, 0b111), 1.5);
        assert_eq!(hourglass_velocity::<3>(&checker, 0b011), 0.0);
    }
}
