//! The elastic body in plane strain against the exact solutions of
//! `../shared/design/2d.md`.

use crate::support::{assert_second_order, orders};
use taylor_sph::material::Model;
use taylor_sph::problems::{plane_p_wave, plane_p_wave_bar};
use taylor_sph::Simulation;

/// Case 1: at C = 1 and h/dx = 0.6 the plane P wave with rollers is the 1D
/// bar with E = λ + 2μ row by row, edge rows and corners included, to
/// round-off; σyy = σzz = λ / (λ + 2μ) σxx, and nothing moves across.
#[test]
fn plane_p_wave_with_rollers_is_the_bar_of_the_p_wave_modulus_row_by_row() {
    let plane = plane_p_wave();
    let mut sim = Simulation::try_from(&plane).expect("valid body");
    let mut bar = Simulation::try_from(&plane_p_wave_bar()).expect("valid bar");
    assert_eq!(sim.plan().dt, bar.plan().dt);
    let nu = plane.material.elastic().poisson();
    let ratio = nu / (1.0 - nu);
    let [nx, ny] = plane.body.particles;
    let steps = sim.plan().steps;
    let mut worst = [0.0f64; 4];
    for _ in 0..steps {
        sim.step().expect("stable");
        bar.step().expect("stable");
        let (s2, s1) = (sim.state(), bar.state());
        let sigma_scale = s1.stress()[0].iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let v_scale = s1.velocity()[0]
            .iter()
            .fold(1e-30f64, |m, v| m.max(v.abs()));
        for j in 0..ny {
            for i in 0..nx {
                let k = i + nx * j;
                let sxx = s2.stress()[0][k];
                worst[0] = worst[0].max((sxx - s1.stress()[0][i]).abs() / sigma_scale);
                worst[1] =
                    worst[1].max((s2.velocity()[0][k] - s1.velocity()[0][i]).abs() / v_scale);
                for c in [1, 3] {
                    worst[2] = worst[2].max((s2.stress()[c][k] - ratio * sxx).abs() / sigma_scale);
                }
                worst[3] = worst[3]
                    .max(s2.velocity()[1][k].abs() / v_scale)
                    .max(s2.stress()[2][k].abs() / sigma_scale);
            }
        }
    }
    // 60 steps of sums of a few terms each: a few hundred ulps at most.
    for (w, what) in worst.iter().zip(["sxx", "vx", "syy, szz", "vy, sxy"]) {
        println!("{what}: {w:e}");
        assert!(*w < 1e-12, "{what}: {w:e}");
    }
    // The pulse has crossed the body and come back from the free end.
    let peak = sim.state().velocity()[0]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(peak > 0.5, "the pulse is in the body: {peak}");
}

/// A standing mode of the rectangle [0, 1] x [0, 0.5] with rollers on every
/// side (design case 3), k = π/Lx, l = π/Ly: u = (A sin kx cos ly, B cos kx
/// sin ly) cos ωt, started at rest with the stress of u; its exact velocity at
/// the state's time, and the relative L2 error of the velocity there.
struct Mode {
    /// (A, B) and ω for the P mode (`p`) or the S mode.
    p: bool,
}

impl Mode {
    const SIZE: [f64; 2] = [1.0, 0.5];

    fn material() -> (f64, f64, f64) {
        // rho, lambda, mu of E = 8e7, nu = 0.3.
        let (rho, e, nu) = (2000.0, 8.0e7, 0.3);
        let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
        (rho, lambda, e / (2.0 * (1.0 + nu)))
    }

    fn wave_numbers() -> (f64, f64) {
        let pi = std::f64::consts::PI;
        (pi / Self::SIZE[0], pi / Self::SIZE[1])
    }

    /// (A, B) of a unit mode, and ω.
    fn shape(&self) -> ((f64, f64), f64) {
        let (rho, lambda, mu) = Self::material();
        let (k, l) = Self::wave_numbers();
        let q = (k * k + l * l).sqrt();
        let amplitude = 1e-4;
        if self.p {
            (
                (amplitude * k / q, amplitude * l / q),
                q * ((lambda + 2.0 * mu) / rho).sqrt(),
            )
        } else {
            (
                (amplitude * l / q, -amplitude * k / q),
                q * (mu / rho).sqrt(),
            )
        }
    }

