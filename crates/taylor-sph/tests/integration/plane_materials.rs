//! The inelastic models on a body in plane strain: homogeneous deformations
//! (design case 6), where every particle must equal one material point
//! integrated by the same two steps, and that point a fine integration of its
//! equations to second order in dt.

use taylor_sph::boundary::{FaceBoundary, FaceCondition, History};
use taylor_sph::dimension::{Dim, Dimension, Tensor};
use taylor_sph::formula::{Formula, Value};
use taylor_sph::geometry::Face;
use taylor_sph::initial::InitialRegion;
use taylor_sph::material::point::{step, step_with, PointState};
use taylor_sph::material::SourceIntegration;
use taylor_sph::material::{Material, Model, Perzyna, Point};
use taylor_sph::problems::section_4_3_material;
use taylor_sph::scenario::{BodySpec, KernelSpec, OutputSpec, Scenario, TimeSpec};
use taylor_sph::Simulation;

/// Section 4.3's material (E = 36 GPa, f0 = 10 MPa, H = -E/10, γ = 5 1/s,
/// exponential damage) with ν = 0.2, as the design page's prototype.
pub(crate) fn damage_material() -> Material {
    let mut m = section_4_3_material();
    m.viscoplastic.elastic.poisson_ratio = Some(0.2);
    Material::ViscoplasticDamage(m)
}

/// The same without damage and with the milder softening H = -E/100.
pub(crate) fn softening_material() -> Material {
    let Material::ViscoplasticDamage(m) = damage_material() else {
        unreachable!()
    };
    Material::Viscoplastic(Perzyna {
        hardening_modulus: -3.6e8,
        ..m.viscoplastic
    })
}

/// The time step of `scenario`.
fn scenario_dt(scenario: &Scenario<2>) -> f64 {
    Simulation::try_from(scenario)
        .expect("a valid body")
        .plan()
        .dt
}

/// `material` with fluidity `fluidity`: 1e4 1/s makes its relaxation time
/// (γ 3μ / f0 = 4.5e7 1/s) a hundredth of the bodies' time steps.
fn with_fluidity(material: Material, fluidity: f64) -> Material {
    let mut material = material;
    match &mut material {
        Material::Viscoplastic(m) => m.fluidity = fluidity,
        Material::ViscoplasticDamage(m) => m.viscoplastic.fluidity = fluidity,
        Material::Elastic(_) => {}
    }
    material
}

/// The softening material with the hardening H = +E/10 instead, and
/// fluidity `fluidity`.
pub(crate) fn hardening_material(fluidity: f64) -> Material {
    let Material::Viscoplastic(m) = softening_material() else {
        unreachable!()
    };
    Material::Viscoplastic(Perzyna {
        hardening_modulus: 3.6e9,
        fluidity,
        ..m
    })
}

/// The strain rate of the homogeneous deformations (1/s).
const RATE: f64 = 10.0;

/// A homogeneous deformation of a 0.1 m by 0.05 m body (11 by 6 particles).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Path {
    /// vx = -r x: rollers on the left, bottom and top, vx = -r Lx on the right.
    UniaxialStrain,
    /// vx = r y: the bottom fixed, the top moved at vx = r Ly, vy = 0 on the
    /// sides (their vx free of traction: σxx = 0 holds in simple shear).
    SimpleShear,
}

impl Path {
    fn grad_v(self) -> [[f64; 2]; 2] {
        match self {
            Path::UniaxialStrain => [[-RATE, 0.0], [0.0, 0.0]],
            Path::SimpleShear => [[0.0, RATE], [0.0, 0.0]],
        }
    }

