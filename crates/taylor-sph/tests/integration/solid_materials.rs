//! The inelastic models on a body in 3D: homogeneous deformations, where every
//! particle of a box, faces, edges and corners included, must equal one
//! material point integrated by the same two steps.

use crate::plane_materials::{
    damage_material, hardening_material, material_name, softening_material,
};
use taylor_sph::boundary::{FaceBoundary, FaceCondition, History};
use taylor_sph::formula::{Formula, Value};
use taylor_sph::geometry::{Face, Side};
use taylor_sph::initial::InitialRegion;
use taylor_sph::material::point::{step, PointState};
use taylor_sph::material::Material;
use taylor_sph::problems::solid_p_wave;
use taylor_sph::scenario::{OutputSpec, Scenario};
use taylor_sph::Simulation;

/// The strain rate of the homogeneous deformations (1/s).
const RATE: f64 = 10.0;

/// The box: 0.1 m by 0.05 m by 0.05 m, 11 by 6 by 6 particles.
const SIZE: [f64; 3] = [0.1, 0.05, 0.05];

/// A homogeneous deformation of the box.
#[derive(Debug, Clone, Copy)]
enum Path {
    /// v_a = -r x_a along axis a: rollers on every face but the high one
    /// normal to a, which moves at v_a = -r L_a, free of shear traction.
    UniaxialStrain(usize),
    /// v_m = r x_n (m, n): the low face normal to n fixed, the high one moved
    /// at v_m = r L_n; the faces normal to m held in the other two directions,
    /// free along m (σ_mm = 0 holds in simple shear); rollers on the faces
    /// normal to the third axis (σ_tt, σ_tm and σ_tn are 0 there too).
    SimpleShear(usize, usize),
}

impl Path {
    /// ∇v, ∂v_d/∂x_e at [d][e].
    fn grad_v(self) -> [[f64; 3]; 3] {
        let mut g = [[0.0; 3]; 3];
        match self {
            Path::UniaxialStrain(a) => g[a][a] = -RATE,
            Path::SimpleShear(m, n) => g[m][n] = RATE,
        }
        g
    }

    fn scenario(self, material: Material, courant: f64, end: f64) -> Scenario<3> {
        let constant = |value| Some(History::Constant { value });
        let whole = FaceBoundary::whole;
        let names = ["x", "y", "z"];
        let (moving, formula, boundary) = match self {
            Path::UniaxialStrain(a) => {
                let mut faces: Vec<_> = Face::all(3)
                    .filter(|f| *f != Face::new(a, Side::High))
                    .map(|f| whole(f, FaceCondition::Roller))
                    .collect();
                let v =
                    std::array::from_fn(|d| (d == a).then(|| constant(-RATE * SIZE[a])).flatten());
                faces.push(whole(Face::new(a, Side::High), FaceCondition::Velocity(v)));
                (a, format!("-{RATE} * {}", names[a]), faces)
            }
            Path::SimpleShear(m, n) => {
                let t = 3 - m - n;
                let top =
                    std::array::from_fn(|d| constant(if d == m { RATE * SIZE[n] } else { 0.0 }));
                let held = std::array::from_fn(|d| (d != m).then(|| constant(0.0)).flatten());
                let mut faces = vec![
                    whole(Face::new(n, Side::Low), FaceCondition::Fixed),
                    whole(Face::new(n, Side::High), FaceCondition::Velocity(top)),
                ];
                for side in [Side::Low, Side::High] {
                    faces.push(whole(
                        Face::new(m, side),
                        FaceCondition::Velocity(held.clone()),
                    ));
                    faces.push(whole(Face::new(t, side), FaceCondition::Roller));
                }
                (m, format!("{RATE} * {}", names[n]), faces)
            }
        };
        let mut s = solid_p_wave(0);
        s.name = None;
        s.body.size = SIZE;
        s.body.particles = [11, 6, 6];
        s.material = material;
        s.time.courant = Some(courant);
        s.time.end = end;
        s.initial = vec![InitialRegion::with(&[(
            ["vx", "vy", "vz"][moving],
            Value::Formula(Formula::parse(&formula).expect("a formula")),
        )])];
        s.boundary = boundary;
        s.output = OutputSpec::default();
        s
    }
}

