//! The scheme's step, fused over blocks and restricted to the points that are
//! not at rest, gives what a plain step gives: every particle, one after the
//! other, through eq. 19, 23, 33 and 34 with the model called everywhere.

use taylor_sph::boundary::Boundary;
use taylor_sph::kernel::CubicBSpline;
use taylor_sph::material::{Material, Model, ViscoplasticDamage};
use taylor_sph::operators::{Interpolation, Stencils};
use taylor_sph::particles::{BarParticles, ParticleSet};
use taylor_sph::problems::section_4_3_material;
use taylor_sph::scheme::TaylorScheme;
use taylor_sph::state::BarState;

/// sum_j w_ij f_j and sum_j g_ij f_j + s_i (sum_j w_ij f_j) at target i.
fn gather(s: &Stencils<1>, i: usize, f: &[f64]) -> (f64, f64) {
    let (mut a, mut b) = (0.0, 0.0);
    let self_weight = s.for_each_neighbour(i, |j, w, g| {
        a += w * f[j];
        b += g[0] * f[j];
    })[0];
    (a, b + self_weight * a)
}

/// One step of the bar with both ends fixed, particle by particle.
fn plain_step(
    m: &ViscoplasticDamage,
    (rv, vr): (&Stencils<1>, &Stencils<1>),
    dt: f64,
    now: &BarState,
) -> BarState {
    let (e, inv_rho, half) = (m.young_modulus, 1.0 / m.density, 0.5 * dt);
    let rates: Vec<_> = (0..now.sigma.len())
        .map(|j| {
            if now.failed[j] {
                Default::default()
            } else {
                Model::rates(m, now.sigma[j], now.kappa[j], now.damage[j])
            }
        })
        .collect();
    let source: Vec<f64> = rates.iter().map(|r| r.sigma).collect();
    let kappa_rate: Vec<f64> = rates.iter().map(|r| r.kappa).collect();
    let nv = rv.len();
    let (mut sigma_h, mut v_h, mut dv_n) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    let (mut damage_h, mut source_h, mut kappa_rate_h) =
        (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    for k in 0..nv {
        let (sigma, dsigma) = gather(rv, k, &now.sigma);
        let (v, dv) = gather(rv, k, &now.velocity);
        let damage = gather(rv, k, &now.damage).0;
        let kappa = gather(rv, k, &now.kappa).0 + half * gather(rv, k, &kappa_rate).0;
        sigma_h[k] = sigma + half * (gather(rv, k, &source).0 + e * (1.0 - damage) * dv);
        v_h[k] = v + half * inv_rho * dsigma;
        dv_n[k] = dv;
        let d = Model::damage(m, kappa).max(damage).min(1.0);
        let r = if m.has_failed(kappa, d) {
            Default::default()
        } else {
            Model::rates(m, sigma_h[k], kappa, d)
        };
        (damage_h[k], source_h[k], kappa_rate_h[k]) = (d, r.sigma, r.kappa);
    }
    let mut next = now.clone();
    let last = now.sigma.len() - 1;
    for i in 0..=last {
        let (_, dsigma) = gather(vr, i, &sigma_h);
        // A fixed end: its velocity, 0 at t^n and t^{n+1}, is its self-value.
        let dv = if i == 0 || i == last {
            let mut b = 0.0;
            vr.for_each_neighbour(i, |j, _, g| b += g[0] * v_h[j]);
            b
        } else {
            gather(vr, i, &v_h).1
        };
        next.velocity[i] = if i == 0 || i == last {
            0.0
        } else {
            now.velocity[i] + dt * inv_rho * dsigma
        };
        if now.failed[i] {
            next.sigma[i] = 0.0;
            next.damage[i] = 1.0;
            continue;
        }
        next.eps[i] = now.eps[i] + dt * dv;
        let (modulus_now, modulus_half) = (
            e * (1.0 - now.damage[i]),
            e * (1.0 - gather(vr, i, &damage_h).0),
        );
        let sigma = now.sigma[i]
            + dt * (gather(vr, i, &source_h).0
                + (modulus_half - modulus_now) * gather(vr, i, &dv_n).0
                + modulus_now * dv);
        let kappa = now.kappa[i] + dt * gather(vr, i, &kappa_rate_h).0;
        let damage = Model::damage(m, kappa).max(now.damage[i]);
        let failed = m.fails_within(sigma, kappa, damage, dt);
        next.sigma[i] = if failed { 0.0 } else { sigma };
        next.kappa[i] = kappa;
        next.damage[i] = if failed { 1.0 } else { damage };
        next.failed[i] = failed;
    }
    next.step += 1;
    next.time = next.step as f64 * dt;
    next
}

/// The first field and particle where `a` and `b` differ, with both values.
fn first_difference(a: &BarState, b: &BarState) -> Option<String> {
    let flags = |s: &BarState| s.failed.iter().map(|&f| f64::from(u8::from(f))).collect();
    let fields = |s: &BarState| -> [(&str, Vec<f64>); 6] {
        [
            ("sigma", s.sigma.clone()),
            ("velocity", s.velocity.clone()),
            ("eps", s.eps.clone()),
            ("kappa", s.kappa.clone()),
            ("damage", s.damage.clone()),
            ("failed", flags(s)),
        ]
    };
    fields(a)
        .into_iter()
        .zip(fields(b))
        .find_map(|((name, x), (_, y))| {
            x.iter()
                .zip(&y)
                .position(|(p, q)| p != q)
                .map(|i| format!("{name}[{i}]: {} against {}", x[i], y[i]))
        })
}

/// A bar of `n` real particles over 2 m, uniform or with its interior real
/// particles moved by up to a fifth of dx (the virtual ones at the midpoints).
fn bar(n: usize, jitter: bool) -> BarParticles {
    let mut bar = BarParticles::new(2.0, n);
    if jitter {
        let dx = bar.dx;
        let last = n - 1;
        for (i, p) in bar.real.positions.iter_mut().enumerate().take(last).skip(1) {
            p[0] += 0.2 * dx * (1.7 * i as f64).sin();
        }
        let x: Vec<f64> = bar.real.positions.iter().map(|p| p[0]).collect();
        bar.virtual_ = ParticleSet {
            positions: x.windows(2).map(|w| [0.5 * (w[0] + w[1])]).collect(),
            volumes: x.windows(2).map(|w| w[1] - w[0]).collect(),
        };
    }
    bar
}

/// A bar of `n` real particles (see [`bar`]) with fixed ends and `m`: its two
/// stencil sets, its time step (C = 0.5), its real positions and its scheme.
struct Setup {
    rv: Stencils<1>,
    vr: Stencils<1>,
    dt: f64,
    x: Vec<f64>,
    scheme: TaylorScheme,
}

fn setup(m: &ViscoplasticDamage, n: usize, jitter: bool, h_over_dx: f64) -> Setup {
    let material = Material::ViscoplasticDamage(*m);
    let bar = bar(n, jitter);
    let h = h_over_dx * bar.dx;
    let build = |t: &ParticleSet<1>, s: &ParticleSet<1>| {
        Stencils::build(t, s, CubicBSpline, h, Interpolation::Shepard).unwrap()
    };
    let rv = build(&bar.virtual_, &bar.real);
    let vr = build(&bar.real, &bar.virtual_);
    let dt = 0.5 * bar.dx / material.wave_speed();
    let x: Vec<f64> = bar.real.positions.iter().map(|p| p[0]).collect();
    let scheme = TaylorScheme::new(
        dt,
        material,
        (Boundary::Fixed, Boundary::Fixed),
        x.clone(),
        (rv.clone(), vr.clone()),
        (1e12, 1e6),
    );
    Setup {
        rv,
        vr,
        dt,
        x,
        scheme,
    }
}

/// Blocks of 1024 real particles, a band that flows, damages and fails across
/// the first block boundary, a second band in the last block, the rest at
/// rest or elastic: step after step the two steps agree.
#[test]
fn the_fused_step_equals_a_plain_step_over_blocks_and_on_irregular_bars() {
    let mut m = section_4_3_material();
    m.fluidity = 500.0;
    for (n, jitter, h_over_dx) in [(2601, false, 0.6), (2601, false, 1.3), (1501, true, 1.3)] {
        let Setup {
            rv,
            vr,
            dt,
            x,
            mut scheme,
        } = setup(&m, n, jitter, h_over_dx);
        let mut state = BarState::zeros(n);
        for (i, &xi) in x.iter().enumerate() {
            // Beyond the yield stress of 10 MPa on 1000..1100 and on the last
            // eighty particles, a tension of 8 MPa and a velocity pulse elsewhere.
            let band = (1000..1100).contains(&i) || i >= n - 80;
            state.sigma[i] = if band {
                2.5e7
            } else {
                8.0e6 * (3.0 * xi).sin()
            };
            state.velocity[i] = if (400..500).contains(&i) { 0.5 } else { 0.0 };
        }
        state.velocity[0] = 0.0;
        state.velocity[n - 1] = 0.0;
        let mut failed = 0;
        for step in 0..60 {
            let expected = plain_step(&m, (&rv, &vr), dt, &state);
            failed += scheme.step(&mut state).unwrap().failed.len();
            assert_eq!(
                first_difference(&state, &expected),
                None,
                "N = {n}, jitter {jitter}, h/dx = {h_over_dx}: step {step}"
            );
            assert_eq!((state.step, state.time), (expected.step, expected.time));
        }
        assert!(failed > 0, "N = {n}: some particles fail");
        assert!(state.kappa[1100..n - 80].contains(&0.0), "some never flow");
    }
}

/// A block's scratch holds the previous block's fields. A virtual particle
/// whose sources are all at rest at t^n, but which starts to flow at the half
/// step, must read the damage of its sources, zero, and not what the block
/// before left at its place in the scratch: here a damaged band of the first
/// block sits, in the scratch, where a point of the second block starts to flow.
#[test]
fn a_point_that_starts_to_flow_reads_no_damage_left_by_another_block() {
    let m = section_4_3_material();
    let n = 2601;
    for h_over_dx in [0.6, 1.3] {
        let Setup {
            rv,
            vr,
            dt,
            mut scheme,
            ..
        } = setup(&m, n, false, h_over_dx);
        let mut state = BarState::zeros(n);
        // The first block (real particles 0..1024): a damaged band that flows.
        for i in 960..1010 {
            state.sigma[i] = 1.2e7;
            state.kappa[i] = 3e-4;
            state.damage[i] = Model::damage(&m, 3e-4);
        }
        // The second block: at rest, 0.5 MPa below the yield stress, with a
        // velocity step of 1 m/s that lifts the stress at the half step by about
        // 2 MPa, 1024 places after the band.
        for i in 1980..2050 {
            state.sigma[i] = 9.5e6;
        }
        for i in 2000..2030 {
            state.velocity[i] = 1.0;
        }
        let rest = |i: usize| Model::at_rest(&m, state.sigma[i], state.kappa[i], state.damage[i]);
        assert!(
            (1980..2050).all(rest),
            "the second block's points are at rest at t^0"
        );
        let expected = plain_step(&m, (&rv, &vr), dt, &state);
        scheme.step(&mut state).unwrap();
        assert_eq!(
            first_difference(&state, &expected),
            None,
            "h/dx = {h_over_dx}"
        );
        assert!(
            state.kappa[1990..2040].iter().any(|&k| k > 0.0),
            "h/dx = {h_over_dx}: the second block's points start to flow"
        );
        assert!(
            state.damage[1980..2050].iter().all(|&d| d == 0.0),
            "h/dx = {h_over_dx}: and take no damage"
        );
    }
}