    pub(crate) fn scenario(self, material: Material, courant: f64, end: f64) -> Scenario<2> {
        let (lx, ly) = (0.1, 0.05);
        let edge = FaceBoundary::whole;
        let constant = |value| Some(History::Constant { value });
        let (vx, boundary) = match self {
            Path::UniaxialStrain => (
                format!("-{RATE} * x"),
                vec![
                    edge(Face::LEFT, FaceCondition::Roller),
                    edge(Face::BOTTOM, FaceCondition::Roller),
                    edge(Face::TOP, FaceCondition::Roller),
                    edge(
                        Face::RIGHT,
                        FaceCondition::Velocity([constant(-RATE * lx), None]),
                    ),
                ],
            ),
            Path::SimpleShear => {
                let sides = FaceCondition::Velocity([None, constant(0.0)]);
                (
                    format!("{RATE} * y"),
                    vec![
                        edge(Face::BOTTOM, FaceCondition::Fixed),
                        edge(
                            Face::TOP,
                            FaceCondition::Velocity([constant(RATE * ly), constant(0.0)]),
                        ),
                        edge(Face::LEFT, sides.clone()),
                        edge(Face::RIGHT, sides),
                    ],
                )
            }
        };
        Scenario {
            name: None,
            scheme: Default::default(),
            body: BodySpec {
                size: [lx, ly],
                particles: [11, 6],
                remove: Vec::new(),
            },
            kernel: KernelSpec {
                h_over_dx: 0.6,
                interpolation: Default::default(),
                hourglass: 0.0,
            },
            material,
            time: TimeSpec {
                courant: Some(courant),
                dt: None,
                end,
                source: Default::default(),
            },
            initial: vec![InitialRegion::with(&[(
                "vx",
                Value::Formula(Formula::parse(&vx).expect("a formula")),
            )])],
            boundary,
            output: OutputSpec::default(),
            zone: Vec::new(),
            spelling: Default::default(),
        }
    }
}

/// The largest difference between a particle's field and the point's,
/// relative to the scale of that field.
fn worst(sim: &Simulation<2>, point: &PointState<2>, scales: (f64, f64)) -> (f64, f64, f64, usize) {
    let state = sim.state();
    let (mut stress, mut kappa, mut damage, mut failed) = (0.0f64, 0.0f64, 0.0f64, 0);
    for k in 0..state.len() {
        for c in 0..4 {
            stress = stress.max((state.stress()[c][k] - point.stress[c]).abs() / scales.0);
        }
        kappa = kappa.max((state.kappa()[k] - point.kappa).abs() / scales.1);
        damage = damage.max((state.damage()[k] - point.damage).abs());
        failed += usize::from(state.failed()[k] != point.failed);
    }
    (stress, kappa, damage, failed)
}

/// Runs `scenario` to its end beside one material point driven by `grad_v`
/// through the same steps: the largest differences of [`worst`] over the
/// steps (stress relative to f0 = 10 MPa, κ to the point's, at least 1e-6),
/// the point at its largest κ, and the point at the end.
fn follow(
    scenario: &Scenario<2>,
    grad_v: [[f64; 2]; 2],
) -> ((f64, f64, f64, usize), PointState<2>, PointState<2>) {
    let mut sim = Simulation::try_from(scenario).expect("a valid body");
    let dt = sim.plan().dt;
    let mut point = PointState::<2>::default();
    let (mut far, mut peak) = ((0.0f64, 0.0f64, 0.0f64, 0), point);
    for _ in 0..sim.plan().steps {
        sim.step().expect("a stable step");
        step(&scenario.material, &mut point, dt, |_| grad_v);
        let w = worst(&sim, &point, (1.0e7, point.kappa.max(1e-6)));
        far = (
            far.0.max(w.0),
            far.1.max(w.1),
            far.2.max(w.2),
            far.3.max(w.3),
        );
        if point.kappa > peak.kappa {
            peak = point;
        }
    }
    (far, peak, point)
}

