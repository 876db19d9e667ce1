//! The point-implicit source: backward Euler on a point's viscoplastic
//! equations over one stage of a step, for the points whose relaxation time
//! is shorter than the step (`docs/theory.md`, stiff sources).
//!
//! Over a stage of length h a point's stress follows
//! σ̇ = (1 - D) C : (ε̇ - ε̇_vp) - Ḋ σ~ with ε̇_vp = γ <Φ(σ~, κ)> ∂q/∂σ (eq. 2-13).
//! Backward Euler in the effective stress σ~ = σ / (1 - D), with the strain
//! rate of the stage, is the return mapping of an elastic predictor σ~*:
//!
//! ```text
//! σ~ = σ~* - Δκ C : n,   κ = κ^n + Δκ,   Δκ = h γ <Φ(σ~, κ)>,   D = max(D(κ), D^n),
//! ```
//!
//! with n = ∂q/∂σ, which J2 flow leaves unchanged along the return, so that
//! q~ = q~* - G Δκ (G = n : C : n, [`Dimension::flow_modulus`]) and one scalar
//! equation in Δκ remains (eq. I1 of `docs/theory.md`). It holds for any
//! h γ: the rate-independent return of J2 plasticity is its limit γ → ∞.

use super::damage::effective_stress;
use super::{Perzyna, Point, ViscoplasticDamage};
use crate::dimension::{Components, Dim, Dimension, Tensor};

/// Halvings of the bracket that bound the bisection of a nonlinear flow
/// (N ≠ 1): more than the 52 bits of a mantissa.
const HALVINGS: usize = 200;

impl Perzyna {
    /// Whether the source of a point of accumulated strain κ relaxes faster
    /// than `1 / horizon`: its linearised relaxation rate γ N G / f0 (eq. I2)
    /// times `horizon` exceeds 1. Never for `horizon` = 0; always, while the
    /// point has strength, for an infinite `horizon`.
    #[inline(always)]
    pub fn stiff_at<const D: usize>(&self, kappa: f64, horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        let g = Dim::<D>::flow_modulus(&self.elastic.stiffness::<D>());
        self.current_yield(kappa) < horizon * (self.fluidity * self.exponent * g)
    }

    /// [`Perzyna::stiff_at`] at some κ between `lo` and `hi`: f0 is monotone
    /// in κ, in floating point too (each operation of it is), and the bound
    /// does not depend on κ, so the least f0 is at one end: exact.
    #[inline(always)]
    pub fn may_be_stiff_within<const D: usize>(&self, (lo, hi): (f64, f64), horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        self.stiff_at::<D>(lo, horizon) | self.stiff_at::<D>(hi, horizon)
    }

    /// Backward Euler over a time h from the elastic predictor `stress` at
    /// accumulated strain κ^n: the stress and κ after h (eq. I1). A point that
    /// does not flow keeps its predictor; one whose yield stress softens to
    /// zero within h has failed: no stress, and κ where f0 = 0.
    #[inline]
    pub fn backward_euler<const D: usize>(
        &self,
        stress: &Tensor<D>,
        kappa: f64,
        h: f64,
    ) -> (Tensor<D>, f64)
    where
        Dim<D>: Dimension<D>,
    {
        let f0 = self.current_yield(kappa);
        let q = Dim::<D>::von_mises(stress);
        if !((f0 > 0.0) & (q > f0)) {
            return (*stress, kappa);
        }
        let stiffness = self.elastic.stiffness::<D>();
        let g = Dim::<D>::flow_modulus(&stiffness);
        let c = h * self.fluidity;
        let increment = if self.exponent == 1.0 {
            self.linear_increment(q, kappa, c, g)
        } else {
            self.bisected_increment(q, kappa, c, g)
        };
        let Some(dk) = increment else {
            // f0 = yield_stress + H κ reaches 0 at κ = -yield_stress / H; a
            // little past it, so that the point has failed whatever the rounding.
            let failed = -self.yield_stress / self.hardening_modulus * (1.0 + 1e-12);
            return (Tensor::<D>::default(), failed.max(kappa));
        };
        let n = Dim::<D>::flow_direction(stress, q);
        let cn = Dim::<D>::apply(&stiffness, &n);
        (Tensor::<D>::from_fn(|c| stress[c] - dk * cn[c]), kappa + dk)
    }