    fn scenario(&self, nx: usize, h_over_dx: f64) -> taylor_sph::Scenario<2> {
        use taylor_sph::boundary::{FaceBoundary, FaceCondition};
        use taylor_sph::formula::{Formula, Value};
        use taylor_sph::geometry::Face;
        use taylor_sph::initial::InitialRegion;
        let mut s = plane_p_wave();
        let ((a, b), omega) = self.shape();
        let (_, lambda, mu) = Self::material();
        let (k, l) = Self::wave_numbers();
        s.body.size = Self::SIZE;
        s.body.particles = [nx, (nx - 1) / 2 + 1];
        s.kernel.h_over_dx = h_over_dx;
        s.time.courant = Some(0.5);
        s.time.end = 0.25 * 2.0 * std::f64::consts::PI / omega;
        // Strains of u at t = 0, as formulas of x and y.
        let cc = format!("cos({k:?} * x) * cos({l:?} * y)");
        let ss = format!("sin({k:?} * x) * sin({l:?} * y)");
        let (exx, eyy, exy) = (a * k, b * l, -0.5 * (a * l + b * k));
        let f = |coefficient: f64, field: &str| {
            Value::Formula(Formula::parse(&format!("{coefficient:?} * {field}")).unwrap())
        };
        s.initial = vec![InitialRegion::with(&[
            ("sxx", f(lambda * (exx + eyy) + 2.0 * mu * exx, &cc)),
            ("syy", f(lambda * (exx + eyy) + 2.0 * mu * eyy, &cc)),
            ("sxy", f(2.0 * mu * exy, &ss)),
            ("szz", f(lambda * (exx + eyy), &cc)),
        ])];
        s.boundary = Face::all(2)
            .map(|face| FaceBoundary::whole(face, FaceCondition::Roller))
            .collect();
        s.output = Default::default();
        s
    }

    /// The relative L2 error of the velocity at the end of the run with nx
    /// particles along x.
    fn error(&self, nx: usize, h_over_dx: f64) -> f64 {
        let mut sim = Simulation::try_from(&self.scenario(nx, h_over_dx)).expect("valid body");
        sim.run(|_, _| {}).expect("stable");
        let ((a, b), omega) = self.shape();
        let (k, l) = Self::wave_numbers();
        let t = sim.state().time;
        let (mut error, mut norm) = (0.0, 0.0);
        for (i, p) in sim.body().real.positions.iter().enumerate() {
            let w = sim.body().weights[i];
            let factor = -omega * (omega * t).sin();
            let exact = [
                factor * a * (k * p[0]).sin() * (l * p[1]).cos(),
                factor * b * (k * p[0]).cos() * (l * p[1]).sin(),
            ];
            for (d, e) in exact.iter().enumerate() {
                error += w * (sim.state().velocity()[d][i] - e).powi(2);
                norm += w * e * e;
            }
        }
        (error / norm).sqrt()
    }
}

/// Design case 3: the standing P mode (h/dx = 0.6) and S mode (h/dx = 1.0) of
/// a roller-bounded rectangle converge at second order, boundaries included,
/// at C = 0.5 over nx = 21, 41, 81.
#[test]
fn standing_modes_of_a_roller_bounded_rectangle_converge_at_second_order() {
    for (mode, h_over_dx, name) in [(Mode { p: true }, 0.6, "P"), (Mode { p: false }, 1.0, "S")] {
        let errors: Vec<f64> = [21, 41, 81]
            .iter()
            .map(|&nx| mode.error(nx, h_over_dx))
            .collect();
        assert_second_order(&format!("{name} mode"), &errors);
        assert!(errors[2] < 1e-2, "{name}: {errors:?}");
    }
}

