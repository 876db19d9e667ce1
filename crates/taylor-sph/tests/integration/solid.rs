//! Bodies in 3D (`../shared/design/3d.md`): D = 3 of the code that runs the
//! bar and plane strain.

use crate::support::assert_second_order;
use taylor_sph::boundary::{FaceCondition, History};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::material::{Elastic, Material, Model};
use taylor_sph::problems::{plane_p_wave_bar, solid_p_wave, solid_s_wave};
use taylor_sph::Simulation;

/// At C = 1 and h/dx = 0.6 the P wave along any axis of a box with rollers
/// on its four faces along it is the bar of E = λ + 2μ line by line, the
/// particles of the faces, edges and corners included, to round-off: the
/// normal stress across the wave λ / (λ + 2μ) times the one along it, and
/// nothing moves or shears across.
#[test]
fn a_p_wave_along_each_axis_is_the_bar_of_the_p_wave_modulus_line_by_line() {
    for axis in 0..3 {
        let solid = solid_p_wave(axis);
        let mut sim = Simulation::try_from(&solid).expect("valid body");
        let mut bar = Simulation::try_from(&plane_p_wave_bar()).expect("valid bar");
        assert_eq!(sim.plan().dt, bar.plan().dt);
        assert_eq!(sim.plan().steps, bar.plan().steps);
        let nu = solid.material.elastic().poisson();
        let ratio = nu / (1.0 - nu);
        let along: Vec<usize> = sim.lattice().sites.iter().map(|s| s[axis]).collect();
        let mut worst = [0.0f64; 4];
        for _ in 0..sim.plan().steps {
            sim.step().expect("stable");
            bar.step().expect("stable");
            let (s3, s1) = (sim.state(), bar.state());
            let (sigma, v) = (scale_of(&s1.stress()[0]), scale_of(&s1.velocity()[0]));
            for (k, &i) in along.iter().enumerate() {
                let normal = s3.stress()[axis][k];
                worst[0] = worst[0].max((normal - s1.stress()[0][i]).abs() / sigma);
                worst[1] = worst[1].max((s3.velocity()[axis][k] - s1.velocity()[0][i]).abs() / v);
                for c in (0..3).filter(|&c| c != axis) {
                    worst[2] = worst[2].max((s3.stress()[c][k] - ratio * normal).abs() / sigma);
                    worst[3] = worst[3].max(s3.velocity()[c][k].abs() / v);
                }
                for c in 3..6 {
                    worst[3] = worst[3].max(s3.stress()[c][k].abs() / sigma);
                }
            }
        }
        // 140 steps of sums of a few terms each: a few hundred ulps at most.
        for (w, what) in worst
            .iter()
            .zip(["normal", "velocity", "across", "shear, across"])
        {
            assert!(*w < 1e-12, "axis {axis}, {what}: {w:e}");
        }
        let peak = scale_of(&sim.state().velocity()[axis]);
        assert!(peak > 0.5, "the pulse is in the body: {peak}");
    }
}

/// The S wave along each axis, moving along each other axis, with the faces
/// across its motion sliding and rollers on the two others, is the bar of
/// E = μ at the same time step (C = c_s / c_p in the bar's terms) line by
/// line, faces, edges and corners included, to round-off; every other
/// component stays zero.
#[test]
fn an_s_wave_along_each_axis_is_the_bar_of_the_shear_modulus_line_by_line() {
    for (axis, motion) in [(0, 1), (1, 2), (2, 0), (0, 2)] {
        let solid = solid_s_wave(axis, motion);
        let mut sim = Simulation::try_from(&solid).expect("valid body");
        let elastic = *solid.material.elastic();
        let mu = elastic.young_modulus / (2.0 * (1.0 + elastic.poisson()));
        let mut bar_scenario = plane_p_wave_bar();
        bar_scenario.material = Material::Elastic(Elastic {
            young_modulus: mu,
            ..*bar_scenario.material.elastic()
        });
        bar_scenario.time.courant = None;
        bar_scenario.time.dt = Some(sim.plan().dt);
        bar_scenario.boundary[0].condition = FaceCondition::Velocity([Some(History::Pulse {
            amplitude: 1.0,
            duration: 1.0e-3,
        })]);
        let mut bar = Simulation::try_from(&bar_scenario).expect("valid bar");
        let along: Vec<usize> = sim.lattice().sites.iter().map(|s| s[axis]).collect();
        let shear = Dim::<3>::component(axis, motion);
        let mut worst = [0.0f64; 3];
        for _ in 0..sim.plan().steps {
            sim.step().expect("stable");
            bar.step().expect("stable");
            let (s3, s1) = (sim.state(), bar.state());
            let (sigma, v) = (scale_of(&s1.stress()[0]), scale_of(&s1.velocity()[0]));
            for (k, &i) in along.iter().enumerate() {
                let (stress, velocity) = (s3.stress(), s3.velocity());
                worst[0] = worst[0].max((stress[shear][k] - s1.stress()[0][i]).abs() / sigma);
                worst[1] = worst[1].max((velocity[motion][k] - s1.velocity()[0][i]).abs() / v);
                for c in (0..6).filter(|&c| c != shear) {
                    worst[2] = worst[2].max(stress[c][k].abs() / sigma);
                }
                for d in (0..3).filter(|&d| d != motion) {
                    worst[2] = worst[2].max(velocity[d][k].abs() / v);
                }
            }
        }
        for (w, what) in worst.iter().zip(["shear", "velocity", "the others"]) {
            assert!(*w < 1e-12, "axis {axis}, motion {motion}, {what}: {w:e}");
        }
        let peak = scale_of(&sim.state().velocity()[motion]);
        assert!(peak > 0.5, "the pulse is in the body: {peak}");
    }
}

