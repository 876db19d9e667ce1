//! What changes with the number of dimensions D: the stress state of the body,
//! the layout of its stress and strain at a point, its elastic stiffness, and
//! the tensor algebra that the balance laws ([`crate::balance`]) and the
//! materials ([`crate::material`]) read. Everything else is written once for
//! every D.
//!
//! - **D = 1: a bar in uniaxial stress** (the paper). The stress is one
//!   component, σ = σxx (σyy = σzz = 0 by the assumption of the bar), the strain
//!   one, ε = εxx, and the stiffness is Young's modulus: σ̇ = E ε̇.
//! - **D = 2: plane strain** (εzz = 0). The stress is σxx, σyy, σxy and σzz,
//!   σzz carried because plastic flow has a zz component; the strain εxx, εyy,
//!   εxy (tensor components). The stiffness is isotropic,
//!   σ̇ = λ tr(ε̇) I + 2μ ε̇ with λ = Eν/((1 + ν)(1 - 2ν)), μ = E/(2(1 + ν)).
//!
//! A symmetric tensor at a point is stored in the stress layout, one `f64` per
//! component ([`Dimension::STRESS`]); the shear component is the tensor's
//! (σxy, εxy), not Voigt's engineering strain.

use std::fmt::Debug;
use std::ops::{Index, IndexMut};

/// The dimension D as a type, so that the point types of D dimensions can be
/// named: `Dim<D>: Dimension<D>` holds for D = 1 and D = 2.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Dim<const D: usize>;

/// One of a thing of each dimension a body can have (a scenario, a
/// simulation): what a file of a dimension found only once it is read holds.
/// [`with_dimension!`](crate::with_dimension) is the one dispatch on it.
#[derive(Debug, Clone, PartialEq)]
pub enum ByDimension<One, Two> {
    /// The bar's (D = 1).
    One(One),
    /// Plane strain's (D = 2).
    Two(Two),
}

/// `$body` with `$x` bound to the content of `$any` (a
/// [`ByDimension`](crate::dimension::ByDimension), or a reference to one),
/// whatever its dimension, and `$D` (if given) the dimension as a const:
/// the one dispatch on the dimension, for every command and the Python
/// package.
#[macro_export]
macro_rules! with_dimension {
    ($any:expr, $x:ident => $body:expr) => {
        match $any {
            $crate::dimension::ByDimension::One($x) => $body,
            $crate::dimension::ByDimension::Two($x) => $body,
        }
    };
}

/// A fixed number of values, one per component of a tensor: `[T; N]`.
pub trait Components<T>:
    Index<usize, Output = T> + IndexMut<usize> + AsRef<[T]> + AsMut<[T]> + IntoIterator<Item = T>
{
    /// The number of components.
    const LEN: usize;
    /// The components `f(0), f(1), ...`, in order.
    fn from_fn(f: impl FnMut(usize) -> T) -> Self;
}

impl<T, const N: usize> Components<T> for [T; N] {
    const LEN: usize = N;
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> T) -> Self {
        std::array::from_fn(f)
    }
}

/// A symmetric tensor at a point, in the stress layout of D dimensions.
pub type Tensor<const D: usize> = <Dim<D> as Dimension<D>>::Tensor;
/// A strain at a point, in the strain layout of D dimensions.
pub type Strain<const D: usize> = <Dim<D> as Dimension<D>>::Strain;
/// The elastic stiffness of D dimensions (times 1 - D where damaged).
pub type Stiffness<const D: usize> = <Dim<D> as Dimension<D>>::Stiffness;

