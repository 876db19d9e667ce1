//! Zones of material: parts of a body whose model has other values of its
//! inelastic keys (a weak zone, where localisation starts), and the
//! [`Models`] a scheme reads a point's model from.

use super::{Material, Model};
use crate::geometry::Shape;
use serde::{Deserialize, Serialize};

/// The models of a body's points, as a scheme reads them: one model for every
/// point (any [`Model`]), or one per zone ([`Zones`]). Indices are those of
/// the real and the virtual particles.
pub trait Models: Sync {
    /// The model of one point.
    type Model: Model;

    /// The body's own model, whose elastic part every zone shares.
    fn body(&self) -> &Self::Model;

    /// The model of real particle `i`.
    fn real(&self, i: usize) -> &Self::Model;

    /// The model of virtual particle `k`.
    fn virtual_(&self, k: usize) -> &Self::Model;

    /// The model of every point, if they all have the same.
    fn uniform(&self) -> Option<&Self::Model> {
        None
    }
}

/// One model everywhere: every index reads it, at no cost.
impl<M: Model> Models for M {
    type Model = M;

    #[inline(always)]
    fn body(&self) -> &M {
        self
    }

    #[inline(always)]
    fn real(&self, _i: usize) -> &M {
        self
    }

    #[inline(always)]
    fn virtual_(&self, _k: usize) -> &M {
        self
    }

    #[inline(always)]
    fn uniform(&self) -> Option<&M> {
        Some(self)
    }
}

/// The zones of a body: the materials, the body's first, then one per zone
/// (the same model with other inelastic keys), and the zone of each real and
/// each virtual particle (0 outside every zone).
#[derive(Debug, Clone, PartialEq)]
pub struct Zones {
    /// The body's material, then the zones'.
    pub materials: Vec<Material>,
    /// The index in `materials` of each real particle's.
    pub real: Vec<u8>,
    /// The index in `materials` of each virtual particle's.
    pub virtuals: Vec<u8>,
}

/// A point's model is its zone's, dispatched by a `match` per call.
impl Models for Zones {
    type Model = Material;

    #[inline(always)]
    fn body(&self) -> &Material {
        &self.materials[0]
    }

    #[inline(always)]
    fn real(&self, i: usize) -> &Material {
        &self.materials[usize::from(self.real[i])]
    }

    #[inline(always)]
    fn virtual_(&self, k: usize) -> &Material {
        &self.materials[usize::from(self.virtuals[k])]
    }
}

impl Zones {
    /// The material of real particle `i` of a body with `zones`, or `body`
    /// where it has none.
    pub fn real_of<'a>(zones: Option<&'a Zones>, body: &'a Material, i: usize) -> &'a Material {
        zones.map_or(body, |z| z.real(i))
    }
}

/// One `[[zone]]` of a body: a shape of it, and the inelastic keys of the
/// material that take other values there. The elastic keys (density, Young's
/// modulus, Poisson's ratio) are the body's everywhere: they make the balance
/// laws, which the scheme writes once for the body. A later zone overrides an
/// earlier one where they overlap.
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneSpec<const D: usize> {
    /// Where.
    pub shape: Shape<D>,
    /// The keys that take other values.
    pub values: ZoneValues,
}

/// The inelastic keys of a zone's material, each left out where the body's
/// holds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneValues {
    /// f0 (Pa).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yield_stress: Option<f64>,
    /// H (Pa).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hardening_modulus: Option<f64>,
    /// γ (1/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fluidity: Option<f64>,
    /// N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exponent: Option<f64>,
    /// f_res (Pa).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual_yield_stress: Option<f64>,
    /// α of eq. 9.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damage_alpha: Option<f64>,
    /// κ0 of eq. 9.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damage_threshold: Option<f64>,
    /// The damage at which a point has failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub critical_damage: Option<f64>,
}

impl ZoneValues {
    /// The body's `material` with the zone's keys, or the first key the model
    /// of the body has not (with the model's name).
    pub fn material(&self, material: &Material) -> Result<Material, (&'static str, &'static str)> {
        let mut zoned = material.clone();
        let (viscoplastic, damage) = match &mut zoned {
            Material::Elastic(_) => {
                let key = self.keys().next().map_or("yield_stress", |(k, _)| k);
                return Err((key, "elastic"));
            }
            Material::Viscoplastic(m) => (m, None),
            Material::ViscoplasticDamage(m) => (
                &mut m.viscoplastic,
                Some((
                    &mut m.damage_alpha,
                    &mut m.damage_threshold,
                    &mut m.critical_damage,
                )),
            ),
        };
        let set = |to: &mut f64, value: Option<f64>| {
            if let Some(v) = value {
                *to = v;
            }
        };
        set(&mut viscoplastic.yield_stress, self.yield_stress);
        set(&mut viscoplastic.hardening_modulus, self.hardening_modulus);
        set(&mut viscoplastic.fluidity, self.fluidity);
        set(&mut viscoplastic.exponent, self.exponent);
        set(
            &mut viscoplastic.residual_yield_stress,
            self.residual_yield_stress,
        );
        match damage {
            Some((alpha, threshold, critical)) => {
                set(alpha, self.damage_alpha);
                set(threshold, self.damage_threshold);
                set(critical, self.critical_damage);
            }
            None => {
                let damage_keys = ["damage_alpha", "damage_threshold", "critical_damage"];
                if let Some((key, _)) = self.keys().find(|(k, _)| damage_keys.contains(k)) {
                    return Err((key, "viscoplastic"));
                }
            }
        }
        Ok(zoned)
    }

    /// The material keys the zone gives, with their values.
    pub fn keys(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        [
            ("yield_stress", self.yield_stress),
            ("hardening_modulus", self.hardening_modulus),
            ("fluidity", self.fluidity),
            ("exponent", self.exponent),
            ("residual_yield_stress", self.residual_yield_stress),
            ("damage_alpha", self.damage_alpha),
            ("damage_threshold", self.damage_threshold),
            ("critical_damage", self.critical_damage),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
    }
}
