//! Constitutive models of one material point (paper, section 2.2), in any
//! number of dimensions.
//!
//! A model is a pure function of the point's state ([`Point`]: the stress
//! tensor σ, the accumulated viscoplastic strain κ and the damage D): it knows
//! no particle index and owns no arrays. It returns the point's [`Rates`]: the
//! source S of the stress equation, κ̇, the viscoplastic strain rate and Ḋ.
//! What the schemes need besides, the elastic stiffness C, comes from the
//! model's [`Elastic`] part. The serde-tagged [`Material`] enum selects the
//! model at run time by the scenario key `material.model`, and a `match`
//! dispatches it; each model implements [`Model`], so that a step can be
//! compiled for one model, with no dispatch per point.

mod damage;
mod elastic;
mod exp_m1;
mod failure;
mod implicit;
mod perzyna;
pub mod point;
mod source;
mod zones;

pub use damage::{ViscoplasticDamage, DEFAULT_CRITICAL_DAMAGE};
pub use elastic::Elastic;
pub(crate) use failure::fails_at_rate;
pub use failure::fails_within;
pub use perzyna::Perzyna;
pub use source::SourceIntegration;
pub use zones::{Models, ZoneSpec, ZoneValues, Zones};

use crate::dimension::{Components, Dim, Dimension, Tensor};
use serde::{Deserialize, Serialize};

/// The state of one material point: what its rates depend on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// The stress tensor σ (Pa, tension positive).
    pub stress: Tensor<D>,
    /// The accumulated viscoplastic strain κ.
    pub kappa: f64,
    /// The damage D in [0, 1] (0 for a failed point, which has no rates).
    pub damage: f64,
}

/// The rates of one material point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// S, the source of the stress equation (Pa/s): -(1 - D) C : ε̇_vp - Ḋ σ/(1 - D).
    pub source: Tensor<D>,
    /// κ̇ = sqrt(2/3 ε̇_vp : ε̇_vp) (1/s).
    pub kappa: f64,
    /// ε̇_vp, the viscoplastic strain rate (1/s), in the stress layout.
    pub plastic: Tensor<D>,
    /// Ḋ (1/s).
    pub damage: f64,
}

impl<const D: usize> Default for Rates<D>
where
    Dim<D>: Dimension<D>,
{
    /// No rates: every one +0.
    fn default() -> Self {
        Self {
            source: Tensor::<D>::default(),
            kappa: 0.0,
            plastic: Tensor::<D>::default(),
            damage: 0.0,
        }
    }
}

impl<const D: usize> Rates<D>
where
    Dim<D>: Dimension<D>,
{
    /// The rate of energy dissipated per unit volume by a point of stress
    /// `stress` and damage `damage` < 1 with these rates:
    /// σ : ε̇_vp + Ḋ σ : C⁻¹ : σ / (2 (1 - D)²), with C of Young's modulus `e`
    /// and Poisson's ratio `nu` (docs/theory.md, the energy account).
    #[inline(always)]
    pub fn dissipation(&self, stress: &Tensor<D>, damage: f64, (e, nu): (f64, f64)) -> f64 {
        let intact = 1.0 - damage;
        Dim::<D>::contract(stress, &self.plastic)
            + Dim::<D>::complementary(stress, nu) * self.damage / (2.0 * e * intact * intact)
    }
}

/// One material point's constitutive model, as the schemes call it.
pub trait Model: Sync {
    /// The elastic part: density, Young's modulus and Poisson's ratio.
    fn elastic(&self) -> &Elastic;

    /// The rates of a point (zero for a failed point, whose damage is 0).
    fn rates<const D: usize>(&self, point: &Point<D>) -> Rates<D>
    where
        Dim<D>: Dimension<D>;

    /// The damage D(κ) (eq. 9); zero for the models without damage.
    fn damage(&self, _kappa: f64) -> f64 {
        0.0
    }