/// The tensor algebra of D dimensions. `grad_v[a][b]` is ∂v_a/∂x_b.
pub trait Dimension<const D: usize>: 'static {
    /// A symmetric tensor at a point in the stress layout: the stress, its
    /// rates, the viscoplastic strain rate.
    type Tensor: Components<f64> + Copy + Default + Debug + PartialEq + Send + Sync;
    /// A strain at a point, in the strain layout.
    type Strain: Components<f64> + Copy + Default + Debug + PartialEq + Send + Sync;
    /// One `T` per stress component, in the order of [`Dimension::STRESS`].
    type PerStress<T: Send + Sync + Debug>: Components<T> + Send + Sync + Debug;
    /// One `T` per strain component, in the order of [`Dimension::STRAIN`].
    type PerStrain<T: Send + Sync + Debug>: Components<T> + Send + Sync + Debug;
    /// The elastic stiffness: the moduli that map a strain rate to a stress
    /// rate.
    type Stiffness: Copy + Debug + PartialEq + Send + Sync;

    /// The names of the stress components (`sigma` in 1D; `sxx`, `syy`, `sxy`,
    /// `szz` in plane strain).
    const STRESS: &'static [&'static str];
    /// The names of the strain components (`eps`; `exx`, `eyy`, `exy`).
    const STRAIN: &'static [&'static str];
    /// The scenario keys of the stress components, in the order of
    /// [`Dimension::STRESS`]: `sxx` in 1D (the bar's σ), `sxx`, `syy`, `sxy`,
    /// `szz` in plane strain.
    const STRESS_KEYS: &'static [&'static str];

    /// The normal stress components: σxx in 1D; σxx, σyy and σzz in plane
    /// strain.
    const NORMALS: &'static [usize];

    /// The stress component of a shear that the stiffness checks of the
    /// models probe: σ in uniaxial stress, σxy in plane strain.
    const SHEAR: usize;
    /// The von Mises stress of a unit [`Dimension::SHEAR`] component alone:
    /// 1 in uniaxial stress, sqrt(3) for a pure shear σxy.
    const SHEAR_TO_MISES: f64;

    /// The stress component that holds σ_ab (a, b < D).
    fn component(a: usize, b: usize) -> usize;

    /// The isotropic stiffness of Young's modulus E and Poisson's ratio ν (ν
    /// has no effect in uniaxial stress).
    fn stiffness(young_modulus: f64, poisson_ratio: f64) -> Self::Stiffness;

    /// The stiffness times `intact` = 1 - D (eq. 10): E (1 - D) in 1D.
    fn scaled(stiffness: &Self::Stiffness, intact: f64) -> Self::Stiffness;

    /// The difference of two stiffnesses, modulus by modulus.
    fn difference(a: &Self::Stiffness, b: &Self::Stiffness) -> Self::Stiffness;

    /// The P-wave modulus of the stiffness, ρ c_p²: E in uniaxial stress,
    /// λ + 2μ in plane strain.
    fn p_wave_modulus(stiffness: &Self::Stiffness) -> f64;

    /// The impedance ρ c = sqrt(ρ m) of a wave of modulus `modulus` (Pa) in a
    /// material of `density` (kg/m³), as each dimension's builder and exact
    /// solutions have always rounded it: sqrt(ρ m) in the bar, ρ sqrt(m / ρ)
    /// in plane strain (the same number to the last bit or two).
    fn impedance(density: f64, modulus: f64) -> f64;

    /// The modulus of a radial return, n : C : n with n = ∂q/∂σ the flow
    /// direction: a flow dκ along n lowers the von Mises stress by this times
    /// dκ. E in uniaxial stress, 3μ in plane strain.
    fn flow_modulus(stiffness: &Self::Stiffness) -> f64;

    /// C : sym(∇v), the elastic stress rate of a velocity gradient.
    fn stress_rate(stiffness: &Self::Stiffness, grad_v: &[[f64; D]; D]) -> Self::Tensor;

    /// C : ε for a strain-like tensor ε in the stress layout.
    fn apply(stiffness: &Self::Stiffness, strain: &Self::Tensor) -> Self::Tensor;

    /// sym(∇v), the strain rate, in the strain layout.
    fn strain_rate(grad_v: &[[f64; D]; D]) -> Self::Strain;

    /// The elastic strain C⁻¹ : σ of a stress, for Young's modulus E and
    /// Poisson's ratio ν: σ / E in the bar; in plane strain ε = ((1 + ν) /
    /// E) (σ - ν (σxx + σyy) I) in the plane.
    fn elastic_strain(
        young_modulus: f64,
        poisson_ratio: f64,
        stress: &Self::Tensor,
    ) -> Self::Strain;

    /// The velocity gradient at a point of a traction boundary with its
    /// normal derivatives taken from the rates of the prescribed tractions
    /// instead of the stencil: `tractions[c]` = (axes, rate) of stress
    /// component c, `axes` the normal axes (bit a for axis a) of the edges that
    /// prescribe it (0: not prescribed), `rate` its prescribed σ̇ (Pa/s).
    ///
    /// A shear traction σ̇_nt = 2μ ε̇_nt gives ∂v_t/∂x_n = σ̇_nt/μ - ∂v_n/∂x_t;
    /// the normal ones, with the other normal strain rates as the stencil gives
    /// them, σ̇_nn = λ tr(ε̇) + 2μ ε̇_nn (`docs/plane-strain.md`).
    fn traction_gradient(
        stiffness: &Self::Stiffness,
        grad_v: &mut [[f64; D]; D],
        tractions: &Self::PerStress<(u8, f64)>,
    );

    /// div σ, from the gradients of the stress components:
    /// `grad_stress[c][b]` = ∂σ_c/∂x_b.
    fn divergence(grad_stress: &Self::PerStress<[f64; D]>) -> [f64; D];

    /// The von Mises equivalent stress q = sqrt(3/2 s:s), s the deviator of σ
    /// (paper eq. 5, J2 form); |σ| in uniaxial stress.
    fn von_mises(stress: &Self::Tensor) -> f64;

    /// Whether f0 > 0 and `von_mises(stress) <= f0` certainly, found without
    /// the square root where q takes one: `true` only where that holds, and
    /// `false` also where q lies within a rounding of f0, or f0 is outside
    /// [1e-150, 1e150] (where the squares would leave the normal range). A
    /// scheme's test for points at rest; `false` only sends a point to its
    /// model, which finds it at rest.
    fn within_von_mises(stress: &Self::Tensor, f0: f64) -> bool;

    /// The pressure p = -tr(σ)/3 (Pa, positive in compression): -σ/3 in
    /// uniaxial stress, -(σxx + σyy + σzz)/3 in plane strain.
    fn pressure(stress: &Self::Tensor) -> f64;

    /// The direction of the Perzyna flow, ∂q/∂σ = (3/2) s / q, for a stress of
    /// von Mises stress q > 0 (paper eq. 3); sign(σ) in uniaxial stress.
    fn flow_direction(stress: &Self::Tensor, q: f64) -> Self::Tensor;

    /// The double contraction σ : ε of a stress and a strain-like tensor.
    fn contract(stress: &Self::Tensor, strain: &Self::Tensor) -> f64;

    /// E σ : C⁻¹ : σ, twice the complementary energy density times Young's
    /// modulus: σ² in uniaxial stress.
    fn complementary(stress: &Self::Tensor, poisson_ratio: f64) -> f64;

    /// w E σ : C⁻¹ : σ, summed as (w σ) σ in uniaxial stress (the order in
    /// which the energy account adds its terms).
    fn weighted_complementary(weight: f64, stress: &Self::Tensor, poisson_ratio: f64) -> f64;
}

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

