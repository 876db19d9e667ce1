//! Perzyna elasto-viscoplasticity with the von Mises criterion in J2 form
//! (eq. 2-6).

use super::{Elastic, Flow, Model, Point, Rates};
use crate::dimension::{Components, Dim, Dimension, Tensor};
use serde::{Deserialize, Serialize};

/// Perzyna viscoplasticity, eq. 2-6, in D dimensions:
///
/// * von Mises, q = sqrt(3/2 s:s) (eq. 5 in J2 form; q = |σ| in a bar), with
///   the flow direction ∂q/∂σ = (3/2) s / q (sign σ in a bar);
/// * flow function Φ = ((q - f0) / f0)^N (eq. 4) for q > f0, else 0;
/// * viscoplastic strain rate ε̇_vp = γ <Φ> (3/2) s / q (eq. 3);
/// * accumulated viscoplastic strain κ̇ = sqrt(2/3 ε̇_vp : ε̇_vp) = γ <Φ>;
/// * linear hardening (H > 0) or softening (H < 0) of the yield stress,
///   f0 = yield_stress + H κ (eq. 6, integrated: ḟ0 = H κ̇), softening no
///   lower than the residual yield stress f_res (0 unless given);
/// * stress rate σ̇ = C : (ε̇ - ε̇_vp) (eq. 2), so S = -C : ε̇_vp (eq. 7).
///
/// Softening cannot drive f0 below zero: where yield_stress + H κ <= 0 the
/// material point has lost all strength and is failed (it carries no stress).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "PerzynaKeys", into = "PerzynaKeys")]
pub struct Perzyna {
    /// The elastic part.
    pub elastic: Elastic,
    /// Initial yield stress f0 (Pa).
    pub yield_stress: f64,
    /// Hardening modulus H (Pa); negative values soften.
    pub hardening_modulus: f64,
    /// Fluidity γ (1/s).
    pub fluidity: f64,
    /// Exponent N of the flow function (>= 1).
    pub exponent: f64,
    /// The residual yield stress f_res (Pa) below which softening does not
    /// take f0: 0, the paper's model, unless given.
    pub residual_yield_stress: f64,
}

/// The keys of a `viscoplastic` material, as the scenario file has them.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PerzynaKeys {
    density: f64,
    young_modulus: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    poisson_ratio: Option<f64>,
    yield_stress: f64,
    #[serde(default)]
    hardening_modulus: f64,
    fluidity: f64,
    #[serde(default = "one")]
    exponent: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    residual_yield_stress: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn one() -> f64 {
    1.0
}

impl From<PerzynaKeys> for Perzyna {
    fn from(k: PerzynaKeys) -> Self {
        Perzyna {
            elastic: Elastic {
                density: k.density,
                young_modulus: k.young_modulus,
                poisson_ratio: k.poisson_ratio,
            },
            yield_stress: k.yield_stress,
            hardening_modulus: k.hardening_modulus,
            fluidity: k.fluidity,
            exponent: k.exponent,
            residual_yield_stress: k.residual_yield_stress,
        }
    }
}

impl From<Perzyna> for PerzynaKeys {
    fn from(m: Perzyna) -> Self {
        PerzynaKeys {
            density: m.elastic.density,
            young_modulus: m.elastic.young_modulus,
            poisson_ratio: m.elastic.poisson_ratio,
            yield_stress: m.yield_stress,
            hardening_modulus: m.hardening_modulus,
            fluidity: m.fluidity,
            exponent: m.exponent,
            residual_yield_stress: m.residual_yield_stress,
        }
    }
}

impl Perzyna {
    /// The current yield stress f0 = max(yield_stress + H κ, f_res) (eq. 6
    /// with the residual yield stress), which is 0 once softening has consumed
    /// it where f_res = 0. Where yield_stress + H κ > 0 and f_res = 0 it is
    /// that sum, to the bit.
    #[inline(always)]
    pub fn current_yield(&self, kappa: f64) -> f64 {
        (self.yield_stress + self.hardening_modulus * kappa).max(self.residual_yield_stress)
    }

