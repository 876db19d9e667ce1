//! The balance laws of the body: paper eq. 12-14 and their D-dimensional form,
//! written once and read by every scheme, the stability analysis and the
//! material-point integrator.
//!
//! With the velocity v and the stress σ as unknowns (a mixed, first-order
//! system; small strain, total Lagrangian):
//!
//! ```text
//!   ρ ∂v/∂t = div σ                                  (momentum, eq. 13)
//!   ∂σ/∂t  = (1 - D) C : sym(∇v) + S(σ, κ, D)        (rate constitutive law, eq. 12 with eq. 10)
//!   ∂ε/∂t  = sym(∇v),    ∂κ/∂t = κ̇(σ, κ, D)
//! ```
//!
//! In a bar (D = 1, uniaxial stress) C : sym(∇v) = E v_x and this is eq. 14,
//! U_t + A U_x = S with U = (σ, v), A = [[0, -E (1 - D)], [-1/ρ, 0]] and
//! S = (S_σ, 0). In D dimensions it is U_t + Σ_b A_b ∂U/∂x_b = S, one flux
//! matrix per direction; only the rows of σ carry a coefficient that varies,
//! -(1 - D) C, since the rows of v have the constant -1/ρ.
//!
//! The two-step Taylor scheme (eq. 16-23) takes, at each point,
//!
//! ```text
//!   first step  (eq. 19):  U^{n+1/2} = U^n + dt/2 (S - A U_x)^n
//!   second step (eq. 23):  U^{n+1}   = U^n + dt (S^{n+1/2} + A^n U_x^n - A^{n+1/2} U_x^n - A^n U_x^{n+1/2})
//! ```
//!
//! with the fields at each stage interpolated from the other particle set and
//! their gradients by the corrected operators (eq. 27-34). [`Balance`] gives
//! these updates of one point; the schemes call them in their loops. Each
//! sum is written in the order of the equations above, so that every caller
//! gets the same bits.

use crate::dimension::{Components, Dim, Dimension, Stiffness, Strain, Tensor};

/// What the balance laws read of the material: the density and the elastic
/// stiffness C.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Balance<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    inv_rho: f64,
    stiffness: Stiffness<D>,
}

/// The terms of the second step that a source brings (eq. 23): S^{n+1/2}, the
/// stiffness at the half step (1 - D^{n+1/2}) C, and the velocity gradient at
/// t^n that A^n - A^{n+1/2} multiplies.
#[derive(Debug, Clone, Copy)]
pub struct HalfStepTerms<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// S^{n+1/2}.
    pub source: &'a Tensor<D>,
    /// (1 - D^{n+1/2}) C.
    pub stiffness: &'a Stiffness<D>,
    /// ∇v^n.
    pub grad_v: &'a [[f64; D]; D],
}

