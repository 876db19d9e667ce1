//! D = 1: a bar in uniaxial stress (the paper).

use super::{Dim, Dimension};
use std::fmt::Debug;

/// D = 1: a bar in uniaxial stress.
impl Dimension<1> for Dim<1> {
    type Tensor = [f64; 1];
    type Strain = [f64; 1];
    type PerStress<T: Send + Sync + Debug> = [T; 1];
    type PerStrain<T: Send + Sync + Debug> = [T; 1];
    /// Young's modulus E (times 1 - D).
    type Stiffness = f64;

    const STRESS: &'static [&'static str] = &["sigma"];
    const STRAIN: &'static [&'static str] = &["eps"];
    const STRESS_KEYS: &'static [&'static str] = &["sxx"];
    const NORMALS: &'static [usize] = &[0];
    const SHEAR: usize = 0;
    const SHEAR_TO_MISES: f64 = 1.0;

    #[inline(always)]
    fn component(_a: usize, _b: usize) -> usize {
        0
    }

    #[inline(always)]
    fn stiffness(young_modulus: f64, _poisson_ratio: f64) -> f64 {
        young_modulus
    }

    #[inline(always)]
    fn scaled(stiffness: &f64, intact: f64) -> f64 {
        stiffness * intact
    }

    #[inline(always)]
    fn difference(a: &f64, b: &f64) -> f64 {
        a - b
    }

    #[inline(always)]
    fn p_wave_modulus(stiffness: &f64) -> f64 {
        *stiffness
    }

    #[inline(always)]
    fn flow_modulus(stiffness: &f64) -> f64 {
        *stiffness
    }

    fn impedance(density: f64, modulus: f64) -> f64 {
        (modulus * density).sqrt()
    }

    #[inline(always)]
    fn stress_rate(stiffness: &f64, grad_v: &[[f64; 1]; 1]) -> [f64; 1] {
        [stiffness * grad_v[0][0]]
    }

    #[inline(always)]
    fn apply(stiffness: &f64, strain: &[f64; 1]) -> [f64; 1] {
        [stiffness * strain[0]]
    }

    #[inline(always)]
    fn strain_rate(grad_v: &[[f64; 1]; 1]) -> [f64; 1] {
        [grad_v[0][0]]
    }

    fn elastic_strain(young_modulus: f64, _poisson_ratio: f64, stress: &[f64; 1]) -> [f64; 1] {
        [stress[0] / young_modulus]
    }

    /// σ̇ = E ∂v/∂x.
    fn traction_gradient(stiffness: &f64, grad_v: &mut [[f64; 1]; 1], tractions: &[(u8, f64); 1]) {
        if let [(1, rate)] = tractions {
            grad_v[0][0] = rate / stiffness;
        }
    }

    #[inline(always)]
    fn divergence(grad_stress: &[[f64; 1]; 1]) -> [f64; 1] {
        [grad_stress[0][0]]
    }

    /// s = σ (2/3, -1/3, -1/3) and 3/2 s:s = σ²: q = |σ| exactly.
    #[inline(always)]
    fn von_mises(stress: &[f64; 1]) -> f64 {
        stress[0].abs()
    }

    /// f0 > 0 and |σ| <= f0: no square root to leave out, the test is exact.
    #[inline(always)]
    fn within_von_mises(stress: &[f64; 1], f0: f64) -> bool {
        // `&`, not `&&`: no branches, so that a loop over points vectorises.
        (f0 > 0.0) & (Self::von_mises(stress) <= f0)
    }

    #[inline(always)]
    fn pressure(stress: &[f64; 1]) -> f64 {
        -stress[0] / 3.0
    }

    /// (3/2) s_xx / q = σ / |σ|.
    #[inline(always)]
    fn flow_direction(stress: &[f64; 1], _q: f64) -> [f64; 1] {
        [stress[0].signum()]
    }

    #[inline(always)]
    fn contract(stress: &[f64; 1], strain: &[f64; 1]) -> f64 {
        stress[0] * strain[0]
    }

    #[inline(always)]
    fn complementary(stress: &[f64; 1], _poisson_ratio: f64) -> f64 {
        stress[0] * stress[0]
    }

    #[inline(always)]
    fn weighted_complementary(weight: f64, stress: &[f64; 1], _poisson_ratio: f64) -> f64 {
        weight * stress[0] * stress[0]
    }
}