/// Case 2: the plane S wave along x (vy, σxy) pushed at x = 0, with vx = 0
/// and σyy = 0 on the long sides (`velocity` with `vx` only), is the bar with
/// E = μ at the same dt (C = c_s / c_p in the bar's terms) to round-off.
#[test]
fn plane_s_wave_is_the_bar_of_the_shear_modulus_at_the_same_time_step() {
    use taylor_sph::boundary::{FaceBoundary, FaceCondition, History};
    use taylor_sph::geometry::Face;
    use taylor_sph::material::{Elastic, Material};
    let mut plane = plane_p_wave();
    let pulse = History::Pulse {
        amplitude: 1.0,
        duration: 1.0e-3,
    };
    let sliding =
        |face| FaceBoundary::whole(face, FaceCondition::Velocity([Some(History::zero()), None]));
    plane.boundary = vec![
        FaceBoundary::whole(
            Face::LEFT,
            FaceCondition::Velocity([None, Some(pulse.clone())]),
        ),
        sliding(Face::BOTTOM),
        sliding(Face::TOP),
    ];
    let mut sim = Simulation::try_from(&plane).expect("valid body");
    let elastic = *plane.material.elastic();
    let mu = elastic.young_modulus / (2.0 * (1.0 + elastic.poisson()));
    let mut bar_scenario = plane_p_wave_bar();
    bar_scenario.material = Material::Elastic(Elastic {
        young_modulus: mu,
        ..*bar_scenario.material.elastic()
    });
    bar_scenario.time.courant = None;
    bar_scenario.time.dt = Some(sim.plan().dt);
    bar_scenario.boundary[0].condition = FaceCondition::Velocity([Some(pulse)]);
    let mut bar = Simulation::try_from(&bar_scenario).expect("valid bar");
    let [nx, ny] = plane.body.particles;
    let mut worst = [0.0f64; 3];
    for _ in 0..sim.plan().steps {
        sim.step().expect("stable");
        bar.step().expect("stable");
        let (s2, s1) = (sim.state(), bar.state());
        let scale = |f: &[f64]| f.iter().fold(1e-30f64, |m, v| m.max(v.abs()));
        let (sigma_scale, v_scale) = (scale(&s1.stress()[0]), scale(&s1.velocity()[0]));
        for j in 0..ny {
            for i in 0..nx {
                let k = i + nx * j;
                worst[0] =
                    worst[0].max((s2.stress()[2][k] - s1.stress()[0][i]).abs() / sigma_scale);
                worst[1] =
                    worst[1].max((s2.velocity()[1][k] - s1.velocity()[0][i]).abs() / v_scale);
                worst[2] = worst[2].max(s2.velocity()[0][k].abs() / v_scale).max(
                    [0, 1, 3]
                        .iter()
                        .map(|&c| s2.stress()[c][k].abs())
                        .fold(0.0, f64::max)
                        / sigma_scale,
                );
            }
        }
    }
    for (w, what) in worst.iter().zip(["sxy", "vy", "vx, sxx, syy, szz"]) {
        println!("{what}: {w:e}");
        assert!(*w < 1e-12, "{what}: {w:e}");
    }
}