/// The largest magnitude in `v`, and at least 1e-30 to divide by.
fn scale_of(v: &[f64]) -> f64 {
    v.iter().fold(1e-30f64, |m, x| m.max(x.abs()))
}

/// A standing mode of the box [0, 1] x [0, 0.5] x [0, 0.5] with rollers on
/// every face, wave numbers k_d = π / L_d: u_d = a_d sin(k_d x_d)
/// Π_{e≠d} cos(k_e x_e) cos ωt, started at rest with the stress of u. The P
/// mode has a along k and ω = |k| c_p; the S mode has a = k × e_z (no
/// divergence) and ω = |k| c_s. Rollers hold both: u_d and the shears of d
/// vanish on the faces normal to d.
struct BoxMode {
    p: bool,
}

impl BoxMode {
    const SIZE: [f64; 3] = [1.0, 0.5, 0.5];
    const AMPLITUDE: f64 = 1e-4;

    /// ρ, λ and μ of E = 8e7 Pa, ν = 0.3.
    fn material() -> (f64, f64, f64) {
        let (rho, e, nu) = (2000.0, 8.0e7, 0.3);
        let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
        (rho, lambda, e / (2.0 * (1.0 + nu)))
    }

    fn wave_numbers() -> [f64; 3] {
        Self::SIZE.map(|l| std::f64::consts::PI / l)
    }

    /// The amplitudes a and ω.
    fn shape(&self) -> ([f64; 3], f64) {
        let (rho, lambda, mu) = Self::material();
        let k = Self::wave_numbers();
        let q = k.iter().map(|k| k * k).sum::<f64>().sqrt();
        let (direction, speed) = if self.p {
            (k, ((lambda + 2.0 * mu) / rho).sqrt())
        } else {
            ([k[1], -k[0], 0.0], (mu / rho).sqrt())
        };
        let norm = direction.iter().map(|a| a * a).sum::<f64>().sqrt();
        (direction.map(|a| Self::AMPLITUDE * a / norm), q * speed)
    }

    /// The product of sines along `sines` and cosines along the other axes,
    /// as a formula of x, y and z.
    fn pattern(sines: &[usize]) -> String {
        let k = Self::wave_numbers();
        (0..3)
            .map(|e| {
                let f = if sines.contains(&e) { "sin" } else { "cos" };
                format!("{f}({:?} * {})", k[e], ["x", "y", "z"][e])
            })
            .collect::<Vec<_>>()
            .join(" * ")
    }