/// The largest differences over the steps between the particles' stress
/// (relative to f0 = 10 MPa), κ (relative to the point's, at least 1e-6) and
/// damage and the point's, with the number of particles whose failure
/// differs from the point's; the point at its largest κ, and at the end.
fn follow(
    scenario: &Scenario<3>,
    grad_v: [[f64; 3]; 3],
) -> ([f64; 3], usize, PointState<3>, PointState<3>) {
    let mut sim = Simulation::try_from(scenario).expect("a valid body");
    let dt = sim.plan().dt;
    let mut point = PointState::<3>::default();
    let (mut far, mut failed, mut peak) = ([0.0f64; 3], 0, point);
    for _ in 0..sim.plan().steps {
        sim.step().expect("a stable step");
        step(&scenario.material, &mut point, dt, |_| grad_v);
        let state = sim.state();
        let kappa_scale = point.kappa.max(1e-6);
        for k in 0..state.len() {
            for (c, s) in state.stress().iter().enumerate() {
                far[0] = far[0].max((s[k] - point.stress[c]).abs() / 1.0e7);
            }
            far[1] = far[1].max((state.kappa()[k] - point.kappa).abs() / kappa_scale);
            far[2] = far[2].max((state.damage()[k] - point.damage).abs());
        }
        failed = failed.max(
            state
                .failed()
                .iter()
                .filter(|f| **f != point.failed)
                .count(),
        );
        if point.kappa > peak.kappa {
            peak = point;
        }
    }
    (far, failed, peak, point)
}

/// Every particle of a box in homogeneous uniaxial strain (along x and along
/// z) or simple shear (in each of the three planes), viscoplastic or
/// damaging, through yield and softening and, with damage, to failure,
/// equals one material point in 3D integrated by the same two steps; the
/// same, hardening, with a fluidity that makes the source stiff (backward
/// Euler) throughout.
#[test]
fn a_box_in_homogeneous_deformation_equals_one_material_point_to_round_off() {
    let paths = [
        (Path::UniaxialStrain(0), 2.5e-4),
        (Path::UniaxialStrain(2), 2.5e-4),
        (Path::SimpleShear(0, 1), 5.0e-4),
        (Path::SimpleShear(1, 2), 5.0e-4),
        (Path::SimpleShear(2, 0), 5.0e-4),
    ];
    for material in [
        damage_material(),
        softening_material(),
        hardening_material(1e4),
    ] {
        for (path, end) in paths {
            for courant in [1.0, 0.5] {
                let scenario = path.scenario(material.clone(), courant, end);
                let (far, failed, peak, point) = follow(&scenario, path.grad_v());
                println!(
                    "{path:?} {} C = {courant}: stress {:.1e} f0, kappa {:.1e}, damage {:.1e}, \
                     {failed} particles failed otherwise; the point reached kappa {:.3e}, D {:.3}, failed {}",
                    material_name(&material),
                    far[0],
                    far[1],
                    far[2],
                    peak.kappa,
                    peak.damage,
                    point.failed
                );
                // As in plane strain: a few hundred steps of sums of a few
                // terms round differently by a few ulps per step.
                assert!(far.iter().all(|f| *f < 1e-10), "{path:?}: {far:?}");
                assert_eq!(failed, 0, "every particle fails at the point's step");
                assert!(peak.kappa > 1e-3, "past yield: {}", peak.kappa);
                if let Material::ViscoplasticDamage(_) = material {
                    assert!(point.failed, "the damage path runs to failure");
                }
            }
        }
    }
}

/// Uniaxial strain in 3D is the material point of plane strain: driven by
/// the same ∂vx/∂x through yield, softening and failure, the point in 3D and
/// the point in plane strain agree in σxx, σyy, σzz, κ and D at every step to
/// the bit (the same sums in the same order), and the shear stresses of 3D
/// stay zero.
#[test]
fn uniaxial_strain_in_3d_is_the_material_point_of_plane_strain() {
    use taylor_sph::dimension::{Dim, Dimension};
    for material in [
        damage_material(),
        softening_material(),
        hardening_material(1e4),
    ] {
        let (mut solid, mut plane) = (PointState::<3>::default(), PointState::<2>::default());
        let dt = 2.5e-7;
        let mut worst = [0.0f64; 3];
        for _ in 0..1000 {
            step(&material, &mut solid, dt, |_| {
                let mut g = [[0.0; 3]; 3];
                g[0][0] = -RATE;
                g
            });
            step(&material, &mut plane, dt, |_| [[-RATE, 0.0], [0.0, 0.0]]);
            for (c, name) in Dim::<3>::STRESS.iter().enumerate() {
                let other = Dim::<2>::STRESS.iter().position(|n| n == name);
                let expected = other.map_or(0.0, |o| plane.stress[o]);
                worst[0] = worst[0].max((solid.stress[c] - expected).abs() / 1.0e7);
            }
            worst[1] = worst[1].max((solid.kappa - plane.kappa).abs() / plane.kappa.max(1e-6));
            worst[2] = worst[2].max((solid.damage - plane.damage).abs());
            assert_eq!(solid.failed, plane.failed);
        }
        println!(
            "{}: {worst:?}, kappa {:.3e}",
            material_name(&material),
            plane.kappa
        );
        assert!(plane.kappa > 1e-3, "past yield: {}", plane.kappa);
        assert_eq!(worst, [0.0; 3], "to the bit");
    }
}
