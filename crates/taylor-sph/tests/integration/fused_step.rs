//! The scheme's step, fused over blocks and restricted to the points that are
//! not at rest, gives the bits of the library's reference step
//! (`scheme::reference_step`): every particle, one after the other, through
//! eq. 19, 23, 33 and 34 with the model called everywhere. In one dimension
//! and, the same code, in two.

use taylor_sph::boundary::{Condition, History, Region};
use taylor_sph::kernel::CubicBSpline;
use taylor_sph::material::SourceIntegration;
use taylor_sph::material::{Material, Model, Point, ViscoplasticDamage};
use taylor_sph::operators::{Interpolation, Stencils};
use taylor_sph::particles::{Body, ParticleSet};
use taylor_sph::problems::section_4_3_material;
use taylor_sph::scheme::{block_len, reference_step, Problem, TaylorScheme};
use taylor_sph::state::State;

/// The first field and particle where `a` and `b` differ, with both values.
fn first_difference<const D: usize>(a: &State<D>, b: &State<D>) -> Option<String> {
    let flags = |s: &State<D>| s.failed().iter().map(|&f| f64::from(u8::from(f))).collect();
    let fields = |s: &State<D>| -> Vec<(String, Vec<f64>)> {
        let mut f = Vec::new();
        for (c, x) in s.stress().iter().enumerate() {
            f.push((format!("stress[{c}]"), x.clone()));
        }
        for (c, x) in s.velocity().iter().enumerate() {
            f.push((format!("velocity[{c}]"), x.clone()));
        }
        for (c, x) in s.strain().iter().enumerate() {
            f.push((format!("strain[{c}]"), x.clone()));
        }
        f.push(("kappa".into(), s.kappa().to_vec()));
        f.push(("damage".into(), s.damage().to_vec()));
        f.push(("failed".into(), flags(s)));
        f
    };
    fields(a)
        .into_iter()
        .zip(fields(b))
        .find_map(|((name, x), (_, y))| {
            x.iter()
                .zip(&y)
                .position(|(p, q)| p.to_bits() != q.to_bits())
                .map(|i| format!("{name}[{i}]: {} against {}", x[i], y[i]))
        })
}

