//! Bodies in 3D (`../shared/design/3d.md`): D = 3 of the code that runs the
//! bar and plane strain.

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
