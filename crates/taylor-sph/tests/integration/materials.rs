//! Material points against closed forms and accurate ODE solutions, integrated by
//! the time scheme of the bar (`material::point::step`).

use proptest::prelude::*;
use taylor_sph::material::point::{step, PointState};
use taylor_sph::material::{Material, Perzyna, ViscoplasticDamage};
use taylor_sph::problems::section_4_3_material;

fn perzyna(hardening_modulus: f64, exponent: f64) -> Material {
    Material::Viscoplastic(Perzyna {
        density: 2400.0,
        young_modulus: 3.6e10,
        yield_stress: 1.0e7,
        hardening_modulus,
        fluidity: 5.0,
        exponent,
    })
}

/// Integrates a point from `state` for `steps` steps of `dt` at strain rate `rate`.
fn integrate(m: &Material, mut state: PointState, dt: f64, steps: usize, rate: f64) -> PointState {
    for _ in 0..steps {
        step(m, &mut state, dt, |_| rate);
    }
    state
}

#[test]
fn stress_relaxes_exponentially_at_fixed_total_strain() {
    // N = 1, H = 0: sigma(t) = f0 + (sigma0 - f0) exp(-E gamma t / f0), tau = f0 / (E gamma).
    let m = perzyna(0.0, 1.0);
    let (f0, sigma0) = (1.0e7, 1.6e7);
    let tau = f0 / (3.6e10 * 5.0);
    let error = |steps_per_tau: usize| {
        let dt = tau / steps_per_tau as f64;
        let start = PointState {
            sigma: sigma0,
            ..Default::default()
        };
        let end = integrate(&m, start, dt, 3 * steps_per_tau, 0.0);
        let exact = f0 + (sigma0 - f0) * (-3.0f64).exp();
        (end.sigma - exact).abs() / (sigma0 - f0)
    };
    let (coarse, fine) = (error(100), error(200));
    // Midpoint rule: relative error about t/tau (dt/tau)^2 / 6 e^-3 = 2.5e-6 at
    // dt = tau / 100 (measured: 2.51e-6, then 6.25e-7 at tau / 200).
    assert!(coarse < 5e-6, "{coarse:e}");
    assert!(
        ((coarse / fine).log2() - 2.0).abs() < 0.05,
        "order {}",
        (coarse / fine).log2()
    );
}

/// Reference: classical RK4 on the point ODE sigma' = E (rate - eps_vp), kappa' = |eps_vp|,
/// with a step 100 times smaller than the scheme's.
fn rk4_reference(m: &Material, rate: f64, t_end: f64, steps: usize) -> (f64, f64) {
    let e = m.young_modulus();
    let f = |y: [f64; 2]| {
        let r = m.rates(y[0], y[1], 0.0);
        [e * rate + r.sigma, r.kappa]
    };
    let h = t_end / steps as f64;
    let mut y = [0.0, 0.0];
    for _ in 0..steps {
        let k1 = f(y);
        let k2 = f([y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]]);
        let k3 = f([y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]]);
        let k4 = f([y[0] + h * k3[0], y[1] + h * k3[1]]);
        for a in 0..2 {
            y[a] += h / 6.0 * (k1[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a]);
        }
    }
    (y[0], y[1])
}

#[test]
fn a_constant_strain_rate_path_matches_an_accurate_ode_solution() {
    // Hardening and a quadratic flow function: no closed form.
    let m = perzyna(3.6e9, 2.0);
    let (rate, t_end) = (2.0, 1.0e-3); // to eps = 2e-3, seven times the yield strain
    let (sigma_ref, kappa_ref) = rk4_reference(&m, rate, t_end, 400_000);
    let error = |steps: usize| {
        let end = integrate(&m, PointState::default(), t_end / steps as f64, steps, rate);
        assert!((end.eps - rate * t_end).abs() < 1e-15);
        (
            (end.sigma - sigma_ref).abs() / sigma_ref,
            (end.kappa - kappa_ref).abs() / kappa_ref,
        )
    };
    let (coarse, fine) = (error(2000), error(4000));
    // Measured: 2.8e-12 (sigma) and 1.3e-12 (kappa) relative at 2000 steps, order
    // 2.0; the RK4 reference is 1e-15 accurate.
    assert!(coarse.0 < 1e-10 && coarse.1 < 1e-10, "{coarse:?}");
    for (c, f) in [(coarse.0, fine.0), (coarse.1, fine.1)] {
        let order = (c / f).log2();
        assert!(order > 1.8, "order {order}");
    }
}