/// Energy with fixed, free and roller edges: a smooth bump of σxx released in
/// a body fixed at x = 0, rollers at the bottom, free at the right and top
/// (a free corner at (Lx, Ly)), at C = 0.9 and h/dx = 0.6, against the same
/// body with rollers on every edge. Nothing enters either body; what the
/// account loses is the scheme's own dissipation of the shortest waves, which
/// shrinks as the particles are refined, and it never gains energy.
#[test]
fn energy_of_a_body_with_fixed_free_and_roller_edges_only_decays() {
    use taylor_sph::boundary::{FaceBoundary, FaceCondition};
    use taylor_sph::formula::{Formula, Value};
    use taylor_sph::geometry::Face;
    use taylor_sph::initial::InitialRegion;
    let kept = |nx: usize, mixed: bool| {
        let mut s = plane_p_wave();
        s.body.size = [1.0, 0.5];
        s.body.particles = [nx, (nx - 1) / 2 + 1];
        s.time.courant = Some(0.9);
        s.time.end = 1.0e-2;
        s.initial = vec![InitialRegion::with(&[(
            "sxx",
            Value::Formula(
                Formula::parse("-1e5 * exp(-((x - 0.5)^2 + (y - 0.25)^2) / 0.01)").unwrap(),
            ),
        )])];
        s.boundary = if mixed {
            vec![
                FaceBoundary::whole(Face::LEFT, FaceCondition::Fixed),
                FaceBoundary::whole(Face::BOTTOM, FaceCondition::Roller),
            ]
        } else {
            Face::all(2)
                .map(|f| FaceBoundary::whole(f, FaceCondition::Roller))
                .collect()
        };
        s.output = Default::default();
        let mut sim = Simulation::try_from(&s).expect("valid body");
        let e = sim.run(|_, _| {}).expect("stable").energy;
        assert!(e.boundary_work.abs() < 1e-12 * e.initial, "{e:?}");
        (e.kinetic + e.elastic) / e.initial
    };
    for mixed in [true, false] {
        let fractions: Vec<f64> = [41, 81].iter().map(|&nx| kept(nx, mixed)).collect();
        println!("mixed edges {mixed}: energy kept {fractions:?}");
        assert!(fractions.iter().all(|&f| f <= 1.0), "{fractions:?}");
        // The loss falls as the particles are refined: by 3.7 (mixed edges)
        // and 6.1 (rollers) from nx = 41 to 81, near second order or above.
        let ratio = (1.0 - fractions[0]) / (1.0 - fractions[1]);
        assert!(ratio > 3.0, "the loss falls by {ratio} only: {fractions:?}");
    }
}

/// The period of the cantilever plate of `scenarios/cantilever.toml` with
/// `ny` particles through its thickness (dx = dy, C = 0.9): twice the time at
/// which the tip's deflection, the integral of the tip's vy, first returns to
/// zero (s).
fn cantilever_period(ny: usize) -> f64 {
    let mut s = taylor_sph::problems::cantilever();
    s.body.particles = [10 * (ny - 1) + 1, ny];
    let mut sim = Simulation::try_from(&s).expect("a valid plate");
    let (tip, dt) = (sim.probe_indices()[0], sim.plan().dt);
    let (mut deflection, mut v) = (0.0, sim.state().velocity()[1][tip]);
    loop {
        sim.step().expect("stable");
        let v_next = sim.state().velocity()[1][tip];
        let next = deflection + 0.5 * dt * (v + v_next);
        if deflection > 0.0 && next <= 0.0 {
            let t = sim.state().time;
            return 2.0 * (t - dt * next / (next - deflection));
        }
        assert!(sim.state().time < 0.2, "{ny} rows: no half period by 0.2 s");
        (deflection, v) = (next, v_next);
    }
}

/// Design case 5: the cantilever plate's first period converges from above on
/// thin-plate theory (0.2540 s), which leaves out the shear and rotary inertia
/// that lengthen it slightly at H/L = 0.1. Measured: 0.2752, 0.2610 and
/// 0.2567 s with 6, 11 and 21 rows; the prototype of the design page gave
/// 0.264 (11 rows, C = 0.5) and 0.257 (21 rows).
#[test]
fn the_cantilever_plate_period_converges_on_thin_plate_theory() {
    let thin = taylor_sph::problems::cantilever_thin_plate_period();
    assert!((thin - 0.2540).abs() < 1e-4, "{thin}");
    let periods: Vec<f64> = [6, 11, 21].map(cantilever_period).to_vec();
    println!("periods {periods:?} against thin-plate {thin}");
    assert!(periods.windows(2).all(|p| p[1] < p[0]), "{periods:?}");
    assert!(periods[2] > thin, "{periods:?}");
    // Within 1.5 % of thin-plate theory at 21 rows (measured 1.06 %); the
    // step to 21 rows changes the period a third as much as the one to 11.
    assert!((periods[2] - thin) / thin < 0.015, "{periods:?}");
    let ratio = (periods[0] - periods[1]) / (periods[1] - periods[2]);
    assert!(ratio > 2.5, "{periods:?}: ratio {ratio}");
}