/// A bar of `n` real particles over 2 m, uniform or with its interior real
/// particles moved by up to a fifth of dx (the virtual ones at the midpoints).
fn bar(n: usize, jitter: bool) -> Body<1> {
    let mut bar = Body::bar(2.0, n);
    if jitter {
        let dx = bar.spacing;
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

/// A body's problem and stencils: the fused scheme and what the reference
/// step reads.
struct Setup<const D: usize>
where
    taylor_sph::dimension::Dim<D>: taylor_sph::dimension::Dimension<D>,
{
    rv: Stencils<D>,
    vr: Stencils<D>,
    problem: Problem<D>,
    scheme: TaylorScheme<D>,
}

fn setup<const D: usize>(
    material: Material,
    body: &Body<D>,
    regions: &[Region<D>],
    (h_over_dx, courant): (f64, f64),
) -> Setup<D>
where
    taylor_sph::dimension::Dim<D>: taylor_sph::dimension::Dimension<D>,
{
    let h = h_over_dx * body.spacing;
    let build = |t: &ParticleSet<D>, s: &ParticleSet<D>| {
        Stencils::build(t, s, CubicBSpline, h, Interpolation::Shepard).unwrap()
    };
    let rv = build(&body.virtual_, &body.real);
    let vr = build(&body.real, &body.virtual_);
    let dt = courant * body.spacing / material.wave_speed();
    let prescribed = regions.iter().flat_map(|r| r.prescribed()).collect();
    let problem = Problem::new(
        dt,
        material,
        prescribed,
        body.real.positions.clone(),
        (1e12, 1e6),
    );
    let scheme = TaylorScheme::new(problem.clone(), (rv.clone(), vr.clone()));
    Setup {
        rv,
        vr,
        problem,
        scheme,
    }
}

/// A fixed end: no velocity.
fn fixed() -> Condition {
    Condition::Velocity(History::zero())
}

/// A free end: no stress.
fn free() -> Condition {
    Condition::Stress(History::zero())
}

/// The two ends of a bar of `n` particles.
fn ends(n: usize, (left, right): (Condition, Condition)) -> Vec<Region<1>> {
    [(left, 0, -1.0, "left"), (right, n - 1, 1.0, "right")]
        .map(|(b, i, outward, key)| Region {
            key: key.into(),
            particles: vec![i],
            weights: vec![1.0],
            axis: 0,
            outward,
            conditions: [b],
        })
        .to_vec()
}

/// Steps `state` `steps` times with the fused scheme and checks every step
/// against the reference step; returns the particles that failed.
fn compare<const D: usize>(
    setup: &mut Setup<D>,
    state: &mut State<D>,
    steps: usize,
    what: &str,
) -> usize
where
    taylor_sph::dimension::Dim<D>: taylor_sph::dimension::Dimension<D>,
{
    let mut failed = 0;
    for step in 0..steps {
        let expected = reference_step(&setup.problem, (&setup.rv, &setup.vr), state);
        failed += setup.scheme.step(state).unwrap().failed.len();
        assert_eq!(
            first_difference(state, &expected),
            None,
            "{what}: step {step}"
        );
        assert_eq!((state.step, state.time), (expected.step, expected.time));
    }
    failed
}

/// Blocks of 1024 real particles, a band that flows, damages and fails across
/// the first block boundary, a second band in the last block, the rest at
/// rest or elastic, fixed ends and free ones: step after step the two steps agree.
#[test]
fn the_fused_step_equals_the_reference_step_over_blocks_and_on_irregular_bars() {
    let mut m = section_4_3_material();
    m.viscoplastic.fluidity = 500.0;
    let cases = [
        (2601, false, 0.6, (fixed(), fixed())),
        (2601, false, 1.3, (fixed(), free())),
        (1501, true, 1.3, (free(), fixed())),
    ];
    for (n, jitter, h_over_dx, ends_of) in cases {
        let body = bar(n, jitter);
        let regions = ends(n, ends_of);
        let mut setup = setup(
            Material::ViscoplasticDamage(m),
            &body,
            &regions,
            (h_over_dx, 0.5),
        );
        let mut state = State::<1>::zeros(n);
        let f = state.fields_mut();
        for (i, p) in body.real.positions.iter().enumerate() {
            // Beyond the yield stress of 10 MPa on 1000..1100 and on the last
            // eighty particles, a tension of 8 MPa and a velocity pulse elsewhere.
            let band = (1000..1100).contains(&i) || i >= n - 80;
            f.stress[0][i] = if band {
                2.5e7
            } else {
                8.0e6 * (3.0 * p[0]).sin()
            };
            f.velocity[0][i] = if (400..500).contains(&i) { 0.5 } else { 0.0 };
        }
        f.velocity[0][0] = 0.0;
        f.velocity[0][n - 1] = 0.0;
        let what = format!("N = {n}, jitter {jitter}, h/dx = {h_over_dx}");
        let failed = compare(&mut setup, &mut state, 60, &what);
        assert!(failed > 0, "{what}: some particles fail");
        assert!(
            state.kappa()[1100..n - 80].contains(&0.0),
            "some never flow"
        );
    }
}

/// Stiff sources (backward Euler, eq. I1): with `auto` a band whose points
/// turn stiff as they soften (dt/relaxation time from 0.72 at the initial
/// yield stress) and one stiff from the start, and with `implicit` every
/// point that flows, in a bar over blocks and in a body: the fused step takes
/// the reference step's backward Euler at the same points, to the bit.
#[test]
fn stiff_sources_take_the_reference_steps() {
    let n = 2601;
    let body = bar(n, false);
    let regions = ends(n, (fixed(), free()));
    for (fluidity, source) in [
        (2e3, SourceIntegration::Auto),
        (1e6, SourceIntegration::Auto),
        (500.0, SourceIntegration::Implicit),
    ] {
        let mut m = section_4_3_material();
        m.viscoplastic.fluidity = fluidity;
        let material = Material::ViscoplasticDamage(m);
        let mut setup = setup(material.clone(), &body, &regions, (0.6, 0.5));
        setup.problem.source = source;
        setup.scheme =
            TaylorScheme::new(setup.problem.clone(), (setup.rv.clone(), setup.vr.clone()));
        let mut state = State::<1>::zeros(n);
        let f = state.fields_mut();
        for (i, p) in body.real.positions.iter().enumerate() {
            let band = (1000..1100).contains(&i);
            f.stress[0][i] = if band {
                2.5e7
            } else {
                8.0e6 * (3.0 * p[0]).sin()
            };
        }
        let what = format!("fluidity {fluidity}, {source:?}");
        compare(&mut setup, &mut state, 40, &what);
        let dt = setup.problem.dt;
        let stiff = (0..n)
            .filter(|&i| material.stiff::<1>(state.kappa()[i], source.horizon(dt)))
            .count();
        assert!(stiff > 0, "{what}: {stiff} stiff points");
        assert!(
            state.kappa()[1000] > 0.0 && state.kappa()[2000] == 0.0,
            "{what}"
        );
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
        let body = bar(n, false);
        let regions = ends(n, (fixed(), fixed()));
        let mut setup = setup(
            Material::ViscoplasticDamage(m),
            &body,
            &regions,
            (h_over_dx, 0.5),
        );
        let mut state = State::<1>::zeros(n);
        let f = state.fields_mut();
        // The first block (real particles 0..1024): a damaged band that flows.
        for i in 960..1010 {
            f.stress[0][i] = 1.2e7;
            f.kappa[i] = 3e-4;
            f.damage[i] = Model::damage(&m, 3e-4);
        }
        // The second block: at rest, 0.5 MPa below the yield stress, with a
        // velocity step of 1 m/s that lifts the stress at the half step by about
        // 2 MPa, 1024 places after the band.
        for i in 1980..2050 {
            f.stress[0][i] = 9.5e6;
        }
        for i in 2000..2030 {
            f.velocity[0][i] = 1.0;
        }
        let rest = |i: usize| m.at_rest(&state.point(i));
        assert!(
            (1980..2050).all(rest),
            "the second block's points are at rest at t^0"
        );
        compare(&mut setup, &mut state, 1, &format!("h/dx = {h_over_dx}"));
        assert!(
            state.kappa()[1990..2040].iter().any(|&k| k > 0.0),
            "h/dx = {h_over_dx}: the second block's points start to flow"
        );
        assert!(
            state.damage()[1980..2050].iter().all(|&d| d == 0.0),
            "h/dx = {h_over_dx}: and take no damage"
        );
    }
}

/// A plane-strain lattice of `nx` by `ny` real particles 1 cm apart, the
/// virtual ones at the centres of its cells.
fn lattice(nx: usize, ny: usize) -> Body<2> {
    let dx = 0.01;
    Body {
        weights: vec![dx * dx; nx * ny],
        real: ParticleSet::<2>::lattice([0.0, 0.0], dx, [nx, ny]),
        virtual_: ParticleSet::<2>::lattice([0.5 * dx, 0.5 * dx], dx, [nx - 1, ny - 1]),
        spacing: dx,
    }
}

/// The left edge of [`lattice`], fixed.
fn fixed_left(nx: usize, ny: usize) -> Region<2> {
    let left: Vec<usize> = (0..ny).map(|j| j * nx).collect();
    Region::<2> {
        key: "left".into(),
        weights: vec![0.01; left.len()],
        particles: left,
        axis: 0,
        outward: -1.0,
        conditions: [fixed(), fixed()],
    }
}

/// The same kernel in two dimensions: a plane-strain lattice of two blocks
/// (the second a quarter of the first), a band that flows and damages, its
/// edges free of conditions (the corrected one-sided stencils) and its left
/// edge fixed.
#[test]
fn in_two_dimensions_the_fused_step_equals_the_reference_step() {
    let (nx, ny) = (80usize, block_len::<2>([0, 0]) * 5 / 4 / 80);
    assert_eq!(
        nx * ny,
        block_len::<2>([0, 0]) * 5 / 4,
        "a block and a quarter"
    );
    let (body, fixed) = (lattice(nx, ny), fixed_left(nx, ny));
    for (fluidity, source) in [
        (500.0, SourceIntegration::Explicit),
        (100.0, SourceIntegration::Auto),
        (500.0, SourceIntegration::Implicit),
    ] {
        plane_body_takes_the_reference_steps(&body, &fixed, (nx, ny), fluidity, source);
    }
}

fn plane_body_takes_the_reference_steps(
    body: &Body<2>,
    fixed: &Region<2>,
    (nx, ny): (usize, usize),
    fluidity: f64,
    source: SourceIntegration,
) {
    let mut m: ViscoplasticDamage = section_4_3_material();
    m.viscoplastic.fluidity = fluidity;
    m.viscoplastic.elastic.poisson_ratio = Some(0.25);
    let mut setup = setup(
        Material::ViscoplasticDamage(m),
        body,
        std::slice::from_ref(fixed),
        (1.1, 0.5),
    );
    setup.problem.source = source;
    setup.scheme = TaylorScheme::new(setup.problem.clone(), (setup.rv.clone(), setup.vr.clone()));
    let mut state = State::<2>::zeros(nx * ny);
    let f = state.fields_mut();
    for (i, p) in body.real.positions.iter().enumerate() {
        let band = (p[0] - 0.2 - p[1]).abs() < 0.03;
        f.stress[0][i] = if band {
            -3.0e7
        } else {
            4.0e6 * (20.0 * p[1]).sin()
        };
        f.stress[1][i] = if band { -5.0e6 } else { 0.0 };
        f.stress[2][i] = 2.0e6 * (15.0 * p[0]).cos();
        f.velocity[1][i] = if p[0] > 0.3 { 0.4 } else { 0.0 };
    }
    compare(
        &mut setup,
        &mut state,
        20,
        &format!("plane strain, {source:?}"),
    );
    let flowing = state.kappa().iter().filter(|&&k| k > 0.0).count();
    assert!(
        flowing > 50 && flowing < nx * ny - 50,
        "{flowing} points flow"
    );
    assert!(state.damage().iter().any(|&d| d > 0.0), "some damage");
    let point = state.point(0);
    let _: &Point<2> = &point;
}

/// Blocks whose κ is +0 wherever they read (pristine) take their quiet steps
/// with κ the constant 0, and, where a point of one starts to flow at the half
/// step, the general passes from the gathered κ, not the κ another block left
/// in the scratch. A lattice of three blocks (32 rows each): in the first a
/// damaged band that flows, in the second, 0.5 MPa below the yield stress, a
/// band moving at 1 m/s, the third at rest: step after step the reference
/// step's bits.
#[test]
fn in_two_dimensions_a_pristine_block_that_starts_to_flow_takes_the_reference_steps() {
    let (nx, ny) = (block_len::<2>([0, 0]) / 32, 96usize);
    let (body, fixed) = (lattice(nx, ny), fixed_left(nx, ny));
    let mut m: ViscoplasticDamage = section_4_3_material();
    m.viscoplastic.fluidity = 500.0;
    m.viscoplastic.elastic.poisson_ratio = Some(0.25);
    let material = Material::ViscoplasticDamage(m);
    let mut setup = setup(material, &body, std::slice::from_ref(&fixed), (1.0, 0.5));
    let mut state = State::<2>::zeros(nx * ny);
    let middle = block_len::<2>([0, 0])..2 * block_len::<2>([0, 0]);
    let f = state.fields_mut();
    for i in 10 * nx..14 * nx {
        f.stress[0][i] = 1.2e7;
        f.kappa[i] = 3e-4;
        f.damage[i] = Model::damage(&m, 3e-4);
    }
    for i in middle.clone() {
        f.stress[0][i] = 9.5e6;
        let x = body.real.positions[i][0];
        if (0.1..0.2).contains(&x) {
            f.velocity[0][i] = 1.0;
        }
    }
    let rest = |state: &State<2>, i: usize| m.at_rest(&state.point(i));
    assert!(
        (16 * nx..nx * ny).all(|i| rest(&state, i)),
        "the second and third blocks' points are at rest at t^0"
    );
    compare(&mut setup, &mut state, 12, "a pristine block");
    let flowing = |range: std::ops::Range<usize>| range.filter(|&i| state.kappa()[i] > 0.0).count();
    assert!(
        flowing(middle) > 10,
        "the middle block's points start to flow"
    );
    assert_eq!(flowing(80 * nx..nx * ny), 0, "far from it none does");
}

/// A pristine block leaves its κ, D and failed unwritten where the arrays of
/// the new state hold them already, which the scheme's flags of the state
/// before tell; an edit of the fields makes them be found again. A body at
/// rest whose middle block holds κ > 0, stepped, then κ set to 0 there: the
/// next step must write the +0s over the κ its arrays held two steps back.
#[test]
fn a_block_made_pristine_by_an_edit_takes_the_reference_steps() {
    let (nx, ny) = (block_len::<2>([0, 0]) / 32, 96usize);
    let body = lattice(nx, ny);
    let mut m: ViscoplasticDamage = section_4_3_material();
    m.viscoplastic.elastic.poisson_ratio = Some(0.25);
    let mut setup = setup(Material::ViscoplasticDamage(m), &body, &[], (1.0, 0.5));
    let mut state = State::<2>::zeros(nx * ny);
    let middle = block_len::<2>([0, 0])..2 * block_len::<2>([0, 0]);
    let f = state.fields_mut();
    for i in middle.clone() {
        f.kappa[i] = 1e-5;
        f.stress[0][i] = 2.0e6;
    }
    assert!(
        (0..nx * ny).all(|i| m.at_rest(&state.point(i))),
        "every point is at rest"
    );
    compare(&mut setup, &mut state, 3, "κ > 0 in the middle block");
    state.fields_mut().kappa[middle.clone()].fill(0.0);
    compare(&mut setup, &mut state, 4, "κ set to 0");
    assert!(state.kappa().iter().all(|&k| k.to_bits() == 0), "κ is +0");
}

/// A body of every edge condition (a velocity edge, a traction pulse on a
/// segment, a roller, a free edge and its corners), built as a scenario is,
/// whole and with a hole and a notch cut out: the traction edges' normal
/// gradients from the rates of their tractions, over blocks of the fused
/// step, give the reference step's bits.
#[test]
fn a_body_with_traction_edges_takes_the_reference_steps() {
    use taylor_sph::geometry::Shape;
    let cutouts = vec![
        Shape::Ball {
            centre: [0.35, 0.22],
            radius: 0.06,
        },
        Shape::Box([[0.1, 0.14], [0.0, 0.1]]),
    ];
    for remove in [Vec::new(), cutouts] {
        body_with_traction_edges_takes_the_reference_steps(remove);
    }
}

fn body_with_traction_edges_takes_the_reference_steps(remove: Vec<taylor_sph::geometry::Shape<2>>) {
    use taylor_sph::boundary::{FaceBoundary, FaceCondition};
    use taylor_sph::formula::{Formula, Value};
    use taylor_sph::geometry::Face;
    use taylor_sph::initial::InitialRegion;
    use taylor_sph::scheme::Scheme;
    use taylor_sph::Simulation;
    let mut s = taylor_sph::problems::plane_p_wave();
    s.body.size = [0.6, 0.4];
    s.body.particles = [61, 41];
    s.body.remove = remove;
    s.output.probes = vec![[0.3, 0.1]];
    s.time.courant = Some(0.9);
    s.boundary = vec![
        FaceBoundary {
            face: Face::TOP,
            patch: Some([[0.1, 0.3], [0.0, 0.0]]),
            condition: FaceCondition::Traction([
                Some(History::Constant { value: 3.0e4 }),
                Some(History::Pulse {
                    amplitude: -1.0e5,
                    duration: 2.0e-4,
                }),
            ]),
        },
        FaceBoundary::whole(
            Face::LEFT,
            FaceCondition::Velocity([Some(History::Constant { value: 0.2 }), None]),
        ),
        FaceBoundary::whole(Face::BOTTOM, FaceCondition::Roller),
    ];
    let formula = |f: &str| Value::Formula(Formula::parse(f).unwrap());
    let mut swirl = InitialRegion::zero(4);
    swirl.velocity[1] = formula("0.1 * sin(9 * x) * cos(7 * y)");
    swirl.stress[2] = formula("2e4 * cos(11 * x + 3 * y)");
    s.initial = vec![swirl];
    let mut sim = Simulation::try_from(&s).expect("a valid body");
    let Scheme::Taylor(scheme) = sim.scheme().clone() else {
        panic!("the Taylor scheme");
    };
    assert!(scheme.problem().traction_rates);
    let stencils = (scheme.real_to_virtual(), scheme.virtual_to_real());
    for step in 0..25 {
        let expected = reference_step(scheme.problem(), stencils, sim.state());
        sim.step().expect("stable");
        assert_eq!(
            first_difference(sim.state(), &expected),
            None,
            "step {step}, {} cut-outs",
            s.body.remove.len()
        );
    }
}

/// Steps the simulation of `s` `steps` times, each step against the
/// reference step from the same state; returns the particles that failed
/// and the largest κ reached.
fn compare_built<const D: usize>(s: &taylor_sph::Scenario<D>, steps: usize) -> (usize, f64)
where
    taylor_sph::dimension::Dim<D>: taylor_sph::dimension::Dimension<D>,
{
    use taylor_sph::scheme::Scheme;
    let mut sim = taylor_sph::Simulation::try_from(s).expect("a valid body");
    let Scheme::Taylor(scheme) = sim.scheme().clone() else {
        panic!("the Taylor scheme");
    };
    let stencils = (scheme.real_to_virtual(), scheme.virtual_to_real());
    let mut failed = 0;
    for step in 0..steps {
        let expected = reference_step(scheme.problem(), stencils, sim.state());
        failed += sim.step().expect("stable").len();
        assert_eq!(
            first_difference(sim.state(), &expected),
            None,
            "{:?}: step {step}",
            s.name
        );
    }
    let kappa = sim.state().kappa().iter().fold(0.0, |m: f64, &k| m.max(k));
    (failed, kappa)
}

/// The whole scheme in one body of each dimension, built as a scenario is:
/// a damaging material past its yield stress in a band, a weak zone of other
/// inelastic keys, traction boundaries (a stress end of a bar; a traction
/// pulse with shear on a patch of a plate's top, whose normal gradients take
/// the rates less the source and the change of stiffness, over 1 - D), free
/// faces and a moving one, past yield, softening and failure: the fused step
/// gives the reference step's bits at every step.
#[test]
fn an_inelastic_body_with_traction_faces_and_a_weak_zone_takes_the_reference_steps() {
    use taylor_sph::boundary::{FaceBoundary, FaceCondition};
    use taylor_sph::formula::Value;
    use taylor_sph::geometry::{Face, Shape};
    use taylor_sph::initial::InitialRegion;
    use taylor_sph::material::{ZoneSpec, ZoneValues};
    let mut m = section_4_3_material();
    m.viscoplastic.fluidity = 400.0;
    fn weak<const D: usize>(shape: Shape<D>) -> ZoneSpec<D> {
        ZoneSpec {
            shape,
            values: ZoneValues {
                yield_stress: Some(6.0e6),
                damage_alpha: Some(8000.0),
                ..Default::default()
            },
        }
    }
    // A bar of three blocks: a band at 25 MPa across the first block edge,
    // a weak zone within it, pulled at its right end.
    let mut bar = taylor_sph::problems::damage_bar();
    bar.material = Material::ViscoplasticDamage(m);
    bar.body.particles = [2601];
    bar.initial = vec![taylor_sph::problems::interval(0.7, 0.9, 0.0, 2.5e7)];
    bar.zone = vec![weak(Shape::Box([[0.8, 0.85]]))];
    bar.boundary[1].condition = FaceCondition::Traction([Some(History::Pulse {
        amplitude: 9.0e6,
        duration: 1.0e-4,
    })]);
    bar.output = Default::default();
    let (failed, kappa) = compare_built(&bar, 80);
    assert!(
        failed > 0 && kappa > 1e-3,
        "the bar fails: {failed}, κ {kappa}"
    );
    // A plate of two blocks (81 by 61), ν = 0.25.
    m.viscoplastic.elastic.poisson_ratio = Some(0.25);
    let mut plate = taylor_sph::problems::plane_p_wave();
    plate.name = Some("plate".into());
    plate.material = Material::ViscoplasticDamage(m);
    plate.body.size = [0.8, 0.6];
    plate.body.particles = [81, 61];
    plate.time.courant = Some(0.9);
    plate.output = Default::default();
    let mut band = InitialRegion::with(&[("sxx", Value::Number(-2.4e7))]);
    band.region = Some([[0.2, 0.6], [0.35, 0.45]]);
    plate.initial = vec![band];
    plate.zone = vec![weak(Shape::Ball {
        centre: [0.4, 0.4],
        radius: 0.03,
    })];
    plate.boundary = vec![
        FaceBoundary {
            face: Face::TOP,
            patch: Some([[0.3, 0.5], [0.0, 0.0]]),
            condition: FaceCondition::Traction([
                Some(History::Constant { value: 3.0e6 }),
                Some(History::Pulse {
                    amplitude: -1.5e7,
                    duration: 2.0e-4,
                }),
            ]),
        },
        FaceBoundary::whole(
            Face::LEFT,
            FaceCondition::Velocity([Some(History::Constant { value: 0.5 }), None]),
        ),
        FaceBoundary::whole(Face::BOTTOM, FaceCondition::Roller),
    ];
    let (failed, kappa) = compare_built(&plate, 60);
    assert!(
        failed > 0 && kappa > 1e-3,
        "the plate fails: {failed}, κ {kappa}"
    );
}