    /// Δκ of eq. I1 for N = 1, with c = h γ, from a von Mises stress q above
    /// f0(κ). With a = yield_stress + H κ and f0 = a + H Δκ, the equation
    /// f0 Δκ = c (q - G Δκ - f0) is the quadratic
    ///
    /// ```text
    /// H Δκ² + b Δκ - c (q - a) = 0,   b = a + c (G + H),
    /// ```
    ///
    /// whose root that vanishes with c is 2 c (q - a) / (b + sqrt(b² + 4 H c
    /// (q - a))). At the residual yield stress (or with H = 0) f0 is constant
    /// and Δκ = c (q - f0) / (f0 + c G). `None` where softening takes f0 to
    /// zero first (no root: the point fails within h).
    fn linear_increment(&self, q: f64, kappa: f64, c: f64, g: f64) -> Option<f64> {
        let (hm, residual) = (self.hardening_modulus, self.residual_yield_stress);
        let a = self.yield_stress + hm * kappa;
        if (a > residual) & (hm != 0.0) {
            let b = a + c * (g + hm);
            let r = c * (q - a);
            let discriminant = b * b + 4.0 * hm * r;
            if (discriminant >= 0.0) & (b > 0.0) {
                let dk = 2.0 * r / (b + discriminant.sqrt());
                if a + hm * dk >= residual {
                    return Some(dk);
                }
            }
            if residual == 0.0 {
                return None;
            }
            // The root lies where f0 has softened to f_res.
            return Some(c * (q - residual) / (residual + c * g));
        }
        let f0 = a.max(residual);
        Some(c * (q - f0) / (f0 + c * g))
    }