/// Every particle of a body in homogeneous uniaxial strain or simple shear,
/// viscoplastic or damaging, through yield and softening and, with damage, to
/// failure, equals one material point integrated by the same two steps; the
/// same, hardening, with a fluidity that makes the source stiff (backward
/// Euler, eq. I1) throughout (1e4 1/s) or until hardening has raised f0 by a
/// third (120 1/s: dt is 1.3 relaxation times at C = 1 at yield, 0.66 at
/// C = 0.5). A softening material that stiff is unstable in homogeneous
/// deformation, as it should be: it localises, round-off its seed.
#[test]
fn a_body_in_homogeneous_deformation_equals_one_material_point_to_round_off() {
    for (path, material, end) in [
        (Path::UniaxialStrain, damage_material(), 2.5e-4),
        (Path::SimpleShear, damage_material(), 5.0e-4),
        (Path::UniaxialStrain, softening_material(), 2.5e-4),
        (Path::SimpleShear, softening_material(), 5.0e-4),
        (Path::UniaxialStrain, hardening_material(1e4), 2.5e-4),
        (Path::SimpleShear, hardening_material(1e4), 5.0e-4),
        (Path::SimpleShear, hardening_material(120.0), 5.0e-4),
    ] {
        for courant in [1.0, 0.5] {
            let scenario = path.scenario(material.clone(), courant, end);
            let (far, peak, point) = follow(&scenario, path.grad_v());
            println!(
                "{path:?} {} C = {courant}: stress {:.1e} f0, kappa {:.1e}, damage {:.1e}, \
                 {} particles failed otherwise; the point reached kappa {:.3e}, D {:.3}, failed {}",
                material_name(&material),
                far.0,
                far.1,
                far.2,
                far.3,
                peak.kappa,
                peak.damage,
                point.failed
            );
            // A few hundred steps of sums of a few terms: the particles and
            // the point round differently, by a few ulps per step.
            assert!(far.0 < 1e-10 && far.1 < 1e-10 && far.2 < 1e-10, "{far:?}");
            assert_eq!(far.3, 0, "every particle fails at the point's step");
            assert!(
                peak.kappa > 1e-3,
                "past yield and softening: {}",
                peak.kappa
            );
            if let Material::ViscoplasticDamage(_) = material {
                assert!(point.failed, "the damage path runs to failure");
            }
            let stiff = |kappa| material.stiff::<2>(kappa, scenario_dt(&scenario));
            if let Material::Viscoplastic(Perzyna {
                fluidity: 120.0, ..
            }) = material
            {
                assert_eq!(
                    (stiff(0.0), stiff(peak.kappa)),
                    (courant == 1.0, false),
                    "stiff at yield at C = 1, not once hardened"
                );
            }
        }
    }
}

pub(crate) fn material_name(m: &Material) -> &'static str {
    match m {
        Material::Elastic(_) => "elastic",
        Material::Viscoplastic(_) => "viscoplastic",
        Material::ViscoplasticDamage(_) => "viscoplastic-damage",
    }
}

