//! Boundary conditions: what is prescribed, direction by direction, on sets of
//! boundary particles, with their load histories.
//!
//! With stress and velocity as unknowns only essential conditions are needed
//! (paper, end of section 3.3). In each direction d, a particle of a boundary
//! with its outward normal along axis a has either its velocity component v_d
//! or the stress component σ_ad prescribed as a function of time: the normal
//! stress for d = a, the shear stress otherwise. A [`Region`] gives them for a
//! set of particles: the two ends of a bar are two regions of one particle.

mod faces;
mod history;

pub use faces::{traction_key, FaceBoundary, FaceCondition, FaceRegions, Overlap};
pub use history::History;

use crate::dimension::{Dim, Dimension};
use crate::state::State;

/// What a boundary prescribes in one direction.
#[derive(Debug, Clone, PartialEq)]
pub enum Condition {
    /// The velocity component v_d (m/s).
    Velocity(History),
    /// The stress component σ_ad on the boundary, a its normal's axis (Pa,
    /// tension positive).
    Stress(History),
}

impl Condition {
    /// The history of the prescribed value.
    pub fn history(&self) -> &History {
        match self {
            Condition::Velocity(h) | Condition::Stress(h) => h,
        }
    }
}

/// A boundary condition on a set of boundary particles, direction by direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Region<const D: usize> {
    /// The scenario key the region comes from (`left`), for messages.
    pub key: String,
    /// Its real particles.
    pub particles: Vec<usize>,
    /// The measure of the boundary each particle represents, for the power
    /// through it: 1 at the end of a bar, a length (m) on an edge in plane
    /// strain, an area (m²) on a face in 3D.
    pub weights: Vec<f64>,
    /// The axis of its outward normal.
    pub axis: usize,
    /// The sign of its outward normal along `axis`: -1 or +1.
    pub outward: f64,
    /// What it prescribes in each direction.
    pub conditions: [Condition; D],
}

/// A field of the state that a condition prescribes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Field {
    /// The velocity component v_d.
    Velocity(usize),
    /// The stress component of index c (in the order of [`Dimension::STRESS`]).
    Stress(usize),
}

/// One condition of a region, as a scheme imposes it: a field at a set of
/// particles, with its history.
#[derive(Debug, Clone, PartialEq)]
pub struct Prescribed {
    /// The field prescribed.
    pub field: Field,
    /// The particles where it is.
    pub particles: Vec<usize>,
    /// For each particle, the axes (bit a for axis a) of the boundaries
    /// through it that prescribe this field: along those the field is odd
    /// about the prescribed value (its gradient there takes the prescribed
    /// value as the particle's own), along the others even (the interpolated
    /// value).
    pub axes: Vec<u8>,
    /// For each particle, the factor on the history's value there (1 but on
    /// a velocity patch's edges, [`FaceRegions::scales`]).
    pub scale: Vec<f64>,
    /// Its value as a function of time.
    pub history: History,
}

impl Prescribed {
    /// Its value at its `k`-th particle at time `t`.
    pub fn value_at(&self, k: usize, t: f64) -> f64 {
        self.history.value(t) * self.scale[k]
    }
}

impl<const D: usize> Region<D>
where
    Dim<D>: Dimension<D>,
{
    /// The traction σ·n at its particle `i` of `state`, n the outward normal:
    /// the force per unit of boundary the body receives there.
    #[inline]
    pub fn traction(&self, state: &State<D>, i: usize) -> [f64; D] {
        std::array::from_fn(|d| self.outward * state.stress[Dim::<D>::component(self.axis, d)][i])
    }

    /// The field its condition in direction d prescribes: v_d, or σ_ad with a
    /// the axis of its normal.
    pub fn field(&self, d: usize) -> Field {
        match self.conditions[d] {
            Condition::Velocity(_) => Field::Velocity(d),
            Condition::Stress(_) => Field::Stress(Dim::<D>::component(self.axis, d)),
        }
    }

    /// The fields this region prescribes, one entry per direction.
    pub fn prescribed(&self) -> impl Iterator<Item = Prescribed> + '_ {
        self.conditions
            .iter()
            .enumerate()
            .map(|(d, condition)| Prescribed {
                field: self.field(d),
                particles: self.particles.clone(),
                axes: vec![1 << self.axis; self.particles.len()],
                scale: vec![1.0; self.particles.len()],
                history: condition.history().clone(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_region_prescribes_one_field_per_direction() {
        let region = Region::<2> {
            key: "top".into(),
            particles: vec![7, 8],
            weights: vec![0.5, 0.5],
            axis: 1,
            outward: 1.0,
            conditions: [
                Condition::Stress(History::zero()),
                Condition::Velocity(History::zero()),
            ],
        };
        let fields: Vec<Field> = region.prescribed().map(|p| p.field).collect();
        // The shear stress sxy along x, the velocity vy along the normal.
        assert_eq!(fields, [Field::Stress(2), Field::Velocity(1)]);
    }
}
