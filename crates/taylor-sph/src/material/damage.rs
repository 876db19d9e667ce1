//! Isotropic damage coupled to Perzyna viscoplasticity (eq. 8-13).

use super::{Perzyna, Rates};
use serde::{Deserialize, Serialize};

/// Viscoplasticity with isotropic damage, eq. 8-13: the Perzyna model of
/// [`Perzyna`] driven by the effective stress sigma / (1 - D), and
///
/// * the exponential damage law D(kappa) = 1 - exp(-alpha (kappa - kappa0)) for
///   kappa >= kappa0, else 0 (eq. 9);
/// * the flow function on the effective stress, phi = ((f / (1 - D) - f0) / f0)^N
///   (eq. 11);
/// * the damage rate D_dot = D'(kappa) kappa_dot >= 0 (`NOTES.md`, point 1: the
///   printed D'(kappa) eps_vp_dot has the wrong sign in compression);
/// * sigma_dot = E (1 - D) (v_x - eps_vp_dot) - E eps_e D_dot with
///   eps_e = sigma / ((1 - D) E) (eq. 10 with point 1), so that, for kappa >= kappa0,
///   S_sigma = -E (1 - D) eps_vp_dot - sigma D_dot / (1 - D)
///   = -E (1 - D) eps_vp_dot - alpha sigma kappa_dot, which needs no division by 1 - D.
///
/// A point whose damage reaches `critical_damage` (or whose softened yield stress
/// reaches zero) has failed: D = 1, it carries no stress and its material state
/// stops changing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscoplasticDamage {
    /// Density rho (kg/m^3).
    pub density: f64,
    /// Young's modulus E of the undamaged material (Pa).
    pub young_modulus: f64,
    /// Initial yield stress f0 (Pa).
    pub yield_stress: f64,
    /// Hardening modulus H (Pa); negative values soften.
    #[serde(default)]
    pub hardening_modulus: f64,
    /// Fluidity gamma (1/s).
    pub fluidity: f64,
    /// Exponent N of the flow function (>= 1).
    #[serde(default = "one")]
    pub exponent: f64,
    /// alpha of eq. 9 (dimensionless).
    pub damage_alpha: f64,
    /// kappa0 of eq. 9: the accumulated viscoplastic strain at which damage starts.
    pub damage_threshold: f64,
    /// Damage at which a point counts as failed, in (0, 1].
    #[serde(default = "default_critical_damage")]
    pub critical_damage: f64,
}

fn one() -> f64 {
    1.0
}

/// The default `critical_damage`: a point keeping 1 % of its stiffness has failed.
pub const DEFAULT_CRITICAL_DAMAGE: f64 = 0.99;

fn default_critical_damage() -> f64 {
    DEFAULT_CRITICAL_DAMAGE
}

impl ViscoplasticDamage {
    /// The undamaged viscoplastic model that the damage wraps.
    pub fn base(&self) -> Perzyna {
        Perzyna {
            density: self.density,
            young_modulus: self.young_modulus,
            yield_stress: self.yield_stress,
            hardening_modulus: self.hardening_modulus,
            fluidity: self.fluidity,
            exponent: self.exponent,
        }
    }

    /// The damage D(kappa) of eq. 9, in [0, 1).
    pub fn damage(&self, kappa: f64) -> f64 {
        if kappa < self.damage_threshold {
            0.0
        } else {
            -(-self.damage_alpha * (kappa - self.damage_threshold)).exp_m1()
        }
    }

    /// Rates of a point of damage `damage` < 1 (eq. 10-13 with `NOTES.md`, point 1).
    pub fn rates(&self, sigma: f64, kappa: f64, damage: f64) -> Rates {
        let base = self.base();
        let f0 = base.current_yield(kappa);
        let intact = 1.0 - damage;
        if f0 <= 0.0 || intact <= 0.0 {
            return Rates::default();
        }
        // sigma / 1 is sigma: an undamaged point needs no division.
        let effective = if damage == 0.0 { sigma } else { sigma / intact };
        let eps_vp = base.flow_rate(effective, f0);
        if eps_vp == 0.0 {
            return Rates::default();
        }
        let kappa_rate = eps_vp.abs();
        let damage_slope = if kappa >= self.damage_threshold {
            self.damage_alpha
        } else {
            0.0
        };
        Rates {
            sigma: -self.young_modulus * intact * eps_vp - damage_slope * sigma * kappa_rate,
            kappa: kappa_rate,
            eps_vp,
            damage: damage_slope * intact * kappa_rate,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> ViscoplasticDamage {
        ViscoplasticDamage {
            density: 2400.0,
            young_modulus: 36e9,
            yield_stress: 10e6,
            hardening_modulus: -3.6e9,
            fluidity: 5.0,
            exponent: 1.0,
            damage_alpha: 5000.0,
            damage_threshold: 1e-4,
            critical_damage: 0.99,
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
        assert_eq!(m.rates(-15e6, 0.0, 0.0), m.base().rates(-15e6, 0.0));
    }

    #[test]
    fn damage_rate_is_positive_in_compression_and_tension() {
        let m = model();
        for sigma in [-12e6, 12e6] {
            let r = m.rates(sigma, 2e-4, m.damage(2e-4));
            assert!(r.damage > 0.0 && r.kappa > 0.0, "{sigma}: {r:?}");
            // D_dot = D'(kappa) kappa_dot, D' = alpha (1 - D).
            let d = m.damage(2e-4);
            assert!((r.damage - 5000.0 * (1.0 - d) * r.kappa).abs() < 1e-9 * r.damage);
        }
    }

    #[test]
    fn the_effective_stress_drives_the_flow() {
        let m = model();
        // sigma / (1 - D) = 12e6 with D = 0.5: the overstress of an undamaged 12 MPa.
        let r = m.rates(6e6, 0.0, 0.5);
        assert!((r.eps_vp - 5.0 * 0.2).abs() < 1e-14);
    }
}