/// The point's equations, σ̇ = (1 - D) C : ∇v + S, κ̇, D = D(κ), integrated by
/// RK4 from `start` in `steps` steps of constant ∇v to `t_end`: (σ, κ).
fn rk4(
    material: &Material,
    grad_v: [[f64; 2]; 2],
    start: &PointState<2>,
    t_end: f64,
    steps: usize,
) -> (Tensor<2>, f64) {
    let stiffness = material.elastic().stiffness::<2>();
    let rate = |stress: &Tensor<2>, kappa: f64| -> (Tensor<2>, f64) {
        let damage = material.damage(kappa);
        let r = material.rates::<2>(&Point {
            stress: *stress,
            kappa,
            damage,
        });
        let elastic = Dim::<2>::stress_rate(&stiffness, &grad_v);
        (
            std::array::from_fn(|c| (1.0 - damage) * elastic[c] + r.source[c]),
            r.kappa,
        )
    };
    let h = t_end / steps as f64;
    let (mut s, mut k) = (start.stress, start.kappa);
    let add = |s: &Tensor<2>, ds: &Tensor<2>, f: f64| -> Tensor<2> {
        std::array::from_fn(|c| s[c] + f * ds[c])
    };
    for _ in 0..steps {
        let (s1, k1) = rate(&s, k);
        let (s2, k2) = rate(&add(&s, &s1, h / 2.0), k + h / 2.0 * k1);
        let (s3, k3) = rate(&add(&s, &s2, h / 2.0), k + h / 2.0 * k2);
        let (s4, k4) = rate(&add(&s, &s3, h), k + h * k3);
        s = std::array::from_fn(|c| s[c] + h / 6.0 * (s1[c] + 2.0 * s2[c] + 2.0 * s3[c] + s4[c]));
        k += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    (s, k)
}

/// The errors in σ (relative to the reference's von Mises stress) and in κ
/// of the Taylor point from `start` to `end` in each of `steps`, against RK4.
fn point_errors(
    path: Path,
    material: &Material,
    start: PointState<2>,
    end: f64,
    steps: &[usize],
) -> Vec<(f64, f64)> {
    point_errors_with(
        path,
        material,
        start,
        end,
        steps,
        SourceIntegration::default(),
    )
}

/// [`point_errors`] with the source integrated as `source` says.
fn point_errors_with(
    path: Path,
    material: &Material,
    start: PointState<2>,
    end: f64,
    steps: &[usize],
    source: SourceIntegration,
) -> Vec<(f64, f64)> {
    let grad_v = path.grad_v();
    let (s_ref, k_ref) = rk4(material, grad_v, &start, end, 200_000);
    let errors = steps
        .iter()
        .map(|&steps| {
            let mut p = start;
            let dt = end / steps as f64;
            for _ in 0..steps {
                step_with(material, &mut p, dt, |_| grad_v, source);
            }
            let stress = (0..4).fold(0.0f64, |m, c| m.max((p.stress[c] - s_ref[c]).abs()));
            (
                stress / Dim::<2>::von_mises(&s_ref),
                (p.kappa - k_ref).abs() / k_ref,
            )
        })
        .collect();
    println!(
        "{path:?} {} from kappa {:.1e}: q {:.3e}, kappa {k_ref:.3e}, D {:.3}; errors {errors:?}",
        material_name(material),
        start.kappa,
        Dim::<2>::von_mises(&s_ref),
        material.damage(k_ref)
    );
    errors
}

/// The material point that the bodies equal converges on the point's
/// equations at second order in dt, through yield and softening, in uniaxial
/// strain and simple shear; with damage, from a point past the damage
/// threshold κ0 (at κ0 itself Ḋ jumps from 0 to α κ̇, and the step that holds
/// it is first order: see the next test).
#[test]
fn the_point_of_the_homogeneous_bodies_converges_at_second_order() {
    let damaged = PointState::<2> {
        kappa: 2.0e-4,
        damage: damage_material().damage(2.0e-4),
        ..Default::default()
    };
    for (path, material, start, end) in [
        (Path::UniaxialStrain, damage_material(), damaged, 1.2e-4),
        (Path::SimpleShear, damage_material(), damaged, 1.5e-4),
        (
            Path::UniaxialStrain,
            softening_material(),
            PointState::default(),
            2.5e-4,
        ),
        (
            Path::SimpleShear,
            softening_material(),
            PointState::default(),
            5.0e-4,
        ),
    ] {
        let errors = point_errors(path, &material, start, end, &[50, 100, 200, 400]);
        for pair in errors.windows(2) {
            for (coarse, fine) in [(pair[0].0, pair[1].0), (pair[0].1, pair[1].1)] {
                let order = (coarse / fine).log2();
                assert!(order > 1.8 && order < 2.3, "order {order}: {errors:?}");
            }
        }
    }
}

/// Backward Euler (eq. I1) is first order in dt: forced on the point of a
/// source that is not stiff, its error halves as dt does (9.1e-4 to 1.1e-4 in
/// σ from 50 to 400 steps), where `auto` keeps the explicit source and its
/// second order (3.2e-5 to 4.7e-7). On a stiff source (γ = 1e4 1/s, dt 28 to
/// 225 relaxation times) `auto` takes backward Euler at every step, which is
/// stable and follows the RK4 solution to 1.1e-11.
#[test]
fn the_implicit_source_is_first_order_and_stable_where_stiff() {
    let steps = [50, 100, 200, 400];
    for (material, end) in [
        (softening_material(), 2.5e-4),
        (with_fluidity(softening_material(), 1e4), 2.5e-4),
    ] {
        let implicit = point_errors_with(
            Path::UniaxialStrain,
            &material,
            PointState::default(),
            end,
            &steps,
            SourceIntegration::Implicit,
        );
        let auto = point_errors(
            Path::UniaxialStrain,
            &material,
            PointState::default(),
            end,
            &steps,
        );
        if implicit == auto {
            // Stiff at every step: backward Euler follows the slow solution
            // that RK4 resolves, to the reference's own accuracy.
            assert!(
                implicit.iter().all(|e| e.0 < 1e-10 && e.1 < 1e-10),
                "{implicit:?}"
            );
        } else {
            for pair in implicit.windows(2) {
                for (coarse, fine) in [(pair[0].0, pair[1].0), (pair[0].1, pair[1].1)] {
                    let order = (coarse / fine).log2();
                    assert!(order > 0.9 && order < 1.1, "order {order}: {implicit:?}");
                }
            }
            // Where not stiff, `auto` keeps the second-order explicit source.
            assert!(
                auto.iter().zip(&implicit).all(|(a, i)| a.0 < 0.05 * i.0),
                "{auto:?}"
            );
        }
    }
}

/// Across the damage threshold the source jumps (Ḋ from 0 to α κ̇), and the
/// error of the Taylor point is first order in dt, its constant set by where in
/// its step κ crosses κ0: the error times the number of steps stays bounded
/// (0.41 to 2.1 from 50 to 3200 steps) while the error falls from 1.4e-2 to
/// 4.0e-4.
#[test]
fn across_the_damage_threshold_the_point_is_first_order() {
    let steps = [50, 100, 200, 400, 800, 1600, 3200];
    let errors = point_errors(
        Path::UniaxialStrain,
        &damage_material(),
        PointState::default(),
        1.2e-4,
        &steps,
    );
    for (n, (stress, kappa)) in steps.iter().zip(&errors) {
        let n = *n as f64;
        assert!(stress * n < 2.5 && kappa * n < 1.5, "{n}: {errors:?}");
    }
    assert!(errors[6].0 < 5e-4, "{errors:?}");
}

/// The energy account's relative imbalance of `scenario` at `particles`, with
/// the run's last state.
fn run_plate(scenario: &Scenario<2>, particles: [usize; 2]) -> (f64, Simulation<2>) {
    let mut s = scenario.clone();
    s.body.particles = particles;
    let mut sim = Simulation::try_from(&s).expect("a valid body");
    let records = sim.run(|_, _| ()).expect("a bounded run");
    (records.energy.relative_imbalance, sim)
}

/// Section 4.3 in plane strain (`scenarios/damage_plate.toml`): every row is
/// the same problem to round-off; the fixed end, where the reflection doubles
/// the stress, fails first and a band across the whole plate fails there; the
/// run ends with finite fields and bounded velocities; and the energy
/// account's imbalance, which counts a failing particle's stored energy as
/// dissipated, shrinks as the particles are refined (8.1 %, 6.9 %, 4.6 % at
/// dx = 20, 10, 5 mm).
#[test]
fn the_damage_plate_fails_across_its_width_at_the_fixed_end_the_same_in_every_row() {
    let plate = taylor_sph::problems::damage_plate();
    let mut sim = Simulation::try_from(&plate).expect("a valid body");
    let records = sim.run(|_, _| ()).expect("a bounded run");
    let state = sim.state();
    let [nx, ny] = plate.body.particles;
    let (mut spread, mut speed) = (0.0f64, 0.0f64);
    for i in 0..nx {
        for j in 1..ny {
            let (a, b) = (i, i + nx * j);
            for c in 0..4 {
                spread = spread.max((state.stress()[c][a] - state.stress()[c][b]).abs() / 1e7);
            }
            spread = spread.max((state.velocity()[0][a] - state.velocity()[0][b]).abs());
            spread = spread.max((state.kappa()[a] - state.kappa()[b]).abs() / 1e-3);
            assert_eq!(state.failed()[a], state.failed()[b], "column {i}");
        }
    }
    for k in 0..state.len() {
        assert!(state.velocity()[0][k].is_finite() && state.stress()[0][k].is_finite());
        speed = speed.max(state.velocity()[0][k].hypot(state.velocity()[1][k]));
    }
    let failed: Vec<usize> = (0..nx).filter(|&i| state.failed()[i]).collect();
    let first = records.first_failure.expect("the end fails");
    println!(
        "rows differ by {spread:.1e}; |v| <= {speed:.3} m/s; columns {failed:?} failed, the first \
         at x = {} m, t = {:.4e} s; imbalance {:.3e}",
        first.position[0], first.t, records.energy.relative_imbalance
    );
    // 817 steps, through yield, damage and failure: the rows differ by
    // round-off only (6.1e-12 of 10 MPa, of 1 m/s and of 1e-3 measured).
    assert!(spread < 1e-10, "{spread:e}");
    assert!(speed < 3.0, "{speed}");
    assert_eq!(first.position[0], 2.0);
    // The reflection leaves x = L at L / c_p = 0.49 ms; the end fails after
    // the doubled stress has softened it (0.698 ms measured).
    assert!(first.t > 0.49e-3 && first.t < 0.8e-3, "{}", first.t);
    // The five columns next to x = L fail; so, later, do the first four at
    // x = 0, held at vx = 0 once the pulse ends, where the reflected wave
    // doubles again (and four near x = 1.56 m, where the waves cross).
    assert!(
        (nx - 5..nx).all(|i| failed.contains(&i)) && (0..4).all(|i| failed.contains(&i)),
        "{failed:?}"
    );
    let imbalances: Vec<f64> = [[101, 11], [201, 21], [401, 41]]
        .into_iter()
        .map(|p| run_plate(&plate, p).0)
        .collect();
    println!("imbalances {imbalances:?}");
    assert!(
        imbalances.windows(2).all(|w| w[1] < w[0]) && imbalances[2] < 0.05,
        "{imbalances:?}"
    );
}

/// The same plate without damage (`viscoplastic`, nothing fails): the energy
/// account closes to 1.1e-4 at dx = 20 mm and 3.3e-6 at 10 mm.
#[test]
fn a_viscoplastic_plate_closes_its_energy_account() {
    let mut plate = taylor_sph::problems::damage_plate();
    let Material::ViscoplasticDamage(m) = plate.material else {
        unreachable!()
    };
    plate.material = Material::Viscoplastic(m.viscoplastic);
    let (coarse, sim) = run_plate(&plate, [101, 11]);
    let (fine, _) = run_plate(&plate, [201, 21]);
    let kappa = sim.state().kappa().iter().fold(0.0f64, |a, &k| a.max(k));
    println!("imbalance {coarse:.3e} at dx = 20 mm, {fine:.3e} at 10 mm; peak kappa {kappa:.3e}");
    assert!(kappa > 1e-4, "the end flows: {kappa}");
    assert!(
        coarse.abs() < 2e-4 && fine.abs() < 1e-5,
        "{coarse:e} {fine:e}"
    );
}

/// A traction edge that flows and damages: the body in uniaxial strain with
/// its top edge under the normal traction σyy(t) of the material point (a
/// table through the point's σyy at every step) instead of a roller. The
/// traction rule then has to give ∂vy/∂y = 0 there, which it does only with
/// the source and the damage in it. The particles then follow the point within
/// 1.3e-3 of f0 at C = 1 (4.6e-3 at C = 0.5 with damage; without damage
/// 6.5e-4 and 1.7e-4, second order: what remains is the edge's centred stress
/// against the half-step one), and fail at its step. With the elastic rule
/// (the source and 1 - D left out) they were 0.14 and 0.38 of f0 away, not
/// converging with dt, and 22 particles failed at other steps.
#[test]
fn a_traction_edge_that_flows_keeps_the_body_homogeneous() {
    let mut without_damage = Vec::new();
    for (material, courant) in [
        (damage_material(), 1.0),
        (damage_material(), 0.5),
        (softening_material(), 1.0),
        (softening_material(), 0.5),
    ] {
        let mut scenario = Path::UniaxialStrain.scenario(material.clone(), courant, 2.5e-4);
        let sim = Simulation::try_from(&scenario).expect("a valid body");
        let (dt, steps) = (sim.plan().dt, sim.plan().steps);
        let mut point = PointState::<2>::default();
        let grad_v = Path::UniaxialStrain.grad_v();
        let (mut times, mut values) = (vec![0.0], vec![0.0]);
        for n in 1..=steps {
            step(&material, &mut point, dt, |_| grad_v);
            times.push(n as f64 * dt);
            values.push(point.stress[1]);
        }
        scenario.boundary[2].condition =
            FaceCondition::Traction([None, Some(History::Table { times, values })]);
        let (far, _, _) = follow(&scenario, grad_v);
        println!("{} at C = {courant}: {far:?}", material_name(&material));
        assert!(far.0 < 1e-2 && far.1 < 1e-3 && far.2 < 1e-3, "{far:?}");
        assert_eq!(far.3, 0, "every particle fails at the point's step");
        if let Material::Viscoplastic(_) = material {
            without_damage.push(far.0);
        }
    }
    assert!(
        without_damage[1] < without_damage[0] / 3.0,
        "{without_damage:?}"
    );
}
