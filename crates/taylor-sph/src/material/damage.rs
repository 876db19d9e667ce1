//! Isotropic damage coupled to Perzyna viscoplasticity (eq. 8-13).

use super::exp_m1::{exp_m1_nonpositive, exp_m1_short, is_short};
use super::{Elastic, Flow, Model, Perzyna, Point, Rates};
use crate::dimension::{Components, Dim, Dimension, Tensor};
use serde::{Deserialize, Serialize};

/// Viscoplasticity with isotropic damage, eq. 8-13: the [`Perzyna`] model
/// driven by the effective stress σ~ = σ / (1 - D) (eq. 11), and
///
/// * the exponential damage law D(κ) = 1 - exp(-α (κ - κ0)) for κ >= κ0, else
///   0 (eq. 9);
/// * the flow function on the effective stress, Φ = ((q~ - f0) / f0)^N, with
///   q~ = q / (1 - D) (eq. 11);
/// * the damage rate Ḋ = D'(κ) κ̇ >= 0 (`NOTES.md`, point 1: the printed
///   D'(κ) ε̇_vp has the wrong sign in compression);
/// * σ̇ = (1 - D) C : (ε̇ - ε̇_vp) - Ḋ σ~ (eq. 10 with point 1), so that, for
///   κ >= κ0, S = -(1 - D) C : ε̇_vp - α κ̇ σ, which needs no division by 1 - D.
///
/// A point whose damage reaches `critical_damage` (or whose softened yield
/// stress reaches zero) has failed: D = 1, it carries no stress and its
/// material state stops changing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "DamageKeys", into = "DamageKeys")]
pub struct ViscoplasticDamage {
    /// The viscoplastic model that the damage drives.
    pub viscoplastic: Perzyna,
    /// α of eq. 9 (dimensionless).
    pub damage_alpha: f64,
    /// κ0 of eq. 9: the accumulated viscoplastic strain at which damage starts.
    pub damage_threshold: f64,
    /// Damage at which a point counts as failed, in (0, 1].
    pub critical_damage: f64,
}

/// The keys of a `viscoplastic-damage` material, as the scenario file has them.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DamageKeys {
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
    damage_alpha: f64,
    damage_threshold: f64,
    #[serde(default = "default_critical_damage")]
    critical_damage: f64,
}