impl<const D: usize> Balance<D>
where
    Dim<D>: Dimension<D>,
{
    /// The laws of a material of density ρ and undamaged stiffness C.
    pub fn new(density: f64, stiffness: Stiffness<D>) -> Self {
        Self {
            inv_rho: 1.0 / density,
            stiffness,
        }
    }

    /// 1 / ρ.
    pub fn inv_rho(&self) -> f64 {
        self.inv_rho
    }

    /// The undamaged stiffness C.
    pub fn stiffness(&self) -> &Stiffness<D> {
        &self.stiffness
    }

    /// The stiffness of a point of damage D, (1 - D) C (eq. 10).
    #[inline(always)]
    pub fn damaged(&self, damage: f64) -> Stiffness<D> {
        Dim::<D>::scaled(&self.stiffness, 1.0 - damage)
    }

    /// v + dt div σ / ρ (eq. 13 over a time dt).
    #[inline(always)]
    pub fn velocity(&self, dt: f64, v: &[f64; D], div_stress: &[f64; D]) -> [f64; D] {
        std::array::from_fn(|a| v[a] + dt * self.inv_rho * div_stress[a])
    }

    /// ∂v/∂t = div σ / ρ (eq. 13).
    #[inline(always)]
    pub fn acceleration(&self, div_stress: &[f64; D]) -> [f64; D] {
        std::array::from_fn(|a| self.inv_rho * div_stress[a])
    }

    /// ∂σ/∂t = (1 - D) C : sym(∇v) + S (eq. 12), with the damaged stiffness
    /// `stiffness` and the source `source`.
    #[inline(always)]
    pub fn stress_rate(
        &self,
        stiffness: &Stiffness<D>,
        grad_v: &[[f64; D]; D],
        source: &Tensor<D>,
    ) -> Tensor<D> {
        let elastic = Dim::<D>::stress_rate(stiffness, grad_v);
        Tensor::<D>::from_fn(|c| elastic[c] + source[c])
    }

    /// The stress of the first step (eq. 19): σ + dt/2 (S + (1 - D) C : sym(∇v)),
    /// with `half_dt` = dt/2, the damaged stiffness `stiffness` and the source
    /// (`None`: an elastic material, no source term at all).
    #[inline(always)]
    pub fn half_step_stress(
        half_dt: f64,
        stress: &Tensor<D>,
        source: Option<&Tensor<D>>,
        stiffness: &Stiffness<D>,
        grad_v: &[[f64; D]; D],
    ) -> Tensor<D> {
        let elastic = Dim::<D>::stress_rate(stiffness, grad_v);
        Tensor::<D>::from_fn(|c| {
            let rate = match source {
                Some(s) => s[c] + elastic[c],
                None => elastic[c],
            };
            stress[c] + half_dt * rate
        })
    }

    /// The stress of the second step (eq. 23), with `stiffness` = (1 - D^n) C:
    ///
    /// ```text
    /// σ^n + dt (S^{n+1/2} + ((1 - D^{n+1/2}) C - (1 - D^n) C) : sym(∇v^n)
    ///           + (1 - D^n) C : sym(∇v^{n+1/2}));
    /// ```
    ///
    /// an elastic material (`half` = `None`) has neither the source nor the
    /// change of stiffness.
    #[inline(always)]
    pub fn full_step_stress(
        dt: f64,
        stress: &Tensor<D>,
        half: Option<HalfStepTerms<'_, D>>,
        stiffness: &Stiffness<D>,
        grad_v_half: &[[f64; D]; D],
    ) -> Tensor<D> {
        let elastic = Dim::<D>::stress_rate(stiffness, grad_v_half);
        let change = half.map(|h| {
            let k = Dim::<D>::difference(h.stiffness, stiffness);
            (h.source, Dim::<D>::stress_rate(&k, h.grad_v))
        });
        Tensor::<D>::from_fn(|c| {
            let rate = match &change {
                Some((source, change)) => source[c] + change[c] + elastic[c],
                None => elastic[c],
            };
            stress[c] + dt * rate
        })
    }

    /// ε + dt sym(∇v), a strain advanced over dt.
    #[inline(always)]
    pub fn strain(dt: f64, strain: &Strain<D>, grad_v: &[[f64; D]; D]) -> Strain<D> {
        let rate = Dim::<D>::strain_rate(grad_v);
        Strain::<D>::from_fn(|c| strain[c] + dt * rate[c])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scheme's first and second steps in 1D are the lines of eq. 19 and 23.
    #[test]
    fn in_one_dimension_the_steps_are_those_of_eq_19_and_23() {
        let b = Balance::<1>::new(2000.0, 8.0e7);
        let (dt, sigma, source, damage, dv) = (1e-4, -3.0e5, 2.0e8, 0.25, 1.0e-3);
        let k = b.damaged(damage);
        assert_eq!(k, 8.0e7 * (1.0 - damage));
        let half = Balance::<1>::half_step_stress(0.5 * dt, &[sigma], Some(&[source]), &k, &[[dv]]);
        assert_eq!(
            half[0],
            sigma + 0.5 * dt * (source + 8.0e7 * (1.0 - damage) * dv)
        );
        let (dv_half, k_half) = (2.0e-3, b.damaged(0.5));
        let full = Balance::<1>::full_step_stress(
            dt,
            &[sigma],
            Some(HalfStepTerms {
                source: &[source],
                stiffness: &k_half,
                grad_v: &[[dv]],
            }),
            &k,
            &[[dv_half]],
        );
        assert_eq!(
            full[0],
            sigma + dt * (source + (k_half - k) * dv + k * dv_half)
        );
        assert_eq!(
            b.velocity(dt, &[1.0], &[4.0e5]),
            [1.0 + dt / 2000.0 * 4.0e5]
        );
    }

    /// A uniform velocity gradient in plane strain: the stress rate is C : ε̇
    /// and the momentum balance sees no divergence.
    #[test]
    fn in_plane_strain_a_uniaxial_strain_rate_loads_every_normal_stress() {
        let (e, nu) = (8.0e7, 0.25);
        let b = Balance::<2>::new(2000.0, Dim::<2>::stiffness(e, nu));
        let g = [[-10.0, 0.0], [0.0, 0.0]];
        let rate = b.stress_rate(b.stiffness(), &g, &[0.0; 4]);
        let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
        let mu = e / (2.0 * (1.0 + nu));
        let want = [
            -10.0 * (lambda + 2.0 * mu),
            -10.0 * lambda,
            0.0,
            -10.0 * lambda,
        ];
        for c in 0..4 {
            assert!((rate[c] - want[c]).abs() < 1e-6 * want[0].abs(), "{c}");
        }
        assert_eq!(b.acceleration(&[0.0, 0.0]), [0.0, 0.0]);
    }
}