    /// Whether [`Model::damage_short`] gives the bits of [`Model::damage`] at
    /// every κ up to `kappa_max` (the largest of a set of points), where the
    /// damage law's exponent is small. Never for the models without damage,
    /// whose damage is a constant anyway.
    fn damage_is_short(&self, _kappa_max: f64) -> bool {
        false
    }

    /// [`Model::damage`] at a κ for which [`Model::damage_is_short`] holds,
    /// in fewer operations.
    fn damage_short(&self, kappa: f64) -> f64 {
        self.damage(kappa)
    }

    /// Whether a point of this state has failed: damage at or above the
    /// critical damage, or a yield stress softened to zero.
    fn has_failed(&self, kappa: f64, damage: f64) -> bool;

    /// Where damage grows and where a point has failed: the damage threshold
    /// κ0 (below it Ḋ = 0) and the critical damage; `None` without damage.
    fn damage_limits(&self) -> Option<(f64, f64)> {
        None
    }

    /// Whether the point's source relaxes faster than `1 / horizon` at
    /// accumulated strain κ (eq. I2 of `docs/theory.md`): where the scheme
    /// integrates it point-implicitly. Never for the elastic model.
    fn stiff<const D: usize>(&self, _kappa: f64, _horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        false
    }

    /// Whether [`Model::stiff`] may hold at some accumulated strain between
    /// `kappa.0` and `kappa.1` (the least and the largest of a set of points):
    /// true wherever it holds at one of them, rounding included, so that a
    /// pass that finds this false needs no test of its points. A model that
    /// has stiff points gives its own; never for the elastic model.
    fn may_be_stiff<const D: usize>(&self, _kappa: (f64, f64), _horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        false
    }

    /// Backward Euler of the point's equations over a time h from its elastic
    /// predictor (stress σ^n + h (1 - D^n) C : sym(∇v), with κ^n and D^n): the
    /// point after h (eq. I1). The elastic model keeps the predictor.
    fn relax<const D: usize>(&self, predictor: &Point<D>, _h: f64) -> Point<D>
    where
        Dim<D>: Dimension<D>,
    {
        *predictor
    }

    /// Whether the point is certainly at rest: inside its yield surface with a
    /// positive yield stress, undamaged and below the damage threshold, so that
    /// [`Model::rates`] returns `Rates::default()` to the bit, D(κ) = 0 and the
    /// point has not failed. A scheme may skip the model there. `false` is
    /// always correct (the default).
    fn at_rest<const D: usize>(&self, _point: &Point<D>) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        false
    }
}

/// A viscoplastic model, whose flow function Φ = ((q - f0) / f0)^N (eq. 4)
/// a step can be compiled for with N = 1 known, so that no power is taken.
pub trait Flow: Model {
    /// The exponent N.
    fn exponent(&self) -> f64;

    /// [`Model::rates`], with N = 1 known where `LINEAR` (then the exponent
    /// must be 1).
    fn rates_with<const D: usize, const LINEAR: bool>(&self, point: &Point<D>) -> Rates<D>
    where
        Dim<D>: Dimension<D>;
}

/// A viscoplastic model whose exponent is N = 1 ([`Linear::of`]), with the
/// rates of [`Flow::rates_with`] for a known linear flow: the same bits.
#[derive(Debug, Clone, Copy)]
pub struct Linear<M>(M);

impl<M: Flow> Linear<M> {
    /// The model with its linear flow known, if its exponent is 1.
    pub fn of(model: M) -> Option<Self> {
        (model.exponent() == 1.0).then_some(Linear(model))
    }
}

impl<M: Flow> Model for Linear<M> {
    fn elastic(&self) -> &Elastic {
        self.0.elastic()
    }

    #[inline(always)]
    fn rates<const D: usize>(&self, point: &Point<D>) -> Rates<D>
    where
        Dim<D>: Dimension<D>,
    {
        self.0.rates_with::<D, true>(point)
    }