/// A square of 21 by 21 particles with every edge free (four free corners),
/// ν = 0.45, started from a deterministic noise of velocity, to t = 0.69 s.
/// Whether it grows: a step diverges, or the sum of v² ends above its start.
fn free_square_grows(courant: f64) -> bool {
    use taylor_sph::formula::{Formula, Value};
    use taylor_sph::initial::InitialRegion;
    let mut s = plane_p_wave();
    s.body.size = [0.2, 0.2];
    s.body.particles = [21, 21];
    s.boundary.clear();
    s.output = Default::default();
    let taylor_sph::material::Material::Elastic(elastic) = &mut s.material else {
        panic!("elastic");
    };
    elastic.poisson_ratio = Some(0.45);
    s.time.courant = Some(courant);
    s.time.end = 0.69;
    let formula = |f: &str| Value::Formula(Formula::parse(f).unwrap());
    s.initial = vec![InitialRegion::with(&[
        ("vx", formula("1e-3 * cos(1790 * x - 830 * y)")),
        (
            "vy",
            formula("1e-3 * sin(1370 * x + 2510 * y) * cos(3110 * x * y)"),
        ),
    ])];
    let checks = taylor_sph::Checks {
        stability: taylor_sph::scenario::Stability::AllowUnstable,
        memory: None,
    };
    let mut sim = Simulation::build(&s, &checks).unwrap();
    assert_eq!(
        sim.plan().courant_limit,
        taylor_sph::stability::free_corner_limit(0.45, 21)
    );
    let squares = |sim: &Simulation<2>| -> f64 {
        sim.state().velocity().iter().flatten().map(|v| v * v).sum()
    };
    let start = squares(&sim);
    for _ in 0..sim.plan().steps {
        if sim.step().is_err() {
            return true;
        }
    }
    squares(&sim) > start
}

/// The free-corner limit of `stability::free_corner_limit` for the free
/// square of 21 by 21 at ν = 0.45 (0.9873, from the eigenvalues of its step),
/// checked in the time domain: the square holds at that Courant number over
/// its 27400 steps and grows at C = 1, where the interior alone would be
/// stable (it diverges there within 400 steps). The guard refuses C = 0.99
/// for it unless the stability check is off.
#[test]
fn free_corners_lower_the_limit_below_one_as_measured() {
    assert!(!free_square_grows(0.9873));
    assert!(free_square_grows(1.0));
    let mut s = plane_p_wave();
    s.boundary.clear();
    s.body.particles = [21, 21];
    let taylor_sph::material::Material::Elastic(elastic) = &mut s.material else {
        panic!("elastic");
    };
    elastic.poisson_ratio = Some(0.45);
    s.time.courant = Some(0.99);
    let Err(err) = Simulation::try_from(&s) else {
        panic!("refused");
    };
    assert_eq!(err.key(), "time.courant");
    assert!(err
        .to_string()
        .contains("above 0.9873, the limit of a body with free corners at nu = 0.45 and 21"));
    // The shipped plane P wave, whose free end meets rollers, keeps C = 1.
    let p_wave = Simulation::try_from(&plane_p_wave()).unwrap();
    assert_eq!(p_wave.plan().courant_limit, 1.0);
}

