//! The elastic body in plane strain against the exact solutions of
//! `../shared/design/2d.md`.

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
