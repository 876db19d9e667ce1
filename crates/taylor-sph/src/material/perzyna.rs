//! Perzyna elasto-viscoplasticity with the von Mises criterion (eq. 2-6).

use super::Rates;
use serde::{Deserialize, Serialize};

/// Perzyna viscoplasticity, eq. 2-6, in 1D:
///
/// * von Mises, f = sqrt(3 J2) = |sigma| (eq. 5), df/dsigma = sign(sigma);
/// * flow function phi = ((f - f0) / f0)^N (eq. 4) for f > f0, else 0;
/// * viscoplastic strain rate `eps_vp_dot = gamma <phi> sign(sigma)` (eq. 3);
/// * accumulated viscoplastic strain kappa_dot = |eps_vp_dot|;
/// * linear hardening (H > 0) or softening (H < 0) of the yield stress,
///   f0 = yield_stress + H kappa (eq. 6, integrated: f0_dot = H kappa_dot);
/// * stress rate sigma_dot = E (v_x - eps_vp_dot) (eq. 2), so S_sigma = -E eps_vp_dot (eq. 7).
///
/// Softening cannot drive f0 below zero: where yield_stress + H kappa <= 0 the
/// material point has lost all strength and is failed (it carries no stress).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Perzyna {
    /// Density rho (kg/m^3).
    pub density: f64,
    /// Young's modulus E (Pa).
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
}

fn one() -> f64 {
    1.0
}

impl Perzyna {
    /// The current yield stress f0 = yield_stress + H kappa (eq. 6), which may be <= 0
    /// once softening has consumed it.
    pub fn current_yield(&self, kappa: f64) -> f64 {
        self.yield_stress + self.hardening_modulus * kappa
    }

    /// The viscoplastic strain rate of eq. 3 for a stress `sigma` (the effective
    /// stress of a damaged point) and a current yield stress `f0 > 0`.
    pub fn flow_rate(&self, sigma: f64, f0: f64) -> f64 {
        let f = sigma.abs();
        if f <= f0 {
            return 0.0;
        }
        let ratio = (f - f0) / f0;
        // pow(x, 1) is x exactly: the common N = 1 skips the power.
        let phi = if self.exponent == 1.0 {
            ratio
        } else {
            ratio.powf(self.exponent)
        };
        self.fluidity * phi * sigma.signum()
    }

    /// Rates of the undamaged point: S_sigma = -E eps_vp_dot, kappa_dot = |eps_vp_dot|.
    pub fn rates(&self, sigma: f64, kappa: f64) -> Rates {
        let f0 = self.current_yield(kappa);
        if f0 <= 0.0 {
            return Rates::default();
        }
        let eps_vp = self.flow_rate(sigma, f0);
        if eps_vp == 0.0 {
            // No flow: all rates zero (and S_sigma +0, not -E 0 = -0).
            return Rates::default();
        }
        Rates {
            sigma: -self.young_modulus * eps_vp,
            kappa: eps_vp.abs(),
            eps_vp,
            damage: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bar() -> Perzyna {
        Perzyna {
            density: 2400.0,
            young_modulus: 36e9,
            yield_stress: 10e6,
            hardening_modulus: -3.6e9,
            fluidity: 5.0,
            exponent: 1.0,
        }
    }

    #[test]
    fn no_flow_at_or_below_the_yield_stress() {
        let m = bar();
        assert_eq!(m.rates(10e6, 0.0), Rates::default());
        assert_eq!(m.rates(-9e6, 0.0), Rates::default());
    }

    #[test]
    fn flow_follows_the_sign_of_the_stress_with_the_linear_overstress() {
        let m = bar();
        let r = m.rates(-15e6, 0.0);
        assert!((r.eps_vp + 5.0 * 0.5).abs() < 1e-15);
        assert!((r.kappa - 2.5).abs() < 1e-15);
        assert!((r.sigma - 36e9 * 2.5).abs() < 1e-3);
    }

    #[test]
    fn softening_lowers_the_yield_stress_and_stops_at_zero_strength() {
        let m = bar();
        assert!((m.current_yield(1e-3) - 6.4e6).abs() < 1e-6);
        // f0 = 0 at kappa = 10e6 / 3.6e9: no flow rule is defined; no NaN either.
        let r = m.rates(1e6, 3e-3);
        assert_eq!(r, Rates::default());
    }
}