/// The isotropic moduli of plane strain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lame {
    /// λ (Pa).
    pub lambda: f64,
    /// μ, the shear modulus (Pa).
    pub mu: f64,
}

/// Index of σxx, σyy, σxy and σzz in the plane-strain layout.
const XX: usize = 0;
const YY: usize = 1;
const XY: usize = 2;
const ZZ: usize = 3;

/// q² = 3/2 s:s of a plane-strain stress, as rounded before q's root, in the
/// form of the principal differences, ½ [(σxx - σyy)² + (σyy - σzz)² +
/// (σzz - σxx)²] + 3 σxy², which needs no mean and so no division.
#[inline(always)]
fn von_mises_squared(s: &[f64; 4]) -> f64 {
    let (a, b, c) = (s[XX] - s[YY], s[YY] - s[ZZ], s[ZZ] - s[XX]);
    0.5 * (a * a + b * b + c * c) + 3.0 * (s[XY] * s[XY])
}

/// D = 2: plane strain.
impl Dimension<2> for Dim<2> {
    type Tensor = [f64; 4];
    type Strain = [f64; 3];
    type PerStress<T: Send + Sync + Debug> = [T; 4];
    type PerStrain<T: Send + Sync + Debug> = [T; 3];
    type Stiffness = Lame;