    /// [`Self::current_yield`] for a test that only compares it, with 0 and
    /// with stresses: the larger term chosen by `>`, one instruction where
    /// `max` also treats NaN apart. Both give f_res where the sum is NaN;
    /// they differ only in the sign of a zero f0, which no comparison sees.
    #[inline(always)]
    pub(crate) fn yield_to_compare(&self, kappa: f64) -> f64 {
        let sum = self.yield_stress + self.hardening_modulus * kappa;
        if sum > self.residual_yield_stress {
            sum
        } else {
            self.residual_yield_stress
        }
    }

    /// The flow of a stress `stress` (the effective stress of a damaged point)
    /// at a current yield stress `f0 > 0`: κ̇ = γ <Φ> and ε̇_vp = κ̇ (3/2) s / q
    /// (eq. 3-5), with whether it flows at all (q > f0 and Φ > 0); the rates
    /// mean nothing where it does not.
    ///
    /// Written without early returns, so that a loop over points can take the
    /// flow of several at once; the caller selects the rates where it flows.
    /// `LINEAR` says that N = 1, known where the caller is compiled.
    #[inline(always)]
    pub fn flow<const D: usize, const LINEAR: bool>(
        &self,
        stress: &Tensor<D>,
        f0: f64,
    ) -> (bool, f64, Tensor<D>)
    where
        Dim<D>: Dimension<D>,
    {
        let q = Dim::<D>::von_mises(stress);
        let ratio = (q - f0) / f0;
        // pow(x, 1) is x exactly: the common N = 1 skips the power.
        let phi = if LINEAR || self.exponent == 1.0 {
            ratio
        } else {
            power(ratio, self.exponent)
        };
        let rate = self.fluidity * phi;
        let direction = Dim::<D>::flow_direction(stress, q);
        let flows = (q > f0) & (rate != 0.0);
        (flows, rate, Tensor::<D>::from_fn(|c| rate * direction[c]))
    }
}

/// x^n, kept out of line: a loop over points whose flow is linear (N = 1)
/// then never computes it, where the compiler would otherwise compute it at
/// every point and select.
#[inline(never)]
fn power(x: f64, n: f64) -> f64 {
    x.powf(n)
}

impl Flow for Perzyna {
    fn exponent(&self) -> f64 {
        self.exponent
    }

    /// S = -C : ε̇_vp, κ̇ = γ <Φ>; no rates at or inside the yield surface
    /// (all +0) or where f0 <= 0.
    #[inline(always)]
    fn rates_with<const D: usize, const LINEAR: bool>(&self, point: &Point<D>) -> Rates<D>
    where
        Dim<D>: Dimension<D>,
    {
        let f0 = self.current_yield(point.kappa);
        let (flows, kappa, plastic) = self.flow::<D, LINEAR>(&point.stress, f0);
        let elastic = Dim::<D>::apply(&self.elastic.stiffness::<D>(), &plastic);
        let rates = Rates {
            source: Tensor::<D>::from_fn(|c| -elastic[c]),
            kappa,
            plastic,
            damage: 0.0,
        };
        if (f0 > 0.0) & flows {
            rates
        } else {
            Rates::default()
        }
    }
}

impl Model for Perzyna {
    fn elastic(&self) -> &Elastic {
        &self.elastic
    }

    #[inline(always)]
    fn rates<const D: usize>(&self, point: &Point<D>) -> Rates<D>
    where
        Dim<D>: Dimension<D>,
    {
        self.rates_with::<D, false>(point)
    }

    #[inline(always)]
    fn has_failed(&self, kappa: f64, _damage: f64) -> bool {
        self.current_yield(kappa) <= 0.0
    }