    #[inline(always)]
    fn damage(&self, kappa: f64) -> f64 {
        self.0.damage(kappa)
    }

    #[inline(always)]
    fn damage_is_short(&self, kappa_max: f64) -> bool {
        self.0.damage_is_short(kappa_max)
    }

    #[inline(always)]
    fn damage_short(&self, kappa: f64) -> f64 {
        self.0.damage_short(kappa)
    }

    #[inline(always)]
    fn has_failed(&self, kappa: f64, damage: f64) -> bool {
        self.0.has_failed(kappa, damage)
    }

    #[inline(always)]
    fn damage_limits(&self) -> Option<(f64, f64)> {
        self.0.damage_limits()
    }

    #[inline(always)]
    fn stiff<const D: usize>(&self, kappa: f64, horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        self.0.stiff::<D>(kappa, horizon)
    }

    #[inline(always)]
    fn may_be_stiff<const D: usize>(&self, kappa: (f64, f64), horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        self.0.may_be_stiff::<D>(kappa, horizon)
    }

    #[inline(always)]
    fn relax<const D: usize>(&self, predictor: &Point<D>, h: f64) -> Point<D>
    where
        Dim<D>: Dimension<D>,
    {
        self.0.relax(predictor, h)
    }

    #[inline(always)]
    fn at_rest<const D: usize>(&self, point: &Point<D>) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        self.0.at_rest(point)
    }
}

/// The material of the body, selected by `model`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum Material {
    /// Linear elasticity: σ̇ = C : ε̇ (eq. 7 without its source).
    Elastic(Elastic),
    /// Perzyna viscoplasticity, von Mises, linear hardening or softening (eq. 2-6).
    Viscoplastic(Perzyna),
    /// Viscoplasticity with exponential isotropic damage (eq. 8-13).
    ViscoplasticDamage(ViscoplasticDamage),
}

/// Calls `$body` with `$m` bound to the model of a [`Material`].
macro_rules! with_model {
    ($material:expr, $m:ident => $body:expr) => {
        match $material {
            Material::Elastic($m) => $body,
            Material::Viscoplastic($m) => $body,
            Material::ViscoplasticDamage($m) => $body,
        }
    };
}

/// The material dispatches each call to its model by a `match`.
impl Model for Material {
    fn elastic(&self) -> &Elastic {
        with_model!(self, m => m.elastic())
    }

    #[inline(always)]
    fn rates<const D: usize>(&self, point: &Point<D>) -> Rates<D>
    where
        Dim<D>: Dimension<D>,
    {
        with_model!(self, m => m.rates(point))
    }

    #[inline(always)]
    fn damage(&self, kappa: f64) -> f64 {
        with_model!(self, m => m.damage(kappa))
    }

    #[inline(always)]
    fn damage_is_short(&self, kappa_max: f64) -> bool {
        with_model!(self, m => m.damage_is_short(kappa_max))
    }

    #[inline(always)]
    fn damage_short(&self, kappa: f64) -> f64 {
        with_model!(self, m => m.damage_short(kappa))
    }

    #[inline(always)]
    fn has_failed(&self, kappa: f64, damage: f64) -> bool {
        with_model!(self, m => m.has_failed(kappa, damage))
    }

    fn damage_limits(&self) -> Option<(f64, f64)> {
        with_model!(self, m => m.damage_limits())
    }

    #[inline(always)]
    fn stiff<const D: usize>(&self, kappa: f64, horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        with_model!(self, m => m.stiff::<D>(kappa, horizon))
    }

    #[inline(always)]
    fn may_be_stiff<const D: usize>(&self, kappa: (f64, f64), horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        with_model!(self, m => m.may_be_stiff::<D>(kappa, horizon))
    }

    #[inline(always)]
    fn relax<const D: usize>(&self, predictor: &Point<D>, h: f64) -> Point<D>
    where
        Dim<D>: Dimension<D>,
    {
        with_model!(self, m => m.relax(predictor, h))
    }

