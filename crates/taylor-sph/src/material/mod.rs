//! Constitutive models of one material point (paper, section 2.2).
//!
//! A model is a pure function of the point's state (stress sigma, accumulated
//! viscoplastic strain kappa, damage D): it knows no particle index and owns no
//! arrays. The serde-tagged [`Material`] enum selects it at run time by the
//! scenario key `material.model`, and a `match` dispatches it in the hot loop.

mod damage;
mod elastic;
mod perzyna;
pub mod point;

pub use damage::{ViscoplasticDamage, DEFAULT_CRITICAL_DAMAGE};
pub use elastic::Elastic;
pub use perzyna::Perzyna;

use serde::{Deserialize, Serialize};

/// The rates of one material point: the source of eq. 14 and the internal variables.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Rates {
    /// S_sigma, the source of the stress equation (Pa/s).
    pub sigma: f64,
    /// kappa_dot = |eps_vp_dot| (1/s).
    pub kappa: f64,
    /// eps_vp_dot, the viscoplastic strain rate (1/s).
    pub eps_vp: f64,
    /// D_dot (1/s).
    pub damage: f64,
}

/// One material point's constitutive model, as the schemes call it. Each model
/// implements it, so that a step can be compiled for one model, with no
/// dispatch per point; [`Material`] dispatches it by a `match`.
pub trait Model: Sync {
    /// The rates of a point with stress `sigma`, accumulated viscoplastic strain
    /// `kappa` and damage `damage` (zero for a failed point).
    fn rates(&self, sigma: f64, kappa: f64, damage: f64) -> Rates;

    /// The damage D(kappa) (eq. 9); zero for the models without damage.
    fn damage(&self, _kappa: f64) -> f64 {
        0.0
    }

    /// Whether a point of this state has failed: damage at or above
    /// `critical_damage`, or a yield stress softened to zero.
    fn has_failed(&self, kappa: f64, damage: f64) -> bool;

    /// Whether a point of this state fails within the next step of length dt: it
    /// has failed already ([`Model::has_failed`]), or its damage rate would
    /// carry it past `critical_damage` within dt. Near complete damage the damage
    /// rate grows like the effective overstress sigma / (1 - D); an explicit step
    /// cannot follow it there, and the point is at the end of its softening branch
    /// within the step anyway: it fails now rather than overshoot.
    fn fails_within(&self, _sigma: f64, kappa: f64, damage: f64, _dt: f64) -> bool {
        self.has_failed(kappa, damage)
    }

    /// Whether a point of this state is certainly at rest, so that a scheme may
    /// skip the model: D(kappa) = 0 and `damage` = 0, the point has not failed and
    /// does not fail within a step, and [`Model::rates`] returns
    /// `Rates::default()`, to the bit. `false` is always correct (the default).
    fn at_rest(&self, _sigma: f64, _kappa: f64, _damage: f64) -> bool {
        false
    }
}

impl Model for Elastic {
    #[inline]
    fn rates(&self, _sigma: f64, _kappa: f64, _damage: f64) -> Rates {
        Rates::default()
    }

    #[inline]
    fn has_failed(&self, _kappa: f64, _damage: f64) -> bool {
        false
    }
}

impl Model for Perzyna {
    /// A positive yield stress not exceeded: `rates` then returns zero rates.
    #[inline]
    fn at_rest(&self, sigma: f64, kappa: f64, _damage: f64) -> bool {
        let f0 = self.current_yield(kappa);
        // `&`, not `&&`: no branches, so that a loop over points vectorises.
        (f0 > 0.0) & (sigma.abs() <= f0)
    }

    #[inline]
    fn rates(&self, sigma: f64, kappa: f64, _damage: f64) -> Rates {
        Perzyna::rates(self, sigma, kappa)
    }

    #[inline]
    fn has_failed(&self, kappa: f64, _damage: f64) -> bool {
        self.current_yield(kappa) <= 0.0
    }
}

impl Model for ViscoplasticDamage {
    /// Undamaged, below the damage threshold, with a positive yield stress not
    /// exceeded: `rates` then takes its early return, `damage` is 0 and
    /// `fails_within` is false.
    #[inline]
    fn at_rest(&self, sigma: f64, kappa: f64, damage: f64) -> bool {
        let f0 = self.base().current_yield(kappa);
        // `&`, not `&&`: no branches, so that a loop over points vectorises.
        (damage == 0.0) & (kappa < self.damage_threshold) & (f0 > 0.0) & (sigma.abs() <= f0)
    }

    #[inline]
    fn rates(&self, sigma: f64, kappa: f64, damage: f64) -> Rates {
        ViscoplasticDamage::rates(self, sigma, kappa, damage)
    }

    #[inline]
    fn damage(&self, kappa: f64) -> f64 {
        ViscoplasticDamage::damage(self, kappa)
    }

    #[inline]
    fn has_failed(&self, kappa: f64, damage: f64) -> bool {
        damage >= self.critical_damage || self.base().current_yield(kappa) <= 0.0
    }