#[test]
fn a_softened_yield_stress_of_zero_fails_the_point_instead_of_dividing_by_it() {
    let m = perzyna(-3.6e9, 1.0);
    let mut p = PointState::default();
    for _ in 0..200_000 {
        step(&m, &mut p, 1e-7, |_| 10.0);
    }
    assert!(p.failed && p.sigma == 0.0 && p.kappa.is_finite(), "{p:?}");
}

fn damage_model(critical_damage: f64) -> Material {
    Material::ViscoplasticDamage(ViscoplasticDamage {
        critical_damage,
        ..section_4_3_material()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Along any path of strain rates, in tension or compression, damage stays in
    /// [0, 1] and never decreases, and a failed point stays failed with no stress.
    #[test]
    fn damage_stays_in_the_unit_interval_never_decreases_and_failure_is_final(
        rates in prop::collection::vec(-50.0f64..50.0, 1..20),
        critical in 0.5f64..=1.0,
    ) {
        let m = damage_model(critical);
        let mut p = PointState::default();
        let mut failed_once = false;
        for &rate in &rates {
            for _ in 0..100 {
                let before = p;
                step(&m, &mut p, 2e-7, |_| rate);
                prop_assert!(p.damage >= before.damage && (0.0..=1.0).contains(&p.damage));
                prop_assert!(p.sigma.is_finite() && p.kappa.is_finite());
                if failed_once {
                    prop_assert!(p.failed && p.sigma == 0.0 && p.damage == 1.0);
                    prop_assert_eq!(p.kappa, before.kappa);
                }
                failed_once |= p.failed;
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Where a model says a point is at rest, skipping it is exact: its rates are
    /// zero to the bit (+0), D(kappa) = 0, and it neither has failed nor fails
    /// within a step. Stresses, strains and damages around the yield stress, the
    /// damage threshold and zero, hardening and softening.
    #[test]
    fn a_point_at_rest_has_zero_rates_no_damage_and_does_not_fail(
        sigma in -30e6f64..30e6,
        kappa in prop_oneof![Just(0.0), 0.0f64..3e-3],
        damage in prop_oneof![Just(0.0), Just(-0.0), 0.0f64..1.0],
        hardening in prop_oneof![Just(0.0), -2e10f64..2e10],
        dt in 1e-8f64..1e-5,
    ) {
        use taylor_sph::material::{Model, Rates};
        let zero = |r: Rates| [r.sigma, r.kappa, r.eps_vp, r.damage].iter().all(|x| x.to_bits() == 0);
        let damaging = ViscoplasticDamage {
            hardening_modulus: hardening,
            ..section_4_3_material()
        };
        if damaging.at_rest(sigma, kappa, damage) {
            prop_assert!(zero(Model::rates(&damaging, sigma, kappa, damage)));
            prop_assert_eq!(Model::damage(&damaging, kappa), 0.0);
            prop_assert!(!damaging.has_failed(kappa, 0.0f64.max(damage)));
            prop_assert!(!damaging.fails_within(sigma, kappa, 0.0f64.max(damage), dt));
        }
        let plastic = Perzyna { hardening_modulus: hardening, ..damaging.base() };
        if plastic.at_rest(sigma, kappa, damage) {
            prop_assert!(zero(Model::rates(&plastic, sigma, kappa, damage)));
            prop_assert!(!plastic.has_failed(kappa, damage));
            prop_assert!(!plastic.fails_within(sigma, kappa, damage, dt));
        }
    }
}