    /// Δκ of eq. I1 for any N, with c = h γ, by bisection of
    /// r(Δκ) = Δκ - c <Φ(q - G Δκ, f0(κ + Δκ))>: r(0) < 0, and r > 0 where the
    /// return reaches the yield surface (at the latest where q - G Δκ = 0).
    /// `None` where softening takes f0 to zero before r changes sign.
    fn bisected_increment(&self, q: f64, kappa: f64, c: f64, g: f64) -> Option<f64> {
        let residual = |dk: f64| {
            let f0 = self.current_yield(kappa + dk);
            let ratio = (q - g * dk - f0) / f0;
            let phi = if ratio > 0.0 {
                ratio.powf(self.exponent)
            } else {
                0.0
            };
            dk - c * phi
        };
        let mut hi = q / g;
        // Where f0 = yield_stress + H κ would reach zero within the bracket.
        let hm = self.hardening_modulus;
        if (self.residual_yield_stress == 0.0) & (hm < 0.0) {
            let zero = -(self.yield_stress + hm * kappa) / hm;
            if zero < hi {
                hi = zero * (1.0 - 1e-12);
                let r = residual(hi);
                if r < 0.0 || r.is_nan() {
                    return None;
                }
            }
        }
        let mut lo = 0.0;
        for _ in 0..HALVINGS {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if residual(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

impl ViscoplasticDamage {
    /// [`Perzyna::stiff_at`] with the damage's share of the relaxation rate,
    /// α γ N past the damage threshold (dS/dσ of -α κ̇ σ at the yield surface,
    /// eq. I2).
    #[inline(always)]
    pub fn stiff_at<const D: usize>(&self, kappa: f64, horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        let v = &self.viscoplastic;
        let g = Dim::<D>::flow_modulus(&v.elastic.stiffness::<D>());
        let f0 = v.current_yield(kappa);
        let alpha = if kappa >= self.damage_threshold {
            self.damage_alpha
        } else {
            0.0
        };
        f0 < horizon * (v.fluidity * v.exponent * (g + alpha * f0))
    }

    /// Whether [`ViscoplasticDamage::stiff_at`] may hold at some κ between
    /// `lo` and `hi`: the least f0 of the range against the bound of
    /// `stiff_at` with the largest f0 and the largest α, both at an end (f0 is
    /// monotone in κ, α grows with it). Each operation of the bound is
    /// monotone in f0 and α (γ, N, G, α and the horizon are not negative), so
    /// its value at a point is at most this one, rounding included: never
    /// false where a point of the range is stiff.
    #[inline(always)]
    pub fn may_be_stiff_within<const D: usize>(&self, (lo, hi): (f64, f64), horizon: f64) -> bool
    where
        Dim<D>: Dimension<D>,
    {
        let v = &self.viscoplastic;
        let g = Dim::<D>::flow_modulus(&v.elastic.stiffness::<D>());
        let (a, b) = (v.current_yield(lo), v.current_yield(hi));
        let alpha = if hi >= self.damage_threshold {
            self.damage_alpha
        } else {
            0.0
        };
        a.min(b) < horizon * (v.fluidity * v.exponent * (g + alpha * a.max(b)))
    }

    /// Backward Euler over h from the elastic predictor `predictor` (its
    /// stress σ^n + h (1 - D^n) C : sym(∇v), κ^n and D^n): the return of the
    /// effective predictor σ* / (1 - D^n) by [`Perzyna::backward_euler`], then
    /// D = max(D(κ), D^n) and σ = (1 - D) σ~ (eq. I1). A failed point (D^n = 1)
    /// keeps its predictor.
    #[inline]
    pub fn backward_euler<const D: usize>(&self, predictor: &Point<D>, h: f64) -> Point<D>
    where
        Dim<D>: Dimension<D>,
    {
        let Point {
            stress,
            kappa,
            damage,
        } = *predictor;
        let intact = 1.0 - damage;
        if intact <= 0.0 {
            return *predictor;
        }
        let effective = effective_stress(&stress, damage);
        let (effective, kappa) = self.viscoplastic.backward_euler(&effective, kappa, h);
        let damage = self.damage(kappa).max(damage).min(1.0);
        let intact = 1.0 - damage;
        Point {
            stress: Tensor::<D>::from_fn(|c| intact * effective[c]),
            kappa,
            damage,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Elastic, Model};

    fn plane(hardening_modulus: f64, residual: f64, exponent: f64) -> Perzyna {
        Perzyna {
            elastic: Elastic {
                density: 2400.0,
                young_modulus: 36e9,
                poisson_ratio: Some(0.2),
            },
            yield_stress: 10e6,
            hardening_modulus,
            fluidity: 50.0,
            exponent,
            residual_yield_stress: residual,
        }
    }

    /// A plane-strain predictor beyond the yield surface: q = 22.6 MPa.
    const PREDICTOR: [f64; 4] = [-30e6, -8e6, 4e6, -9e6];

    /// |σ - (σ* + h S(σ, κ))| and |κ - (κ^n + h κ̇(σ, κ))|, relative: the
    /// backward Euler equations at the returned point.
    fn backward_euler_residuals<M: Model>(
        model: &M,
        predictor: &Point<2>,
        after: &Point<2>,
        h: f64,
    ) -> (f64, f64) {
        let rates = model.rates(after);
        let stress = (0..4)
            .map(|c| (after.stress[c] - predictor.stress[c] - h * rates.source[c]).abs())
            .fold(0.0, f64::max)
            / Dim::<2>::von_mises(&predictor.stress);
        let kappa = (after.kappa - predictor.kappa - h * rates.kappa).abs() / after.kappa;
        (stress, kappa)
    }

    #[test]
    fn the_return_solves_the_backward_euler_equations_of_the_point() {
        // Hardening, softening, softening to the residual yield stress; from
        // barely stiff (h gamma 3 mu / f0 = 0.03) to the rate-independent limit.
        for (hm, residual, kappa) in [(3.6e8, 0.0, 0.0), (-3.6e8, 0.0, 1e-2), (-3.6e9, 2e6, 2e-3)] {
            let m = plane(hm, residual, 1.0);
            for h in [1e-8, 1e-6, 1e-4, 1.0] {
                let start = Point {
                    stress: PREDICTOR,
                    kappa,
                    damage: 0.0,
                };
                let (stress, kappa_after) = m.backward_euler::<2>(&start.stress, kappa, h);
                let after = Point {
                    stress,
                    kappa: kappa_after,
                    damage: 0.0,
                };
                let (ds, dk) = backward_euler_residuals(&m, &start, &after, h);
                // The rounding of q - f0 (1e-16 q) amplified by the stiffness
                // of the stage, h gamma G / f0.
                let stiffness = h * 50.0 * 45e9 / m.current_yield(kappa_after);
                let tolerance = 1e-14 * (1.0 + stiffness);
                assert!(
                    ds < tolerance && dk < tolerance,
                    "H {hm}, h {h}: {ds:e} {dk:e} against {tolerance:e}"
                );
                assert!(kappa_after > kappa);
            }
        }
    }

    #[test]
    fn a_long_stage_returns_to_the_yield_surface() {
        // gamma h -> infinity: the overstress (q - f0) / f0 = dk / (gamma h) -> 0.
        let m = plane(-3.6e8, 2e6, 1.0);
        let (stress, kappa) = m.backward_euler::<2>(&PREDICTOR, 0.0, 1e6);
        let (q, f0) = (Dim::<2>::von_mises(&stress), m.current_yield(kappa));
        assert!((q - f0).abs() < 1e-6 * f0, "{q} {f0}");
        // The pressure is elastic.
        let p = |s: &[f64; 4]| Dim::<2>::pressure(s);
        assert!((p(&stress) - p(&PREDICTOR)).abs() < 1e-8 * p(&PREDICTOR).abs());
    }

    #[test]
    fn the_bisection_finds_the_closed_form_root_of_linear_flow() {
        for (hm, residual, kappa) in [(3.6e8, 0.0, 0.0), (-3.6e8, 0.0, 1e-2), (-3.6e9, 2e6, 2e-3)] {
            let m = plane(hm, residual, 1.0);
            let q = Dim::<2>::von_mises(&PREDICTOR);
            let g = 3.0 * 36e9 / 2.4;
            for c in [1e-6, 1e-3, 1.0] {
                let closed = m.linear_increment(q, kappa, c, g).unwrap();
                let bisected = m.bisected_increment(q, kappa, c, g).unwrap();
                assert!(
                    (closed - bisected).abs() < 1e-13 * closed,
                    "H {hm}, c {c}: {closed} {bisected}"
                );
            }
        }
    }

    #[test]
    fn a_nonlinear_flow_solves_its_backward_euler_equations() {
        let m = plane(-3.6e8, 2e6, 3.0);
        let start = Point {
            stress: PREDICTOR,
            kappa: 1e-3,
            damage: 0.0,
        };
        let (stress, kappa) = m.backward_euler::<2>(&start.stress, start.kappa, 1e-4);
        let after = Point {
            stress,
            kappa,
            damage: 0.0,
        };
        let (ds, dk) = backward_euler_residuals(&m, &start, &after, 1e-4);
        assert!(ds < 1e-12 && dk < 1e-9, "{ds:e} {dk:e}");
    }

    #[test]
    fn softening_to_zero_strength_within_the_stage_fails_the_point() {
        // f0 = 10 MPa - 3.6e9 kappa is 0.28 MPa at kappa = 2.7e-3.
        let m = plane(-3.6e9, 0.0, 1.0);
        let (stress, kappa) = m.backward_euler::<2>(&PREDICTOR, 2.7e-3, 1.0);
        assert_eq!(stress, [0.0; 4]);
        assert!(m.has_failed(kappa, 0.0));
        let n3 = Perzyna { exponent: 3.0, ..m };
        assert!(n3.has_failed(n3.backward_euler::<2>(&PREDICTOR, 2.7e-3, 1.0).1, 0.0));
    }

    #[test]
    fn a_damaged_point_returns_in_its_effective_stress() {
        let m = ViscoplasticDamage {
            viscoplastic: plane(-3.6e8, 2e6, 1.0),
            damage_alpha: 500.0,
            damage_threshold: 1e-4,
            critical_damage: 0.99,
        };
        let d = m.damage(2e-3);
        let start = Point {
            stress: PREDICTOR.map(|s| (1.0 - d) * s),
            kappa: 2e-3,
            damage: d,
        };
        for h in [1e-7, 1e-5] {
            let after: Point<2> = m.backward_euler(&start, h);
            assert!(after.damage > d && after.kappa > start.kappa);
            assert_eq!(after.damage, m.damage(after.kappa));
            // The effective stress is the viscoplastic return of the effective predictor.
            let (effective, kappa) = m.viscoplastic.backward_euler::<2>(&PREDICTOR, 2e-3, h);
            assert_eq!(kappa, after.kappa);
            for (c, effective) in effective.iter().enumerate() {
                let want: f64 = (1.0 - after.damage) * effective;
                assert!((after.stress[c] - want).abs() < 1e-9 * f64::max(want.abs(), 1.0));
            }
        }
    }

    #[test]
    fn stiffness_is_the_relaxation_rate_against_the_horizon() {
        let m = plane(0.0, 0.0, 1.0);
        // gamma 3 mu / f0 = 50 * 45e9 / 10e6 = 2.25e5 1/s.
        let rate = 50.0 * 3.0 * 36e9 / 2.4 / 10e6;
        assert!(!m.stiff_at::<2>(0.0, 0.99 / rate) && m.stiff_at::<2>(0.0, 1.01 / rate));
        assert!(!m.stiff_at::<2>(0.0, 0.0) && m.stiff_at::<2>(0.0, f64::INFINITY));
        assert!(
            !m.stiff_at::<1>(0.0, 1.01 / rate) && m.stiff_at::<1>(0.0, 1.01 * 1.5 / 1.2 / rate)
        );
    }

    /// Section 4.3's material: the bound of a range of κ up to failure (D =
    /// 0.99 at κ = 1.02e-3) at the paper's step finds no stiff point.
    #[test]
    fn the_bound_of_section_4_3_finds_no_stiff_point() {
        let mut viscoplastic = plane(-3.6e9, 0.0, 1.0);
        viscoplastic.fluidity = 5.0;
        let m = ViscoplasticDamage {
            viscoplastic,
            damage_alpha: 5000.0,
            damage_threshold: 1e-4,
            critical_damage: 0.99,
        };
        let dt = 2.58e-6;
        assert!(!m.may_be_stiff_within::<1>((0.0, 1.1e-3), dt));
        // Past κ = 2.64e-3 (f0 = 0.5 MPa) a point is stiff over that step.
        assert!(!m.stiff_at::<1>(2.6e-3, dt) && m.stiff_at::<1>(2.7e-3, dt));
        assert!(m.may_be_stiff_within::<1>((0.0, 2.7e-3), dt));
    }

    proptest::proptest! {
        /// Wherever a point of a set is stiff, the bound of the set's least
        /// and largest κ says that one may be: hardening and softening, with
        /// and without a residual yield stress and damage, over horizons from
        /// far below to far above the relaxation times.
        #[test]
        fn the_bound_of_a_range_never_misses_a_stiff_point(
            hm in -4e9f64..4e9,
            residual in proptest::prop_oneof![proptest::strategy::Just(0.0), 0.0f64..5e6],
            alpha in proptest::prop_oneof![proptest::strategy::Just(0.0), 1.0f64..1e5],
            threshold in 0.0f64..1e-3,
            log_horizon in -12.0f64..0.0,
            kappa in proptest::collection::vec(0.0f64..5e-3, 1..12),
        ) {
            let horizon = 10f64.powf(log_horizon);
            let (lo, hi) = kappa.iter().fold((kappa[0], kappa[0]), |(a, b), &k| (a.min(k), b.max(k)));
            let perzyna = plane(hm, residual, 1.0);
            if kappa.iter().any(|&k| perzyna.stiff_at::<2>(k, horizon)) {
                proptest::prop_assert!(perzyna.may_be_stiff_within::<2>((lo, hi), horizon));
            }
            let damage = ViscoplasticDamage {
                viscoplastic: perzyna,
                damage_alpha: alpha,
                damage_threshold: threshold,
                critical_damage: 0.99,
            };
            if kappa.iter().any(|&k| damage.stiff_at::<2>(k, horizon)) {
                proptest::prop_assert!(damage.may_be_stiff_within::<2>((lo, hi), horizon));
            }
            if kappa.iter().any(|&k| damage.stiff_at::<1>(k, horizon)) {
                proptest::prop_assert!(damage.may_be_stiff_within::<1>((lo, hi), horizon));
            }
        }
    }
}
