//! D = 2: plane strain.

use super::{Dim, Dimension};
use std::fmt::Debug;

/// The isotropic moduli of plane strain and of a solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lame {
    /// λ (Pa).
    pub lambda: f64,
    /// μ, the shear modulus (Pa).
    pub mu: f64,
}

impl Lame {
    /// The moduli of Young's modulus E and Poisson's ratio ν:
    /// λ = Eν/((1 + ν)(1 - 2ν)), μ = E/(2(1 + ν)).
    pub(super) fn isotropic(young_modulus: f64, poisson_ratio: f64) -> Self {
        let (e, nu) = (young_modulus, poisson_ratio);
        Self {
            lambda: e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
            mu: e / (2.0 * (1.0 + nu)),
        }
    }

    /// Both moduli times `intact` = 1 - D.
    #[inline(always)]
    pub(super) fn scaled(&self, intact: f64) -> Self {
        Self {
            lambda: self.lambda * intact,
            mu: self.mu * intact,
        }
    }

    /// The difference, modulus by modulus.
    #[inline(always)]
    pub(super) fn minus(&self, other: &Self) -> Self {
        Self {
            lambda: self.lambda - other.lambda,
            mu: self.mu - other.mu,
        }
    }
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

/// The shear traction (`axes`, `rate`) of σ_ab (a < b) on a point's faces:
/// σ̇_ab = μ (∂v_a/∂x_b + ∂v_b/∂x_a) gives the derivative normal to the face
/// that prescribes it, ∂v_a/∂x_b on a face of normal b (also where a face of
/// normal a meets it), else ∂v_b/∂x_a on a face of normal a.
#[inline]
pub(super) fn shear_traction<const D: usize>(
    k: &Lame,
    g: &mut [[f64; D]; D],
    (a, b): (usize, usize),
    (axes, rate): (u8, f64),
) {
    if axes & (1 << b) != 0 {
        g[a][b] = rate / k.mu - g[b][a];
    } else if axes & (1 << a) != 0 {
        g[b][a] = rate / k.mu - g[a][b];
    }
}

/// The normal tractions (`axes`, `rate`) of σ_aa, a < D, solved together:
/// with the k unknown normal strain rates (those of the axes whose faces
/// prescribe σ_aa) and the known ones summing to T, tr(ε̇) = (Σ σ̇_aa + 2μ T) /
/// (k λ + 2μ) and ε̇_aa = (σ̇_aa - λ tr(ε̇)) / 2μ; in plane strain εzz = 0 is
/// known.
#[inline]
pub(super) fn normal_tractions<const D: usize>(
    k: &Lame,
    g: &mut [[f64; D]; D],
    tractions: [(u8, f64); D],
) {
    let unknown: [bool; D] = std::array::from_fn(|a| tractions[a].0 & (1 << a) != 0);
    let count = unknown.iter().filter(|&&u| u).count();
    if count == 0 {
        return;
    }
    let (mut sum, mut known) = (0.0, 0.0);
    for a in 0..D {
        if unknown[a] {
            sum += tractions[a].1;
        } else {
            known += g[a][a];
        }
    }
    let trace = (sum + 2.0 * k.mu * known) / (count as f64 * k.lambda + 2.0 * k.mu);
    for a in (0..D).filter(|&a| unknown[a]) {
        g[a][a] = (tractions[a].1 - k.lambda * trace) / (2.0 * k.mu);
    }
}

/// The items of [`Dimension`] that read the isotropic moduli alike in plane
/// strain and in a solid: the stiffness of E and ν, its scaling by 1 - D and
/// differences, the P-wave modulus λ + 2μ, the flow modulus 3μ and the
/// impedance ρ sqrt(m / ρ).
macro_rules! isotropic_moduli {
    () => {
        fn stiffness(young_modulus: f64, poisson_ratio: f64) -> Lame {
            Lame::isotropic(young_modulus, poisson_ratio)
        }

        #[inline(always)]
        fn scaled(stiffness: &Lame, intact: f64) -> Lame {
            stiffness.scaled(intact)
        }

        #[inline(always)]
        fn difference(a: &Lame, b: &Lame) -> Lame {
            a.minus(b)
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
    };
}
pub(super) use isotropic_moduli;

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

    isotropic_moduli!();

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
        shear_traction(k, g, (0, 1), tractions[XY]);
        normal_tractions(k, g, [tractions[XX], tractions[YY]]);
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