    const STRESS: &'static [&'static str] = &["sxx", "syy", "sxy", "szz"];
    const STRAIN: &'static [&'static str] = &["exx", "eyy", "exy"];
    const STRESS_KEYS: &'static [&'static str] = Self::STRESS;
    const NORMALS: &'static [usize] = &[XX, YY, ZZ];
    const SHEAR: usize = XY;
    const SHEAR_TO_MISES: f64 = 1.732_050_807_568_877_2;

    #[inline(always)]
    fn component(a: usize, b: usize) -> usize {
        match (a, b) {
            (0, 0) => XX,
            (1, 1) => YY,
            _ => XY,
        }
    }

    fn stiffness(young_modulus: f64, poisson_ratio: f64) -> Lame {
        let (e, nu) = (young_modulus, poisson_ratio);
        Lame {
            lambda: e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
            mu: e / (2.0 * (1.0 + nu)),
        }
    }

    #[inline(always)]
    fn scaled(stiffness: &Lame, intact: f64) -> Lame {
        Lame {
            lambda: stiffness.lambda * intact,
            mu: stiffness.mu * intact,
        }
    }

    #[inline(always)]
    fn difference(a: &Lame, b: &Lame) -> Lame {
        Lame {
            lambda: a.lambda - b.lambda,
            mu: a.mu - b.mu,
        }
    }

    #[inline(always)]
    fn p_wave_modulus(stiffness: &Lame) -> f64 {
        stiffness.lambda + 2.0 * stiffness.mu
    }

    #[inline(always)]
    fn flow_modulus(stiffness: &Lame) -> f64 {
        3.0 * stiffness.mu
    }

    fn impedance(density: f64, modulus: f64) -> f64 {
        density * (modulus / density).sqrt()
    }

    #[inline(always)]
    fn stress_rate(k: &Lame, g: &[[f64; 2]; 2]) -> [f64; 4] {
        let strain = [g[0][0], g[1][1], 0.5 * (g[0][1] + g[1][0]), 0.0];
        Self::apply(k, &strain)
    }

    #[inline(always)]
    fn apply(k: &Lame, e: &[f64; 4]) -> [f64; 4] {
        let volumetric = k.lambda * (e[XX] + e[YY] + e[ZZ]);
        let two_mu = 2.0 * k.mu;
        [
            volumetric + two_mu * e[XX],
            volumetric + two_mu * e[YY],
            two_mu * e[XY],
            volumetric + two_mu * e[ZZ],
        ]
    }

    #[inline(always)]
    fn strain_rate(g: &[[f64; 2]; 2]) -> [f64; 3] {
        [g[0][0], g[1][1], 0.5 * (g[0][1] + g[1][0])]
    }

    fn elastic_strain(e: f64, nu: f64, s: &[f64; 4]) -> [f64; 3] {
        let trace = nu * (s[XX] + s[YY]);
        [
            (1.0 + nu) / e * (s[XX] - trace),
            (1.0 + nu) / e * (s[YY] - trace),
            (1.0 + nu) / e * s[XY],
        ]
    }

    /// σ̇xy = μ (∂vx/∂y + ∂vy/∂x) gives the derivative normal to the edge (at
    /// a corner, where both are, ∂vx/∂y). The normal ones are solved together:
    /// with the k unknown normal strain rates and the known ones summing to T,
    /// tr(ε̇) = (Σ σ̇_nn + 2μ T) / (k λ + 2μ) and ε̇_nn = (σ̇_nn - λ tr(ε̇)) / 2μ
    /// (εzz = 0); at an edge, ∂vn/∂n = (σ̇nn - λ ∂vt/∂t) / (λ + 2μ).
    fn traction_gradient(k: &Lame, g: &mut [[f64; 2]; 2], tractions: &[(u8, f64); 4]) {
        let (axes, rate) = tractions[XY];
        if axes & 0b10 != 0 {
            g[0][1] = rate / k.mu - g[1][0];
        } else if axes & 0b01 != 0 {
            g[1][0] = rate / k.mu - g[0][1];
        }
        let unknown = [tractions[XX].0 & 0b01 != 0, tractions[YY].0 & 0b10 != 0];
        let rates = [tractions[XX].1, tractions[YY].1];
        let count = unknown.iter().filter(|&&u| u).count();
        if count == 0 {
            return;
        }
        let (mut sum, mut known) = (0.0, 0.0);
        for a in 0..2 {
            if unknown[a] {
                sum += rates[a];
            } else {
                known += g[a][a];
            }
        }
        let trace = (sum + 2.0 * k.mu * known) / (count as f64 * k.lambda + 2.0 * k.mu);
        for a in (0..2).filter(|&a| unknown[a]) {
            g[a][a] = (rates[a] - k.lambda * trace) / (2.0 * k.mu);
        }
    }

    /// (∂σxx/∂x + ∂σxy/∂y, ∂σxy/∂x + ∂σyy/∂y).
    #[inline(always)]
    fn divergence(g: &[[f64; 2]; 4]) -> [f64; 2] {
        [g[XX][0] + g[XY][1], g[XY][0] + g[YY][1]]
    }

    #[inline(always)]
    fn von_mises(s: &[f64; 4]) -> f64 {
        von_mises_squared(s).sqrt()
    }

    /// y <= fl(f0²), y = fl(q²) as [`Dimension::von_mises`] computes it
    /// before its root. Where f0² is normal, fl(f0²) <= f0² (1 + u) (u =
    /// 2^-53), so sqrt(y) <= f0 (1 + u/2), which is less than half an ulp of
    /// f0 above it: the correctly rounded root q is at most f0.
    #[inline(always)]
    fn within_von_mises(s: &[f64; 4], f0: f64) -> bool {
        // `&`, not `&&`: no branch on the squares.
        (1e-150..=1e150).contains(&f0) & (von_mises_squared(s) <= f0 * f0)
    }

    #[inline(always)]
    fn pressure(s: &[f64; 4]) -> f64 {
        -(s[XX] + s[YY] + s[ZZ]) / 3.0
    }

    #[inline(always)]
    fn flow_direction(s: &[f64; 4], q: f64) -> [f64; 4] {
        let mean = (s[XX] + s[YY] + s[ZZ]) / 3.0;
        let k = 1.5 / q;
        [
            k * (s[XX] - mean),
            k * (s[YY] - mean),
            k * s[XY],
            k * (s[ZZ] - mean),
        ]
    }

    #[inline(always)]
    fn contract(s: &[f64; 4], e: &[f64; 4]) -> f64 {
        s[XX] * e[XX] + s[YY] * e[YY] + s[ZZ] * e[ZZ] + 2.0 * s[XY] * e[XY]
    }

    fn complementary(s: &[f64; 4], nu: f64) -> f64 {
        let squares = s[XX] * s[XX] + s[YY] * s[YY] + s[ZZ] * s[ZZ];
        let products = s[XX] * s[YY] + s[YY] * s[ZZ] + s[ZZ] * s[XX];
        squares - 2.0 * nu * products + 2.0 * (1.0 + nu) * s[XY] * s[XY]
    }

    #[inline(always)]
    fn weighted_complementary(weight: f64, s: &[f64; 4], nu: f64) -> f64 {
        weight * Self::complementary(s, nu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The J2 formula on the full 3 x 3 tensor, sqrt(3/2 s:s).
    fn j2(s: [[f64; 3]; 3]) -> f64 {
        let mean = (s[0][0] + s[1][1] + s[2][2]) / 3.0;
        let mut ss = 0.0;
        for (a, row) in s.iter().enumerate() {
            for (b, &v) in row.iter().enumerate() {
                let d = if a == b { v - mean } else { v };
                ss += d * d;
            }
        }
        (1.5 * ss).sqrt()
    }

    #[test]
    fn the_von_mises_stress_of_uniaxial_stress_is_its_magnitude() {
        for sigma in [-3.7e7, -1.0, 0.0, 2.5e-3, 1.9e8] {
            let q = j2([[sigma, 0.0, 0.0], [0.0; 3], [0.0; 3]]);
            // The J2 formula rounds; |sigma| is its exact value.
            assert!((q - sigma.abs()).abs() <= 4.0 * f64::EPSILON * sigma.abs());
            assert_eq!(Dim::<1>::von_mises(&[sigma]), sigma.abs());
            assert!((Dim::<2>::von_mises(&[sigma, 0.0, 0.0, 0.0]) - q).abs() <= 1e-15 * q.abs());
        }
    }

    proptest::proptest! {
        /// The test without the root is never wrong, and gives up only within
        /// a few roundings of the yield surface: at f0 = q and at its
        /// neighbouring doubles it says "within" only where q <= f0, and at
        /// f0 = q (1 + 1e-14) always. In 1D it is the exact test.
        #[test]
        fn within_von_mises_is_never_wrong_and_rarely_gives_up(
            s in proptest::array::uniform4(-1.0e9f64..1.0e9),
            scale in -30i32..30,
        ) {
            let s = s.map(|c| c * 2f64.powi(scale));
            let q = Dim::<2>::von_mises(&s);
            proptest::prop_assume!(q > 1e-140);
            for f0 in [q.next_down(), q, q.next_up(), q.next_up().next_up()] {
                proptest::prop_assert!(!Dim::<2>::within_von_mises(&s, f0) || q <= f0);
            }
            proptest::prop_assert!(Dim::<2>::within_von_mises(&s, q * (1.0 + 1e-14)));
            let sigma = [s[0]];
            for f0 in [s[0].abs().next_down(), s[0].abs(), s[0].abs().next_up()] {
                proptest::prop_assert_eq!(
                    Dim::<1>::within_von_mises(&sigma, f0),
                    f0 > 0.0 && Dim::<1>::von_mises(&sigma) <= f0
                );
            }
        }
    }

    /// No yield stress, no point within it: f0 = 0 (softening consumed) or
    /// below, even at zero stress.
    #[test]
    fn nothing_is_within_a_yield_stress_that_is_not_positive() {
        for f0 in [0.0, -0.0, -1.0e6, f64::NAN] {
            assert!(!Dim::<1>::within_von_mises(&[0.0], f0));
            assert!(!Dim::<2>::within_von_mises(&[0.0; 4], f0));
        }
    }

    #[test]
    fn the_plane_strain_von_mises_stress_is_the_j2_formula() {
        let s = [1.3e7, -4.0e6, 2.2e6, 3.1e6];
        let full = [[s[0], s[2], 0.0], [s[2], s[1], 0.0], [0.0, 0.0, s[3]]];
        let q = Dim::<2>::von_mises(&s);
        assert!((q - j2(full)).abs() < 1e-15 * q);
        // Pure shear: q = sqrt(3) |sxy|.
        let q = Dim::<2>::von_mises(&[0.0, 0.0, 5.0, 0.0]);
        assert!((q - 3f64.sqrt() * 5.0).abs() < 1e-14);
    }

    #[test]
    fn the_flow_direction_is_the_gradient_of_the_von_mises_stress() {
        let s = [1.3e7, -4.0e6, 2.2e6, 3.1e6];
        let q = Dim::<2>::von_mises(&s);
        let n = Dim::<2>::flow_direction(&s, q);
        for c in 0..4 {
            let h = 1.0;
            let mut up = s;
            up[c] += h;
            let mut down = s;
            down[c] -= h;
            // dq/dsigma_c; the shear component appears twice in s:s.
            let slope = (Dim::<2>::von_mises(&up) - Dim::<2>::von_mises(&down)) / (2.0 * h);
            let want = if c == 2 { 2.0 * n[c] } else { n[c] };
            assert!((slope - want).abs() < 1e-7, "{c}: {slope} against {want}");
        }
        // Deviatoric, and sqrt(2/3 n:n) = 1, so that kappa_dot = gamma <phi>.
        assert!((n[0] + n[1] + n[3]).abs() < 1e-15);
        assert!(((2.0 / 3.0 * Dim::<2>::contract(&n, &n)).sqrt() - 1.0).abs() < 1e-15);
        assert_eq!(Dim::<1>::flow_direction(&[-2.0], 2.0), [-1.0]);
    }

    #[test]
    fn a_radial_return_lowers_the_von_mises_stress_by_the_flow_modulus() {
        // sigma - l C : n has von Mises stress q - l n : C : n, for l up to q / (n:C:n).
        let (e, nu) = (8.0e7, 0.3);
        let s = [1.3e7, -4.0e6, 2.2e6, 3.1e6];
        let k = Dim::<2>::stiffness(e, nu);
        let (q, g) = (Dim::<2>::von_mises(&s), Dim::<2>::flow_modulus(&k));
        let n = Dim::<2>::flow_direction(&s, q);
        let cn = Dim::<2>::apply(&k, &n);
        assert!((Dim::<2>::contract(&cn, &n) - g).abs() < 1e-12 * g);
        let l = 0.4 * q / g;
        let returned: [f64; 4] = std::array::from_fn(|c| s[c] - l * cn[c]);
        assert!((Dim::<2>::von_mises(&returned) - (q - l * g)).abs() < 1e-12 * q);
        assert!((Dim::<2>::pressure(&returned) - Dim::<2>::pressure(&s)).abs() < 1e-9);
        assert_eq!(Dim::<1>::flow_modulus(&e), e);
    }

    #[test]
    fn plane_strain_stiffness_gives_the_p_and_s_moduli() {
        let (e, nu) = (8.0e7, 0.3);
        let k = Dim::<2>::stiffness(e, nu);
        let m = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
        assert!((Dim::<2>::p_wave_modulus(&k) - m).abs() < 1e-8 * m);
        // Uniaxial strain: sxx = M exx, syy = szz = lambda exx.
        let s = Dim::<2>::stress_rate(&k, &[[1.0, 0.0], [0.0, 0.0]]);
        assert!((s[0] - m).abs() < 1e-8 * m);
        assert_eq!((s[1], s[2]), (k.lambda, 0.0));
        assert_eq!(s[3], k.lambda);
        // Simple shear: sxy = mu (dvx/dy + dvy/dx).
        let s = Dim::<2>::stress_rate(&k, &[[0.0, 2.0], [0.0, 0.0]]);
        assert_eq!(s, [0.0, 0.0, 2.0 * k.mu, 0.0]);
        // The complementary energy inverts the stiffness: E s : C^-1 : s = E e : C : e.
        let strain = [1e-3, -2e-4, 3e-4, 0.0];
        let stress = Dim::<2>::apply(&k, &strain);
        let energy = e * Dim::<2>::contract(&stress, &strain);
        let c = Dim::<2>::complementary(&stress, nu);
        assert!((c - energy).abs() < 1e-12 * energy, "{c} against {energy}");
    }

    #[test]
    fn the_divergence_reads_the_stress_components_of_each_row() {
        // sigma = (x, 2y, 3x + 5y, 0): div = (1 + 5, 3 + 2).
        let grad = [[1.0, 0.0], [0.0, 2.0], [3.0, 5.0], [0.0, 0.0]];
        assert_eq!(Dim::<2>::divergence(&grad), [6.0, 5.0]);
        assert_eq!(Dim::<2>::component(1, 0), Dim::<2>::component(0, 1));
    }

    #[test]
    fn the_traction_gradient_gives_the_prescribed_stress_rates() {
        let k = Dim::<2>::stiffness(2.0e6, 0.3975);
        let g0 = [[1.5, -0.7], [0.4, -2.0]];
        let rate = |g: &[[f64; 2]; 2]| Dim::<2>::stress_rate(&k, g);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
        // A bottom edge (normal y) prescribes syy and sxy; the tangential
        // derivatives stay as the stencil gave them.
        let mut g = g0;
        Dim::<2>::traction_gradient(
            &k,
            &mut g,
            &[(0, 0.0), (0b10, 3.0e5), (0b10, -1.0e5), (0, 0.0)],
        );
        let s = rate(&g);
        assert!(close(s[1], 3.0e5) && close(s[2], -1.0e5), "{s:?}");
        assert_eq!((g[0][0], g[1][0]), (g0[0][0], g0[1][0]));
        // A free left edge (normal x): sxx = sxy = 0 rates, dvy/dy kept.
        let mut g = g0;
        Dim::<2>::traction_gradient(&k, &mut g, &[(0b01, 0.0), (0, 0.0), (0b01, 0.0), (0, 0.0)]);
        let s = rate(&g);
        assert!(close(s[0], 0.0) && close(s[2], 0.0), "{s:?}");
        assert_eq!((g[1][1], g[0][1]), (g0[1][1], g0[0][1]));
        // A corner of two traction edges: sxx, syy and sxy all as prescribed.
        let mut g = g0;
        let corner = [(0b01, 2.0e5), (0b10, -4.0e5), (0b11, 7.0e4), (0, 0.0)];
        Dim::<2>::traction_gradient(&k, &mut g, &corner);
        let s = rate(&g);
        assert!(
            close(s[0], 2.0e5) && close(s[1], -4.0e5) && close(s[2], 7.0e4),
            "{s:?}"
        );
        // Nothing prescribed: nothing changes.
        let mut g = g0;
        Dim::<2>::traction_gradient(&k, &mut g, &[(0, 1.0); 4]);
        assert_eq!(g, g0);
        let mut g = [[0.3]];
        Dim::<1>::traction_gradient(&5.0, &mut g, &[(1, 2.0)]);
        assert_eq!(g, [[0.4]]);
    }
}
