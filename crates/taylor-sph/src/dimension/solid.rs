//! D = 3: a solid, every component of the stress and the strain an unknown
//! (`../shared/design/3d.md`).

use super::plane::{isotropic_moduli, normal_tractions, shear_traction};
use super::{Dim, Dimension, Lame};
use std::fmt::Debug;

/// Index of σxx, σyy, σzz, σxy, σxz and σyz in the layout of a solid (and of
/// the strain's components, alike).
const XX: usize = 0;
const YY: usize = 1;
const ZZ: usize = 2;
const XY: usize = 3;
const XZ: usize = 4;
const YZ: usize = 5;

/// The shear components with their axes (a, b), a < b.
const SHEARS: [(usize, (usize, usize)); 3] = [(XY, (0, 1)), (XZ, (0, 2)), (YZ, (1, 2))];

/// q² = 3/2 s:s, as rounded before q's root, in the form of the principal
/// differences, ½ [(σxx - σyy)² + (σyy - σzz)² + (σzz - σxx)²] +
/// 3 (σxy² + σxz² + σyz²), which needs no mean: the plane-strain form with
/// the two shears it lacks, so that a stress of plane strain has the same q.
#[inline(always)]
fn von_mises_squared(s: &[f64; 6]) -> f64 {
    let (a, b, c) = (s[XX] - s[YY], s[YY] - s[ZZ], s[ZZ] - s[XX]);
    0.5 * (a * a + b * b + c * c) + 3.0 * (s[XY] * s[XY] + s[XZ] * s[XZ] + s[YZ] * s[YZ])
}

impl Dimension<3> for Dim<3> {
    type Tensor = [f64; 6];
    type Strain = [f64; 6];
    type PerStress<T: Send + Sync + Debug> = [T; 6];
    type PerStrain<T: Send + Sync + Debug> = [T; 6];
    type Stiffness = Lame;

    const STRESS: &'static [&'static str] = &["sxx", "syy", "szz", "sxy", "sxz", "syz"];
    const STRAIN: &'static [&'static str] = &["exx", "eyy", "ezz", "exy", "exz", "eyz"];
    const STRESS_KEYS: &'static [&'static str] = Self::STRESS;
    const NORMALS: &'static [usize] = &[XX, YY, ZZ];
    const SHEAR: usize = XY;
    const SHEAR_TO_MISES: f64 = 1.732_050_807_568_877_2;

    #[inline(always)]
    fn component(a: usize, b: usize) -> usize {
        match (a.min(b), a.max(b)) {
            (0, 0) => XX,
            (1, 1) => YY,
            (2, 2) => ZZ,
            (0, 1) => XY,
            (0, 2) => XZ,
            _ => YZ,
        }
    }

    isotropic_moduli!();

    #[inline(always)]
    fn stress_rate(k: &Lame, g: &[[f64; 3]; 3]) -> [f64; 6] {
        Self::apply(k, &Self::strain_rate(g))
    }

    /// σ = λ tr(ε) I + 2μ ε.
    #[inline(always)]
    fn apply(k: &Lame, e: &[f64; 6]) -> [f64; 6] {
        let volumetric = k.lambda * (e[XX] + e[YY] + e[ZZ]);
        let two_mu = 2.0 * k.mu;
        [
            volumetric + two_mu * e[XX],
            volumetric + two_mu * e[YY],
            volumetric + two_mu * e[ZZ],
            two_mu * e[XY],
            two_mu * e[XZ],
            two_mu * e[YZ],
        ]
    }

    #[inline(always)]
    fn strain_rate(g: &[[f64; 3]; 3]) -> [f64; 6] {
        [
            g[0][0],
            g[1][1],
            g[2][2],
            0.5 * (g[0][1] + g[1][0]),
            0.5 * (g[0][2] + g[2][0]),
            0.5 * (g[1][2] + g[2][1]),
        ]
    }

    /// ε = ((1 + ν) σ - ν tr(σ) I) / E.
    fn elastic_strain(e: f64, nu: f64, s: &[f64; 6]) -> [f64; 6] {
        let trace = nu * (s[XX] + s[YY] + s[ZZ]);
        std::array::from_fn(|c| {
            if c < 3 {
                ((1.0 + nu) * s[c] - trace) / e
            } else {
                (1.0 + nu) * s[c] / e
            }
        })
    }

    /// Each shear traction gives the derivative normal to the face that
    /// prescribes it (the plane-strain rule for each pair of axes); the normal
    /// ones are solved together, tr(ε̇) over all three axes.
    fn traction_gradient(k: &Lame, g: &mut [[f64; 3]; 3], tractions: &[(u8, f64); 6]) {
        for (c, axes) in SHEARS {
            shear_traction(k, g, axes, tractions[c]);
        }
        normal_tractions(k, g, [tractions[XX], tractions[YY], tractions[ZZ]]);
    }

    /// (div σ)_a = Σ_b ∂σ_ab/∂x_b.
    #[inline(always)]
    fn divergence(g: &[[f64; 3]; 6]) -> [f64; 3] {
        [
            g[XX][0] + g[XY][1] + g[XZ][2],
            g[XY][0] + g[YY][1] + g[YZ][2],
            g[XZ][0] + g[YZ][1] + g[ZZ][2],
        ]
    }

    #[inline(always)]
    fn von_mises(s: &[f64; 6]) -> f64 {
        von_mises_squared(s).sqrt()
    }

    /// y <= fl(f0²), y = fl(q²), as in plane strain.
    #[inline(always)]
    fn within_von_mises(s: &[f64; 6], f0: f64) -> bool {
        (1e-150..=1e150).contains(&f0) & (von_mises_squared(s) <= f0 * f0)
    }

    #[inline(always)]
    fn pressure(s: &[f64; 6]) -> f64 {
        -(s[XX] + s[YY] + s[ZZ]) / 3.0
    }

    #[inline(always)]
    fn flow_direction(s: &[f64; 6], q: f64) -> [f64; 6] {
        let mean = (s[XX] + s[YY] + s[ZZ]) / 3.0;
        let k = 1.5 / q;
        std::array::from_fn(|c| if c < 3 { k * (s[c] - mean) } else { k * s[c] })
    }

    #[inline(always)]
    fn contract(s: &[f64; 6], e: &[f64; 6]) -> f64 {
        s[XX] * e[XX]
            + s[YY] * e[YY]
            + s[ZZ] * e[ZZ]
            + 2.0 * (s[XY] * e[XY] + s[XZ] * e[XZ] + s[YZ] * e[YZ])
    }

    fn complementary(s: &[f64; 6], nu: f64) -> f64 {
        let squares = s[XX] * s[XX] + s[YY] * s[YY] + s[ZZ] * s[ZZ];
        let products = s[XX] * s[YY] + s[YY] * s[ZZ] + s[ZZ] * s[XX];
        let shears = s[XY] * s[XY] + s[XZ] * s[XZ] + s[YZ] * s[YZ];
        squares - 2.0 * nu * products + 2.0 * (1.0 + nu) * shears
    }

    #[inline(always)]
    fn weighted_complementary(weight: f64, s: &[f64; 6], nu: f64) -> f64 {
        weight * Self::complementary(s, nu)
    }
}