/// A smooth plane P wave travelling along n = (cos θ, sin θ) through the unit
/// square: g'(ξ) = A exp(-(ξ - ξ0)² / w²), ξ = n·x - c_p t, with
/// v = -c_p n g' and σ = g' (λ I + 2μ n n), σzz = λ g' (plane strain). It
/// starts 0.125 m before the centre along n and runs 0.25 m at C = 0.5; the
/// edges are free, and what they scatter travels at most c_p t = 0.25 m, so
/// the square [0.3, 0.7]² sees the plane wave alone. Returns the relative L2
/// error of the velocity there and the pulse's position error along n
/// (m; the centroid of |v|², positive ahead of the exact one).
fn oblique_wave(theta: f64, nx: usize) -> (f64, f64) {
    use taylor_sph::formula::{Formula, Value};
    use taylor_sph::initial::InitialRegion;
    let (rho, e, nu): (f64, f64, f64) = (2000.0, 8.0e7, 0.3);
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let mu = e / (2.0 * (1.0 + nu));
    let c = ((lambda + 2.0 * mu) / rho).sqrt();
    let (nx_, ny_) = (theta.cos(), theta.sin());
    let (amplitude, width) = (1e-4, 0.08);
    let xi0 = 0.5 * (nx_ + ny_) - 0.125;
    let mut s = plane_p_wave();
    s.body.size = [1.0, 1.0];
    s.body.particles = [nx, nx];
    s.boundary.clear();
    s.output = Default::default();
    s.time.courant = Some(0.5);
    s.time.end = 0.25 / c;
    let pulse = format!(
        "{amplitude:?} * exp(-(({nx_:?} * x + {ny_:?} * y - {xi0:?})^2) / {:?})",
        width * width
    );
    let f = |coefficient: f64| {
        Value::Formula(Formula::parse(&format!("{coefficient:?} * {pulse}")).unwrap())
    };
    s.initial = vec![InitialRegion::with(&[
        ("vx", f(-c * nx_)),
        ("vy", f(-c * ny_)),
        ("sxx", f(lambda + 2.0 * mu * nx_ * nx_)),
        ("syy", f(lambda + 2.0 * mu * ny_ * ny_)),
        ("sxy", f(2.0 * mu * nx_ * ny_)),
        ("szz", f(lambda)),
    ])];
    let mut sim = Simulation::try_from(&s).expect("valid body");
    sim.run(|_, _| {}).expect("stable");
    let t = sim.state().time;
    let (mut error, mut norm, mut moment, mut mass, mut exact_moment) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, p) in sim.body().real.positions.iter().enumerate() {
        if !(0.3..=0.7).contains(&p[0]) || !(0.3..=0.7).contains(&p[1]) {
            continue;
        }
        let w = sim.body().weights[i];
        let xi = nx_ * p[0] + ny_ * p[1];
        let g = amplitude * (-(xi - c * t - xi0).powi(2) / (width * width)).exp();
        let exact = [-c * nx_ * g, -c * ny_ * g];
        let v = [sim.state().velocity()[0][i], sim.state().velocity()[1][i]];
        let speed2 = v[0] * v[0] + v[1] * v[1];
        let exact2 = exact[0] * exact[0] + exact[1] * exact[1];
        for d in 0..2 {
            error += w * (v[d] - exact[d]).powi(2);
        }
        norm += w * exact2;
        moment += w * speed2 * xi;
        mass += w * speed2;
        exact_moment += w * exact2 * xi;
    }
    ((error / norm).sqrt(), moment / mass - exact_moment / norm)
}

/// The oblique smooth plane wave at 0, 22.5 and 45 degrees converges at
/// second order in the relative L2 error of the velocity over nx = 81, 161,
/// 321 (C = 0.5, h/dx = 0.6, w = 6.4 to 25.6 dx; measured orders 1.98 to
/// 2.01), and the pulse lags the exact one by a distance that falls at
/// second order too, 1.3 times longer at 45 degrees than along an axis
/// (printed; docs/plane-strain.md tabulates it against the angle).
#[test]
fn an_oblique_plane_wave_converges_at_second_order_at_every_angle() {
    for degrees in [0.0f64, 22.5, 45.0] {
        let runs: Vec<(f64, f64)> = [81, 161, 321]
            .iter()
            .map(|&n| oblique_wave(degrees.to_radians(), n))
            .collect();
        let errors: Vec<f64> = runs.iter().map(|r| r.0).collect();
        let lags: Vec<f64> = runs.iter().map(|r| r.1).collect();
        println!("oblique {degrees} deg: position errors {lags:?}");
        assert_second_order(&format!("oblique {degrees} deg"), &errors);
        for pair in lags.windows(2) {
            assert!(pair[0] < 0.0 && pair[1] < 0.0, "{degrees} deg: {lags:?}");
            assert!((pair[0] / pair[1]).log2() >= 1.9, "{degrees} deg: {lags:?}");
        }
    }
}