    fn scenario(&self, nx: usize, h_over_dx: f64) -> taylor_sph::Scenario<3> {
        use taylor_sph::boundary::FaceBoundary;
        use taylor_sph::formula::{Formula, Value};
        use taylor_sph::geometry::Face;
        use taylor_sph::initial::InitialRegion;
        let (a, omega) = self.shape();
        let (_, lambda, mu) = Self::material();
        let k = Self::wave_numbers();
        let trace: f64 = (0..3).map(|d| a[d] * k[d]).sum();
        let mut s = solid_p_wave(0);
        s.body.size = Self::SIZE;
        let across = (nx - 1) / 2 + 1;
        s.body.particles = [nx, across, across];
        s.kernel.h_over_dx = h_over_dx;
        s.time.courant = Some(0.5);
        s.time.end = 0.125 * 2.0 * std::f64::consts::PI / omega;
        let mut stresses = Vec::new();
        for d in 0..3 {
            for e in d..3 {
                let (coefficient, sines) = if d == e {
                    (lambda * trace + 2.0 * mu * a[d] * k[d], vec![])
                } else {
                    (-mu * (a[d] * k[e] + a[e] * k[d]), vec![d, e])
                };
                let formula = format!("{coefficient:?} * {}", Self::pattern(&sines));
                let key = Dim::<3>::STRESS[Dim::<3>::component(d, e)];
                stresses.push((key, Value::Formula(Formula::parse(&formula).unwrap())));
            }
        }
        s.initial = vec![InitialRegion::with(&stresses)];
        s.boundary = Face::all(3)
            .map(|face| FaceBoundary::whole(face, FaceCondition::Roller))
            .collect();
        s.output = Default::default();
        s
    }

    /// The relative L2 errors of the velocity at the end of the run with nx
    /// particles along x: over the body, and over its boundary particles
    /// alone (faces, edges and corners), where a boundary treatment of lower
    /// order would show first.
    fn errors(&self, nx: usize, h_over_dx: f64) -> [f64; 2] {
        let mut sim = Simulation::try_from(&self.scenario(nx, h_over_dx)).expect("valid body");
        sim.run(|_, _| {}).expect("stable");
        let (a, omega) = self.shape();
        let k = Self::wave_numbers();
        let t = sim.state().time;
        // (error, norm) over the body and over the boundary.
        let mut sums = [[0.0; 2]; 2];
        for (i, p) in sim.body().real.positions.iter().enumerate() {
            let w = sim.body().weights[i];
            let boundary = (0..3).any(|e| p[e].min(Self::SIZE[e] - p[e]) < 1e-9);
            for (d, amplitude) in a.iter().enumerate() {
                let shape: f64 = (0..3)
                    .map(|e| {
                        if e == d {
                            (k[e] * p[e]).sin()
                        } else {
                            (k[e] * p[e]).cos()
                        }
                    })
                    .product();
                let exact = -omega * (omega * t).sin() * amplitude * shape;
                let square = (sim.state().velocity()[d][i] - exact).powi(2);
                sums[0][0] += w * square;
                sums[0][1] += w * exact * exact;
                if boundary {
                    sums[1][0] += square;
                    sums[1][1] += exact * exact;
                }
            }
        }
        sums.map(|[error, norm]| (error / norm).sqrt())
    }
}

/// The standing P and S modes of a roller-bounded box converge at second
/// order at h/dx = 0.6 over the body and over its boundary particles alone
/// (faces, edges and corners), at C = 0.5 over nx = 21, 41, 81 (up to 81 x 41
/// x 41 particles). The error is taken an
/// eighth of a period in, where the phase error shows: at a quarter period
/// the velocity is at its peak, the phase error enters at fourth order and
/// the order measured depends on how far the last whole step overshoots.
#[test]
fn standing_modes_of_a_roller_bounded_box_converge_at_second_order() {
    for (mode, name) in [(BoxMode { p: true }, "P"), (BoxMode { p: false }, "S")] {
        let errors: Vec<[f64; 2]> = [21, 41, 81]
            .iter()
            .map(|&nx| mode.errors(nx, 0.6))
            .collect();
        for (part, where_) in ["body", "boundary"].iter().enumerate() {
            let e: Vec<f64> = errors.iter().map(|e| e[part]).collect();
            assert_second_order(&format!("{name} mode, {where_}"), &e);
            assert!(e[2] < 1e-2, "{name}, {where_}: {e:?}");
        }
    }
}

/// Prints the errors of both standing modes at h/dx = 1.0, where the
/// boundary particles fall behind (`docs/verification-3d.md`).
#[test]
#[ignore = "prints figures for the docs, about five minutes"]
fn print_standing_modes_of_a_box_at_h_over_dx_one() {
    for (mode, name) in [(BoxMode { p: true }, "P"), (BoxMode { p: false }, "S")] {
        for nx in [21, 41, 81, 161] {
            let [body, boundary] = mode.errors(nx, 1.0);
            println!("{name} mode, h/dx 1.0, nx {nx}: body {body:.3e}, boundary {boundary:.3e}");
        }
    }
}
