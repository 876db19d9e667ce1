//! Linear elastic material.

use serde::{Deserialize, Serialize};

/// Linear elasticity, sigma = E eps: the system of eq. 7 with S = 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Elastic {
    /// Density rho (kg/m^3).
    pub density: f64,
    /// Young's modulus E (Pa).
    pub young_modulus: f64,
}