/// A body in uniaxial strain (rollers along its long sides) carries the exact
/// solution of the bar of the P-wave modulus ([`UniaxialStrainExact`]): at
/// C = 1 and h/dx = 0.6 the run equals it to round-off, σyy and σzz
/// included, for the shipped plane wave (a velocity pulse into a free end)
/// and for a body started moving over part of its length against a fixed
/// end and a traction step, under both schemes the exact solution serves.
#[test]
fn a_body_in_uniaxial_strain_equals_its_exact_solution_at_c_1() {
    use taylor_sph::boundary::{FaceBoundary, FaceCondition, History};
    use taylor_sph::exact::UniaxialStrainExact;
    use taylor_sph::formula::Value;
    use taylor_sph::geometry::Face;
    use taylor_sph::initial::InitialRegion;
    let shipped = plane_p_wave();
    let mut moving = plane_p_wave();
    // The jump at x = 0.305 m lies between particles (dx = 0.01 m).
    let mut part = InitialRegion::with(&[("vx", Value::Number(0.5)), ("syy", Value::Number(-1e4))]);
    part.region = Some([[0.0, 0.305], [0.0, 0.1]]);
    moving.initial = vec![part];
    moving.boundary[0].condition = FaceCondition::Fixed;
    moving.boundary.push(FaceBoundary::whole(
        Face::RIGHT,
        FaceCondition::Traction([Some(History::Constant { value: -2e5 }), None]),
    ));
    for (name, s) in [("shipped", &shipped), ("moving", &moving)] {
        assert!(UniaxialStrainExact::of(s).is_some(), "{name}");
        let mut sim = Simulation::try_from(s).expect("valid body");
        let records = sim.run(|_, _| ()).expect("stable");
        assert!(!records.snapshots.is_empty());
        for snap in &records.snapshots {
            let e = snap.errors.expect("an exact solution");
            let (l2, energy) = (e.l2_velocity.unwrap(), e.energy.unwrap());
            println!(
                "{name} at {:.3e} s: L2 {l2:.2e}, stress {energy:.2e}",
                snap.time
            );
            // 140 steps of sums of a few terms each: well below 1e-12.
            assert!(l2 < 1e-12 && energy < 1e-12, "{name}: {l2:e} {energy:e}");
        }
    }
    // Off the uniaxial strain the exact solution does not apply.
    let mut sheared = plane_p_wave();
    sheared.boundary[2].condition = FaceCondition::Fixed;
    assert!(UniaxialStrainExact::of(&sheared).is_none());
    let mut lateral = plane_p_wave();
    lateral.initial = vec![InitialRegion::with(&[("vy", Value::Number(1.0))])];
    assert!(UniaxialStrainExact::of(&lateral).is_none());
}

/// The collocated baselines run on a body as on a bar (`scheme = "sph-rk4"`),
/// and at C = 1 miss the exact solution that Taylor-SPH meets to round-off.
#[test]
fn the_collocated_baselines_run_on_a_body_and_miss_its_exact_solution() {
    use taylor_sph::scheme::SchemeKind;
    let mut s = plane_p_wave();
    s.scheme = SchemeKind::SphRk4;
    let mut sim = Simulation::try_from(&s).expect("valid body");
    let records = sim.run(|_, _| ()).expect("bounded");
    let first = records.snapshots[0].errors.unwrap().l2_velocity.unwrap();
    println!(
        "sph-rk4 L2 at {:.3e} s: {first:.3}",
        records.snapshots[0].time
    );
    // Its dispersion rounds the pulse's edges: tens of per cent, as in 1D.
    assert!(first > 0.1, "{first}");
}

/// Prints the errors of both standing modes at h/dx = 0.6 and 1.0 up to
/// nx = 321 (`docs/verification-2d.md`).
#[test]
#[ignore = "prints figures for the docs, about a minute"]
fn print_standing_modes_of_a_rectangle_on_finer_grids() {
    for (p, name) in [(true, "P"), (false, "S")] {
        for h_over_dx in [0.6, 1.0] {
            let errors: Vec<f64> = [21, 41, 81, 161, 321]
                .iter()
                .map(|&nx| Mode { p }.error(nx, h_over_dx))
                .collect();
            let orders = orders(&errors);
            let errors: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
            println!("{name} mode, h/dx {h_over_dx}: errors {errors:?}, orders {orders:.2?}");
        }
    }
}