    #[inline(always)]
    fn at_rest<const D: usize>(&self, point: &Point<D>) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        with_model!(self, m => m.at_rest(point))
    }
}

impl Material {
    /// Density ρ (kg/m^3).
    pub fn density(&self) -> f64 {
        self.elastic().density
    }

    /// Young's modulus E of the undamaged material (Pa).
    pub fn young_modulus(&self) -> f64 {
        self.elastic().young_modulus
    }

    /// The elastic wave speed of a bar, c = sqrt(E / ρ), of the undamaged
    /// material (m/s).
    pub fn wave_speed(&self) -> f64 {
        (self.young_modulus() / self.density()).sqrt()
    }

    /// The acoustic impedance of a bar, Z = ρ c = sqrt(ρ E) (Pa s/m).
    pub fn impedance(&self) -> f64 {
        (self.young_modulus() * self.density()).sqrt()
    }

    /// Whether the model is inelastic (it has a source).
    pub fn is_inelastic(&self) -> bool {
        !matches!(self, Material::Elastic(_))
    }

    /// The material of a softening model at its residual yield stress
    /// (yield stress f_res, no further softening), where it has one: the
    /// softest state a point of it reaches, whose source relaxes fastest.
    pub fn at_residual(&self) -> Option<Material> {
        let mut softened = self.clone();
        let viscoplastic = match &mut softened {
            Material::Elastic(_) => return None,
            Material::Viscoplastic(m) => m,
            Material::ViscoplasticDamage(m) => &mut m.viscoplastic,
        };
        let residual = viscoplastic.residual_yield_stress;
        if !(residual > 0.0 && viscoplastic.hardening_modulus < 0.0) {
            return None;
        }
        viscoplastic.yield_stress = residual;
        viscoplastic.hardening_modulus = 0.0;
        Some(softened)
    }

    /// The fastest relaxation rate of the source, max |dS_c/dσ_c| (1/s), over
    /// undamaged states of D dimensions with von Mises stress up to
    /// `sigma_max`, sampled along a shear (the component
    /// [`Dimension::SHEAR`] alone: the uniaxial stress of a bar, about
    /// γ E/f0 there; a pure shear σxy in plane strain, about γ 3μ/f0): the
    /// stiffness that limits an explicit source. Its inverse is the shortest
    /// relaxation time.
    pub fn relaxation_rate<const D: usize>(&self, sigma_max: f64) -> f64
    where
        Dim<D>: Dimension<D>,
    {
        let f0 = match self {
            Material::Elastic(_) => return 0.0,
            Material::Viscoplastic(m) => m.yield_stress,
            Material::ViscoplasticDamage(m) => m.viscoplastic.yield_stress,
        };
        let kappa = match self {
            Material::ViscoplasticDamage(m) => m.damage_threshold,
            _ => 0.0,
        };
        // The shear component's values from the yield surface to sigma_max
        // (in a bar the stress itself: the ratio is 1).
        let ratio = Dim::<D>::SHEAR_TO_MISES;
        let (f0, top) = (f0 / ratio, sigma_max.max(1.01 * f0) / ratio);
        let samples = 200;
        let mut rate: f64 = 0.0;
        for k in 0..=samples {
            let sigma = f0 + (top - f0) * k as f64 / samples as f64;
            // Just above the yield surface for k = 0.
            let sigma = sigma.max(f0 * (1.0 + 1e-6));
            let delta = 1e-6 * sigma;
            let s = |x: f64| {
                let point = Point::<D> {
                    stress: Tensor::<D>::from_fn(|c| if c == Dim::<D>::SHEAR { x } else { 0.0 }),
                    kappa,
                    damage: 0.0,
                };
                self.rates(&point).source[Dim::<D>::SHEAR]
            };
            rate = rate.max(((s(sigma + delta) - s(sigma - delta)) / (2.0 * delta)).abs());
        }
        rate
    }
}
