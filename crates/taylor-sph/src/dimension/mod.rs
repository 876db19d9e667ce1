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
//! - **D = 3: a solid.** The stress is σxx, σyy, σzz, σxy, σxz, σyz, the
//!   strain the same six components, the stiffness that of plane strain
//!   without its constraint (`../shared/design/3d.md`).
//!
//! A symmetric tensor at a point is stored in the stress layout, one `f64` per
//! component ([`Dimension::STRESS`]); the shear component is the tensor's
//! (σxy, εxy), not Voigt's engineering strain.

use std::fmt::Debug;
use std::ops::{Index, IndexMut};

mod plane;
mod solid;
#[cfg(test)]
mod tests;
mod uniaxial;

pub use plane::Lame;

/// The dimension D as a type, so that the point types of D dimensions can be
/// named: `Dim<D>: Dimension<D>` holds for D = 1, 2 and 3.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Dim<const D: usize>;

/// One of a thing of each dimension a body can have (a scenario, a
/// simulation): what a file of a dimension found only once it is read holds.
/// [`with_dimension!`](crate::with_dimension) is the one dispatch on it.
#[derive(Debug, Clone, PartialEq)]
pub enum ByDimension<One, Two, Three> {
    /// The bar's (D = 1).
    One(One),
    /// Plane strain's (D = 2).
    Two(Two),
    /// A solid's (D = 3).
    Three(Three),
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
            $crate::dimension::ByDimension::Three($x) => $body,
        }
    };
}

/// The [`ByDimension`](crate::dimension::ByDimension) of the same dimension
/// as `$any` that holds `$body`, with `$x` bound to the content of `$any`:
/// [`with_dimension!`](crate::with_dimension) for a result of each dimension.
#[macro_export]
macro_rules! map_dimension {
    ($any:expr, $x:ident => $body:expr) => {
        match $any {
            $crate::dimension::ByDimension::One($x) => $crate::dimension::ByDimension::One($body),
            $crate::dimension::ByDimension::Two($x) => $crate::dimension::ByDimension::Two($body),
            $crate::dimension::ByDimension::Three($x) => {
                $crate::dimension::ByDimension::Three($body)
            }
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
