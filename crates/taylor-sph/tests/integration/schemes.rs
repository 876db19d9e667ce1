//! Taylor-SPH against the classical collocated SPH baselines on the same bar:
//! the figures measured once and documented in docs/schemes.md.

use taylor_sph::problems::dyka_bar;
use taylor_sph::scheme::SchemeKind;
use taylor_sph::{Records, RunError, Scenario, Simulation};

fn with_scheme(scheme: SchemeKind) -> Scenario<1> {
    Scenario {
        scheme,
        ..dyka_bar()
    }
}

fn run(s: &Scenario<1>, allow_unstable: bool) -> (Simulation<1>, Result<Records<1>, RunError>) {
    let checks = taylor_sph::Checks {
        stability: if allow_unstable {
            taylor_sph::scenario::Stability::AllowUnstable
        } else {
            taylor_sph::scenario::Stability::Enforce
        },
        memory: None,
    };
    let mut sim = Simulation::build(s, &checks).expect("valid scenario");
    let r = sim.run(|_, _| {}).map_err(|f| f.error);
    (sim, r)
}

/// The share of the error's energy in the grid-scale (odd-even) mode:
/// |e_i - (e_{i-1} + e_{i+1}) / 2|^2 / 4 over |e_i|^2 (1 for a pure checkerboard,
/// near 0 for a smooth error).
fn odd_even_share(sim: &Simulation<1>) -> f64 {
    let exact = sim.exact().unwrap();
    let s = sim.state();
    let x = &sim.body().real.positions;
    let e: Vec<f64> = (0..s.len())
        .map(|i| s.velocity()[0][i] - exact.fields(&x[i], s.time).0[0])
        .collect();
    let high: f64 = (1..e.len() - 1)
        .map(|i| (e[i] - 0.5 * (e[i - 1] + e[i + 1])).powi(2) / 4.0)
        .sum();
    let all: f64 = e.iter().map(|v| v * v).sum();
    high / all
}

#[test]
fn on_dykas_bar_taylor_sph_is_exact_where_collocated_rk4_is_dispersive() {
    let (taylor, t) = run(&with_scheme(SchemeKind::Taylor), false);
    let t = t.unwrap();
    assert!(t
        .snapshots
        .iter()
        .all(|s| s.errors.unwrap().l2_velocity.unwrap() < 1e-10));
    let (rk4, r) = run(&with_scheme(SchemeKind::SphRk4), false);
    let r = r.unwrap();
    // Measured: 36.95, 36.66, 42.28, 57.04 % (10, 30, 60, 100 us).
    let expected = [0.3694616, 0.3666225, 0.4227484, 0.5703647];
    for (s, e) in r.snapshots.iter().zip(expected) {
        let l2 = s.errors.unwrap().l2_velocity.unwrap();
        assert!((l2 / e - 1.0).abs() < 1e-5, "t {}: {l2}", s.time);
    }
    assert!(taylor.state().velocity()[0].iter().all(|v| v.is_finite()));
    assert!(rk4.state().velocity()[0].iter().all(|v| v.is_finite()));
}

/// Dyka's bar at rest, fixed at both ends, with every odd particle moving at
/// 1 m/s: a checkerboard, the shortest wave the particles carry.
fn checkerboard(scheme: SchemeKind) -> Scenario<1> {
    let mut s = with_scheme(scheme);
    let dx = s.body.size[0] / (s.body.particles[0] - 1) as f64;
    s.initial = (1..s.body.particles[0] - 1)
        .step_by(2)
        .map(|i| {
            taylor_sph::problems::interval((i as f64 - 0.5) * dx, (i as f64 + 0.5) * dx, 1.0, 0.0)
        })
        .collect();
    s.boundary[0].condition = taylor_sph::boundary::FaceCondition::Fixed;
    s.time.end = 40.0 * dx / s.material.wave_speed();
    s.output = Default::default();
    s
}

#[test]
fn a_checkerboard_is_a_frozen_zero_energy_mode_of_collocated_sph_and_a_wave_of_taylor_sph() {
    let (taylor, t) = run(&checkerboard(SchemeKind::Taylor), false);
    t.unwrap();
    let (rk4, r) = run(&checkerboard(SchemeKind::SphRk4), false);
    r.unwrap();
    let exact = taylor.exact().unwrap();
    let error = |sim: &Simulation<1>| {
        let w = &sim.body().weights;
        let s = sim.state();
        let x = &sim.body().real.positions;
        let v: Vec<f64> = x.iter().map(|p| exact.fields(p, s.time).0[0]).collect();
        taylor_sph::norms::relative_l2(&[v], s.velocity(), w).unwrap()
    };
    let (et, er) = (error(&taylor), error(&rk4));
    // The central difference of a checkerboard vanishes: collocated SPH cannot
    // move it, and the exact solution (two waves) leaves it behind. Measured: the
    // relative L2 error of Taylor-SPH 2.0e-14, of collocated RK4 29.15 %, 35 % of
    // whose energy is at the grid scale.
    assert!(et < 1e-10, "Taylor-SPH: {et:e}");
    assert!((er - 0.2915).abs() < 1e-3, "collocated RK4: {er:e}");
    let share = odd_even_share(&rk4);
    assert!((share - 0.350).abs() < 1e-2, "odd-even share {share}");
}

#[test]
fn collocated_heun_diverges_on_dykas_bar_at_courant_one() {
    let (sim, r) = run(&with_scheme(SchemeKind::SphRk2), false);
    assert!(matches!(r, Err(RunError::Diverged(_))), "{r:?}");
    // Measured: the last finite state is step 144 of 152.
    assert_eq!(sim.state().step, 144);
}

#[test]
fn measured_stability_limits_match_the_von_neumann_analysis() {
    use taylor_sph::stability::{collocated_amplification, stability_limit, taylor_amplification};
    let long = |scheme, h_over_dx, courant| {
        let mut s = with_scheme(scheme);
        s.kernel.h_over_dx = h_over_dx;
        s.time.courant = Some(courant);
        s.time.end = 3000.0 * courant * s.body.size[0] / 40.0 / s.material.wave_speed();
        s.output = Default::default();
        run(&s, true).1.is_ok()
    };
    // Taylor-SPH, h/dx = 0.6: limit 1 (analysis 1.0000).
    assert!((stability_limit(|c| taylor_amplification::<1>(0.6, c, 0.0), 6.0) - 1.0).abs() < 1e-6);
    assert!(long(SchemeKind::Taylor, 0.6, 1.0) && !long(SchemeKind::Taylor, 0.6, 1.05));
    // Taylor-SPH, h/dx = 1.5: limit 1.727.
    let limit = stability_limit(|c| taylor_amplification::<1>(1.5, c, 0.0), 6.0);
    assert!((limit - 1.7274).abs() < 1e-3, "{limit}");
    assert!(long(SchemeKind::Taylor, 1.5, 1.65) && !long(SchemeKind::Taylor, 1.5, 1.85));
    // Collocated RK4 with central differences (h/dx = 0.6): 2 sqrt 2.
    let limit = stability_limit(|c| collocated_amplification(0.6, c, 4), 6.0);
    assert!((limit - 2.8284).abs() < 1e-3, "{limit}");
    assert!(long(SchemeKind::SphRk4, 0.6, 2.7) && !long(SchemeKind::SphRk4, 0.6, 3.0));
}