    #[inline(always)]
    fn stiff<const D: usize>(&self, kappa: f64, horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        self.stiff_at::<D>(kappa, horizon)
    }

    #[inline(always)]
    fn may_be_stiff<const D: usize>(&self, kappa: (f64, f64), horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        self.may_be_stiff_within::<D>(kappa, horizon)
    }

    #[inline(always)]
    fn relax<const D: usize>(&self, predictor: &Point<D>, h: f64) -> Point<D>
    where
        Dim<D>: Dimension<D>,
    {
        let (stress, kappa) = self.backward_euler(&predictor.stress, predictor.kappa, h);
        Point {
            stress,
            kappa,
            damage: predictor.damage,
        }
    }

    /// A positive yield stress not exceeded.
    #[inline(always)]
    fn at_rest<const D: usize>(&self, point: &Point<D>) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        Dim::<D>::within_von_mises(&point.stress, self.yield_to_compare(point.kappa))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bar() -> Perzyna {
        Perzyna {
            elastic: Elastic {
                density: 2400.0,
                young_modulus: 36e9,
                poisson_ratio: None,
            },
            yield_stress: 10e6,
            hardening_modulus: -3.6e9,
            fluidity: 5.0,
            exponent: 1.0,
            residual_yield_stress: 0.0,
        }
    }

    fn point(sigma: f64, kappa: f64) -> Point<1> {
        Point {
            stress: [sigma],
            kappa,
            damage: 0.0,
        }
    }

    #[test]
    fn no_flow_at_or_below_the_yield_stress() {
        let m = bar();
        assert_eq!(m.rates(&point(10e6, 0.0)), Rates::default());
        assert_eq!(m.rates(&point(-9e6, 0.0)), Rates::default());
    }

    #[test]
    fn flow_follows_the_sign_of_the_stress_with_the_linear_overstress() {
        let m = bar();
        let r = m.rates(&point(-15e6, 0.0));
        assert!((r.plastic[0] + 5.0 * 0.5).abs() < 1e-15);
        assert!((r.kappa - 2.5).abs() < 1e-15);
        assert!((r.source[0] - 36e9 * 2.5).abs() < 1e-3);
    }

    #[test]
    fn softening_lowers_the_yield_stress_and_stops_at_zero_strength() {
        let m = bar();
        assert!((m.current_yield(1e-3) - 6.4e6).abs() < 1e-6);
        // f0 = 0 at kappa = 10e6 / 3.6e9: no flow rule is defined; no NaN either.
        assert_eq!(m.rates(&point(1e6, 3e-3)), Rates::default());
    }

    #[test]
    fn plane_strain_flow_is_deviatoric_and_its_rate_is_kappa_dot() {
        let mut m = bar();
        m.elastic.poisson_ratio = Some(0.2);
        // Uniaxial strain state: sxx = -20 MPa, syy = szz = -5 MPa, q = 15 MPa.
        let p = Point::<2> {
            stress: [-20e6, -5e6, 0.0, -5e6],
            kappa: 0.0,
            damage: 0.0,
        };
        let r = m.rates(&p);
        // kappa_dot = gamma (q - f0) / f0 = 5 * 0.5.
        assert!((r.kappa - 2.5).abs() < 1e-14);
        let e = r.plastic;
        assert!((e[0] + e[1] + e[3]).abs() < 1e-14 * r.kappa);
        let equivalent = (2.0 / 3.0 * Dim::<2>::contract(&e, &e)).sqrt();
        assert!((equivalent - r.kappa).abs() < 1e-14);
        // Along sxx: (3/2) s_xx / q = -1, and S = -2 mu eps_vp (deviatoric flow).
        assert!((e[0] + 2.5).abs() < 1e-14);
        let mu = 36e9 / (2.0 * 1.2);
        for (c, (s, e)) in r.source.iter().zip(e).enumerate() {
            assert!((s + 2.0 * mu * e).abs() < 1e-6, "{c}");
        }
    }
}
