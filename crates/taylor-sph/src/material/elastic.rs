//! Linear isotropic elasticity.

use super::{Model, Point, Rates};
use crate::dimension::{Dim, Dimension, Stiffness};
use serde::{Deserialize, Serialize};

/// Linear isotropic elasticity, σ̇ = C : ε̇: the system of eq. 7 with S = 0.
/// It is also the elastic part of every other model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Elastic {
    /// Density ρ (kg/m^3).
    pub density: f64,
    /// Young's modulus E (Pa).
    pub young_modulus: f64,
    /// Poisson's ratio ν, needed from two dimensions on (a bar is in uniaxial
    /// stress, where it has no effect).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<f64>,
}

impl Elastic {
    /// The undamaged stiffness C in D dimensions (E in 1D); ν = 0 where not given.
    pub fn stiffness<const D: usize>(&self) -> Stiffness<D>
    where
        Dim<D>: Dimension<D>,
    {
        Dim::<D>::stiffness(self.young_modulus, self.poisson())
    }

    /// Poisson's ratio, 0 where not given.
    pub fn poisson(&self) -> f64 {
        self.poisson_ratio.unwrap_or(0.0)
    }
}

impl Model for Elastic {
    fn elastic(&self) -> &Elastic {
        self
    }

    #[inline(always)]
    fn rates<const D: usize>(&self, _point: &Point<D>) -> Rates<D>
    where
        Dim<D>: Dimension<D>,
    {
        Rates::default()
    }

    #[inline(always)]
    fn has_failed(&self, _kappa: f64, _damage: f64) -> bool {
        false
    }

    #[inline(always)]
    fn at_rest<const D: usize>(&self, _point: &Point<D>) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        true
    }
}