fn one() -> f64 {
    1.0
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// The default `critical_damage`: a point keeping 1 % of its stiffness has failed.
pub const DEFAULT_CRITICAL_DAMAGE: f64 = 0.99;

fn default_critical_damage() -> f64 {
    DEFAULT_CRITICAL_DAMAGE
}

impl From<DamageKeys> for ViscoplasticDamage {
    fn from(k: DamageKeys) -> Self {
        ViscoplasticDamage {
            viscoplastic: Perzyna {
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
            },
            damage_alpha: k.damage_alpha,
            damage_threshold: k.damage_threshold,
            critical_damage: k.critical_damage,
        }
    }
}

impl From<ViscoplasticDamage> for DamageKeys {
    fn from(m: ViscoplasticDamage) -> Self {
        let v = m.viscoplastic;
        DamageKeys {
            density: v.elastic.density,
            young_modulus: v.elastic.young_modulus,
            poisson_ratio: v.elastic.poisson_ratio,
            yield_stress: v.yield_stress,
            hardening_modulus: v.hardening_modulus,
            fluidity: v.fluidity,
            exponent: v.exponent,
            residual_yield_stress: v.residual_yield_stress,
            damage_alpha: m.damage_alpha,
            damage_threshold: m.damage_threshold,
            critical_damage: m.critical_damage,
        }
    }
}

impl ViscoplasticDamage {
    /// The damage D(κ) of eq. 9, in [0, 1): 1 - e^{-α (κ - κ0)} computed at
    /// every κ and selected where κ >= κ0 (a select, not a branch, so that a
    /// loop over points vectorises), by `exp_m1_nonpositive`: the bits of
    /// the C library's `expm1`, with no call.
    #[inline(always)]
    pub fn damage(&self, kappa: f64) -> f64 {
        self.damage_of::<false>(kappa)
    }

    /// [`ViscoplasticDamage::damage`]; where `SHORT`, for a κ whose exponent
    /// is in the first range of `expm1` (`exp_m1_short`), or below κ0.
    #[inline(always)]
    fn damage_of<const SHORT: bool>(&self, kappa: f64) -> f64 {
        let x = -self.damage_alpha * (kappa - self.damage_threshold);
        let grown = -if SHORT {
            exp_m1_short(x)
        } else {
            exp_m1_nonpositive(x)
        };
        if kappa < self.damage_threshold {
            0.0
        } else {
            grown
        }
    }
}

/// The effective stress σ~ = σ / (1 - D) of a point of damage D < 1 (eq. 11);
/// σ itself where D = 0 (σ / 1 is σ: an undamaged point needs no division).
#[inline(always)]
pub(super) fn effective_stress<const D: usize>(stress: &Tensor<D>, damage: f64) -> Tensor<D>
where
    Dim<D>: Dimension<D>,
{
    if damage == 0.0 {
        *stress
    } else {
        let intact = 1.0 - damage;
        Tensor::<D>::from_fn(|c| stress[c] / intact)
    }
}

impl Flow for ViscoplasticDamage {
    fn exponent(&self) -> f64 {
        self.viscoplastic.exponent
    }

    /// The rates of a point of damage D < 1 (eq. 10-13 with `NOTES.md`,
    /// point 1); none (all +0) where it does not flow, where D >= 1 or f0 <= 0.
    #[inline(always)]
    fn rates_with<const D: usize, const LINEAR: bool>(&self, point: &Point<D>) -> Rates<D>
    where
        Dim<D>: Dimension<D>,
    {
        let Point {
            stress,
            kappa,
            damage,
        } = *point;
        let f0 = self.viscoplastic.current_yield(kappa);
        let intact = 1.0 - damage;
        let effective = effective_stress(&stress, damage);
        let (flows, kappa_rate, plastic) = self.viscoplastic.flow::<D, LINEAR>(&effective, f0);
        let slope = if kappa >= self.damage_threshold {
            self.damage_alpha
        } else {
            0.0
        };
        let stiffness = Dim::<D>::scaled(&self.elastic().stiffness::<D>(), intact);
        let elastic = Dim::<D>::apply(&stiffness, &plastic);
        let rates = Rates {
            source: Tensor::<D>::from_fn(|c| -elastic[c] - slope * stress[c] * kappa_rate),
            kappa: kappa_rate,
            plastic,
            damage: slope * intact * kappa_rate,
        };
        // Written without early returns, as `Perzyna::flow`.
        if (f0 > 0.0) & (intact > 0.0) & flows {
            rates
        } else {
            Rates::default()
        }
    }
}

impl Model for ViscoplasticDamage {
    fn elastic(&self) -> &Elastic {
        &self.viscoplastic.elastic
    }

    #[inline(always)]
    fn rates<const D: usize>(&self, point: &Point<D>) -> Rates<D>
    where
        Dim<D>: Dimension<D>,
    {
        self.rates_with::<D, false>(point)
    }

    #[inline(always)]
    fn damage(&self, kappa: f64) -> f64 {
        ViscoplasticDamage::damage(self, kappa)
    }

    /// The exponent -α (κ - κ0) of eq. 9 grows in magnitude with κ >= κ0,
    /// rounding included: if the largest κ's is in the first range of
    /// `expm1`, every κ's from κ0 to it is.
    #[inline(always)]
    fn damage_is_short(&self, kappa_max: f64) -> bool {
        is_short(-self.damage_alpha * (kappa_max - self.damage_threshold))
    }

    #[inline(always)]
    fn damage_short(&self, kappa: f64) -> f64 {
        self.damage_of::<true>(kappa)
    }

    #[inline(always)]
    fn has_failed(&self, kappa: f64, damage: f64) -> bool {
        (damage >= self.critical_damage) | (self.viscoplastic.current_yield(kappa) <= 0.0)
    }

    #[inline(always)]
    fn damage_limits(&self) -> Option<(f64, f64)> {
        Some((self.damage_threshold, self.critical_damage))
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
        self.backward_euler(predictor, h)
    }

    /// Undamaged, below the damage threshold, with a positive yield stress not
    /// exceeded.
    #[inline(always)]
    fn at_rest<const D: usize>(&self, point: &Point<D>) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        let f0 = self.viscoplastic.yield_to_compare(point.kappa);
        let within = Dim::<D>::within_von_mises(&point.stress, f0);
        // `&`, not `&&`: no branches, so that a loop over points vectorises.
        (point.damage == 0.0) & (point.kappa < self.damage_threshold) & within
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> ViscoplasticDamage {
        ViscoplasticDamage {
            viscoplastic: Perzyna {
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
            },
            damage_alpha: 5000.0,
            damage_threshold: 1e-4,
            critical_damage: 0.99,
        }
    }

    fn point(sigma: f64, kappa: f64, damage: f64) -> Point<1> {
        Point {
            stress: [sigma],
            kappa,
            damage,
        }
    }

    #[test]
    fn damage_law_starts_at_the_threshold_and_stays_below_one() {
        let m = model();
        assert_eq!(m.damage(0.0), 0.0);
        assert_eq!(m.damage(1e-4), 0.0);
        assert!((m.damage(1e-4 + 2e-4) - (1.0 - (-1.0f64).exp())).abs() < 1e-15);
        assert!(m.damage(1.0) <= 1.0);
    }

    #[test]
    fn below_the_threshold_damage_rates_reduce_to_perzyna() {
        let m = model();
        let p = point(-15e6, 0.0, 0.0);
        assert_eq!(m.rates(&p), m.viscoplastic.rates(&p));
    }

    #[test]
    fn damage_rate_is_positive_in_compression_and_tension() {
        let m = model();
        for sigma in [-12e6, 12e6] {
            let d = m.damage(2e-4);
            let r = m.rates(&point(sigma, 2e-4, d));
            assert!(r.damage > 0.0 && r.kappa > 0.0, "{sigma}: {r:?}");
            // D_dot = D'(kappa) kappa_dot, D' = alpha (1 - D).
            assert!((r.damage - 5000.0 * (1.0 - d) * r.kappa).abs() < 1e-9 * r.damage);
        }
    }

    #[test]
    fn the_effective_stress_drives_the_flow() {
        let m = model();
        // sigma / (1 - D) = 12e6 with D = 0.5: the overstress of an undamaged 12 MPa.
        let r = m.rates(&point(6e6, 0.0, 0.5));
        assert!((r.plastic[0] - 5.0 * 0.2).abs() < 1e-14);
    }

    #[test]
    fn a_damaged_plane_strain_point_flows_as_its_effective_stress_does() {
        let mut m = model();
        m.viscoplastic.elastic.poisson_ratio = Some(0.2);
        let stress = [-20e6, -5e6, 3e6, -5e6];
        let (d, kappa) = (0.4, 2e-4);
        let damaged = m.rates(&Point::<2> {
            stress: stress.map(|s| s * (1.0 - d)),
            kappa,
            damage: d,
        });
        let intact = m.viscoplastic.rates(&Point::<2> {
            stress,
            kappa,
            damage: 0.0,
        });
        for c in 0..4 {
            assert!((damaged.plastic[c] - intact.plastic[c]).abs() < 1e-14 * intact.kappa);
        }
        assert!((damaged.damage - 5000.0 * (1.0 - d) * damaged.kappa).abs() < 1e-9);
    }
}
