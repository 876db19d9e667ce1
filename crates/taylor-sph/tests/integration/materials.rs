//! Material points against closed forms and accurate ODE solutions, integrated by
//! the time scheme of the bar (`material::point::step`).

use proptest::prelude::*;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::material::point::{step, PointState};
use taylor_sph::material::{Elastic, Material, Model, Perzyna, Point, ViscoplasticDamage};
use taylor_sph::problems::section_4_3_material;

fn perzyna(hardening_modulus: f64, exponent: f64) -> Material {
    Material::Viscoplastic(Perzyna {
        elastic: Elastic {
            density: 2400.0,
            young_modulus: 3.6e10,
            poisson_ratio: None,
        },
        yield_stress: 1.0e7,
        hardening_modulus,
        fluidity: 5.0,
        exponent,
        residual_yield_stress: 0.0,
    })
}

/// The same material in plane strain, with Poisson's ratio `nu`.
fn in_plane_strain(mut m: Material, nu: f64) -> Material {
    let elastic = match &mut m {
        Material::Elastic(e) => e,
        Material::Viscoplastic(p) => &mut p.elastic,
        Material::ViscoplasticDamage(d) => &mut d.viscoplastic.elastic,
    };
    elastic.poisson_ratio = Some(nu);
    m
}

/// Integrates a bar's point from `state` for `steps` steps of `dt` at strain rate `rate`.
fn integrate(
    m: &Material,
    mut state: PointState<1>,
    dt: f64,
    steps: usize,
    rate: f64,
) -> PointState<1> {
    for _ in 0..steps {
        step(m, &mut state, dt, |_| [[rate]]);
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
            stress: [sigma0],
            ..Default::default()
        };
        let end = integrate(&m, start, dt, 3 * steps_per_tau, 0.0);
        let exact = f0 + (sigma0 - f0) * (-3.0f64).exp();
        (end.stress[0] - exact).abs() / (sigma0 - f0)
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
        let r = m.rates(&Point::<1> {
            stress: [y[0]],
            kappa: y[1],
            damage: 0.0,
        });
        [e * rate + r.source[0], r.kappa]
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
        assert!((end.strain[0] - rate * t_end).abs() < 1e-15);
        (
            (end.stress[0] - sigma_ref).abs() / sigma_ref,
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
    let mut p = PointState::<1>::default();
    for _ in 0..200_000 {
        step(&m, &mut p, 1e-7, |_| [[10.0]]);
    }
    assert!(
        p.failed && p.stress[0] == 0.0 && p.kappa.is_finite(),
        "{p:?}"
    );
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
        let mut p = PointState::<1>::default();
        let mut failed_once = false;
        for &rate in &rates {
            for _ in 0..100 {
                let before = p;
                step(&m, &mut p, 2e-7, |_| [[rate]]);
                prop_assert!(p.damage >= before.damage && (0.0..=1.0).contains(&p.damage));
                prop_assert!(p.stress[0].is_finite() && p.kappa.is_finite());
                if failed_once {
                    prop_assert!(p.failed && p.stress[0] == 0.0 && p.damage == 1.0);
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
        use taylor_sph::material::Rates;
        use taylor_sph::material::fails_within;
        let zero = |r: Rates<1>| {
            [r.source[0], r.kappa, r.plastic[0], r.damage].iter().all(|x| x.to_bits() == 0)
        };
        let mut damaging = section_4_3_material();
        damaging.viscoplastic.hardening_modulus = hardening;
        let point = Point::<1> { stress: [sigma], kappa, damage };
        if damaging.at_rest(&point) {
            prop_assert!(zero(damaging.rates(&point)));
            prop_assert_eq!(Model::damage(&damaging, kappa), 0.0);
            let after = Point { damage: 0.0f64.max(damage), ..point };
            prop_assert!(!damaging.has_failed(kappa, after.damage));
            prop_assert!(!fails_within(&damaging, &after, &damaging.rates(&after), dt));
        }
        let plastic = damaging.viscoplastic;
        if plastic.at_rest(&point) {
            prop_assert!(zero(plastic.rates(&point)));
            prop_assert!(!plastic.has_failed(kappa, damage));
            prop_assert!(!fails_within(&plastic, &point, &plastic.rates(&point), dt));
        }
    }
}

/// An elastic point in plane strain under a uniaxial strain rate: the Taylor
/// steps are exact for a linear law, σxx = (λ + 2μ) ε and σyy = σzz = λ ε.
#[test]
fn an_elastic_plane_strain_point_in_uniaxial_strain_is_exact() {
    let (e, nu, rate) = (8.0e7, 0.3, -2.0);
    let m = Material::Elastic(Elastic {
        density: 2000.0,
        young_modulus: e,
        poisson_ratio: Some(nu),
    });
    let mut p = PointState::<2>::default();
    let (dt, steps) = (1e-5, 300);
    for _ in 0..steps {
        step(&m, &mut p, dt, |_| [[rate, 0.0], [0.0, 0.0]]);
    }
    let strain = rate * dt * steps as f64;
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let mu = e / (2.0 * (1.0 + nu));
    let want = [
        (lambda + 2.0 * mu) * strain,
        lambda * strain,
        0.0,
        lambda * strain,
    ];
    for c in 0..4 {
        // 300 steps of sums of O(1e5) Pa: round-off below 1e-9 relative.
        assert!(
            (p.stress[c] - want[c]).abs() <= 1e-9 * want[0].abs(),
            "{c}: {:?}",
            p.stress
        );
    }
    assert!((p.strain[0] - strain).abs() < 1e-15 && p.strain[1] == 0.0);
}

/// A viscoplastic plane-strain point relaxing at fixed strain (N = 1, H = 0):
/// the flow is deviatoric along a fixed direction, the mean stress stays, and
/// the von Mises stress relaxes as q - f0 = (q0 - f0) exp(-3 μ γ t / f0); the
/// Taylor steps converge to it at second order.
#[test]
fn a_plane_strain_point_relaxes_to_its_yield_stress_at_the_closed_form_rate() {
    let nu = 0.2;
    let m = in_plane_strain(perzyna(0.0, 1.0), nu);
    let (f0, gamma) = (1.0e7, 5.0);
    let mu = 3.6e10 / (2.0 * (1.0 + nu));
    let tau = f0 / (3.0 * mu * gamma);
    let start = [-2.0e7, -4.0e6, 3.0e6, -6.0e6];
    let q0 = Dim::<2>::von_mises(&start);
    let mean = (start[0] + start[1] + start[3]) / 3.0;
    let error = |steps_per_tau: usize| {
        let dt = tau / steps_per_tau as f64;
        let mut p = PointState::<2> {
            stress: start,
            ..Default::default()
        };
        for _ in 0..3 * steps_per_tau {
            step(&m, &mut p, dt, |_| [[0.0; 2]; 2]);
        }
        let q = Dim::<2>::von_mises(&p.stress);
        let exact = f0 + (q0 - f0) * (-3.0f64).exp();
        let mean_now = (p.stress[0] + p.stress[1] + p.stress[3]) / 3.0;
        assert!(
            (mean_now - mean).abs() < 1e-8 * mean.abs(),
            "the mean stress stays"
        );
        (q - exact).abs() / (q0 - f0)
    };
    let (coarse, fine) = (error(100), error(200));
    // As in a bar (the same midpoint rule): about 2.5e-6 at dt = tau / 100.
    assert!(coarse < 5e-6, "{coarse:e}");
    let order = (coarse / fine).log2();
    assert!((order - 2.0).abs() < 0.05, "order {order}");
}

/// The J2 model under uniaxial stress flows as the bar's model: the same κ̇
/// and the same axial viscoplastic strain rate, with the lateral ones -1/2 of it.
#[test]
fn the_j2_model_under_uniaxial_stress_flows_as_the_bar_model() {
    let bar = section_4_3_material();
    let mut plane = bar;
    plane.viscoplastic.elastic.poisson_ratio = Some(0.25);
    for (sigma, kappa) in [(-1.5e7, 0.0), (1.2e7, 2e-4), (-1.1e7, 5e-4)] {
        let damage = bar.damage(kappa);
        let one = bar.rates(&Point::<1> {
            stress: [sigma],
            kappa,
            damage,
        });
        let two = plane.rates(&Point::<2> {
            stress: [sigma, 0.0, 0.0, 0.0],
            kappa,
            damage,
        });
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs().max(1e-300);
        assert!(
            close(two.kappa, one.kappa),
            "{sigma}: {} against {}",
            two.kappa,
            one.kappa
        );
        assert!(close(two.plastic[0], one.plastic[0]));
        assert!(close(two.plastic[1], -0.5 * one.plastic[0]));
        assert!(close(two.plastic[3], -0.5 * one.plastic[0]));
        assert!(close(two.damage, one.damage));
    }
}
