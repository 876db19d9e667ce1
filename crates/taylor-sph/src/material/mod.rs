//! Constitutive models of one material point (paper, section 2.2).
//!
//! A model is a pure function of the point's state: it knows no particle index
//! and owns no arrays. The serde-tagged [`Material`] enum selects it at run time
//! by the scenario key `material.model`.

mod elastic;

pub use elastic::Elastic;

use serde::{Deserialize, Serialize};

/// The material of the bar, selected by `model`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum Material {
    /// Linear elasticity: sigma_t = E v_x (eq. 7 without its source).
    Elastic(Elastic),
}

impl Material {
    /// Density rho (kg/m^3).
    pub fn density(&self) -> f64 {
        match self {
            Material::Elastic(m) => m.density,
        }
    }

    /// Young's modulus E of the undamaged material (Pa).
    pub fn young_modulus(&self) -> f64 {
        match self {
            Material::Elastic(m) => m.young_modulus,
        }
    }

    /// Elastic wave speed c = sqrt(E / rho) (m/s).
    pub fn wave_speed(&self) -> f64 {
        (self.young_modulus() / self.density()).sqrt()
    }

    /// Acoustic impedance Z = rho c = sqrt(rho E) (Pa s/m).
    pub fn impedance(&self) -> f64 {
        (self.young_modulus() * self.density()).sqrt()
    }
}