    #[inline]
    fn fails_within(&self, sigma: f64, kappa: f64, damage: f64, dt: f64) -> bool {
        // Below the damage threshold the damage rate vanishes.
        self.has_failed(kappa, damage)
            || (kappa >= self.damage_threshold
                && damage + dt * ViscoplasticDamage::rates(self, sigma, kappa, damage).damage
                    >= self.critical_damage)
    }
}

/// The material of the bar, selected by `model`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum Material {
    /// Linear elasticity: sigma_t = E v_x (eq. 7 without its source).
    Elastic(Elastic),
    /// Perzyna viscoplasticity, von Mises, linear hardening or softening (eq. 2-6).
    Viscoplastic(Perzyna),
    /// Viscoplasticity with exponential isotropic damage (eq. 8-13).
    ViscoplasticDamage(ViscoplasticDamage),
}

impl Material {
    /// Density rho (kg/m^3).
    pub fn density(&self) -> f64 {
        match self {
            Material::Elastic(m) => m.density,
            Material::Viscoplastic(m) => m.density,
            Material::ViscoplasticDamage(m) => m.density,
        }
    }

    /// Young's modulus E of the undamaged material (Pa).
    pub fn young_modulus(&self) -> f64 {
        match self {
            Material::Elastic(m) => m.young_modulus,
            Material::Viscoplastic(m) => m.young_modulus,
            Material::ViscoplasticDamage(m) => m.young_modulus,
        }
    }

    /// Elastic wave speed c = sqrt(E / rho) of the undamaged material (m/s).
    pub fn wave_speed(&self) -> f64 {
        (self.young_modulus() / self.density()).sqrt()
    }

    /// Acoustic impedance Z = rho c = sqrt(rho E) (Pa s/m).
    pub fn impedance(&self) -> f64 {
        (self.young_modulus() * self.density()).sqrt()
    }

    /// The rates of a point with stress `sigma`, accumulated viscoplastic strain
    /// `kappa` and damage `damage` (zero for a failed point).
    #[inline]
    pub fn rates(&self, sigma: f64, kappa: f64, damage: f64) -> Rates {
        match self {
            Material::Elastic(m) => m.rates(sigma, kappa, damage),
            Material::Viscoplastic(m) => Model::rates(m, sigma, kappa, damage),
            Material::ViscoplasticDamage(m) => Model::rates(m, sigma, kappa, damage),
        }
    }

    /// The damage D(kappa) (eq. 9); zero for the models without damage.
    #[inline]
    pub fn damage(&self, kappa: f64) -> f64 {
        match self {
            Material::Elastic(m) => m.damage(kappa),
            Material::Viscoplastic(m) => Model::damage(m, kappa),
            Material::ViscoplasticDamage(m) => Model::damage(m, kappa),
        }
    }

    /// Whether a point of this state has failed ([`Model::has_failed`]).
    #[inline]
    pub fn has_failed(&self, kappa: f64, damage: f64) -> bool {
        match self {
            Material::Elastic(m) => m.has_failed(kappa, damage),
            Material::Viscoplastic(m) => m.has_failed(kappa, damage),
            Material::ViscoplasticDamage(m) => m.has_failed(kappa, damage),
        }
    }

    /// Whether a point of this state fails within the next step of length dt
    /// ([`Model::fails_within`]).
    #[inline]
    pub fn fails_within(&self, sigma: f64, kappa: f64, damage: f64, dt: f64) -> bool {
        match self {
            Material::Elastic(m) => m.fails_within(sigma, kappa, damage, dt),
            Material::Viscoplastic(m) => m.fails_within(sigma, kappa, damage, dt),
            Material::ViscoplasticDamage(m) => m.fails_within(sigma, kappa, damage, dt),
        }
    }

    /// The fastest relaxation rate of the source, max |dS_sigma/dsigma| (1/s), over
    /// undamaged states with |sigma| up to `sigma_max` (the stiffness that limits
    /// an explicit source). Its inverse is the shortest relaxation time.
    pub fn relaxation_rate(&self, sigma_max: f64) -> f64 {
        let f0 = match self {
            Material::Elastic(_) => return 0.0,
            Material::Viscoplastic(m) => m.yield_stress,
            Material::ViscoplasticDamage(m) => m.yield_stress,
        };
        let top = sigma_max.max(1.01 * f0);
        let samples = 200;
        let mut rate: f64 = 0.0;
        for k in 0..=samples {
            let sigma = f0 + (top - f0) * k as f64 / samples as f64;
            // Just above the yield surface for k = 0.
            let sigma = sigma.max(f0 * (1.0 + 1e-6));
            let kappa = match self {
                Material::ViscoplasticDamage(m) => m.damage_threshold,
                _ => 0.0,
            };
            let delta = 1e-6 * sigma;
            let s = |x: f64| self.rates(x, kappa, 0.0).sigma;
            rate = rate.max(((s(sigma + delta) - s(sigma - delta)) / (2.0 * delta)).abs());
        }
        rate
    }
}
