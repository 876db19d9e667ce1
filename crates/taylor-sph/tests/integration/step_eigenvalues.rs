//! The stability limit of small elastic bodies from the eigenvalues of one
//! step: the elastic Taylor-SPH step with homogeneous boundary conditions is
//! a linear map U^n -> U^{n+1} of the unknowns (vx, vy, σxx, σyy, σxy) at the
//! real particles, and the body is stable at a Courant number C when every
//! eigenvalue of that matrix lies in the unit disc. σzz and the strain are
//! carried but read by nothing, so they add eigenvalues 1 and are left out.
//!
//! The von Neumann analysis (`stability::plane_taylor_amplification`) covers
//! the interior; these matrices include the edges and corners, where free
//! corners lower the limit (`stability::free_corner_limit`, which this file
//! checks).

use faer::Mat;
use taylor_sph::boundary::{FaceBoundary, FaceCondition};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::geometry::Face;
use taylor_sph::problems::{plane_p_wave, solid_p_wave};
use taylor_sph::scenario::{Scenario, Stability};
use taylor_sph::{Checks, Simulation};

/// The stress components a step of D dimensions reads: in plane strain the
/// three in-plane ones (σzz, index 3, is passive), in 3D all six.
fn stresses_read(d: usize) -> Vec<usize> {
    if d == 2 {
        vec![0, 1, 2]
    } else {
        (0..6).collect()
    }
}

/// A square of `side` by `side` particles, 0.01 m apart, of the shipped
/// plane P wave's material with Poisson's ratio `nu`, at Courant number
/// `courant` and h/dx = `h_over_dx`, with the edges not named in `rollers`
/// free.
fn square(side: usize, nu: f64, courant: f64, h_over_dx: f64, rollers: &[Face]) -> Scenario<2> {
    small(plane_p_wave(), side, nu, courant, h_over_dx, rollers)
}

/// The cube of `side` particles along each axis of the same kind.
fn cube(side: usize, nu: f64, courant: f64, rollers: &[Face]) -> Scenario<3> {
    small(solid_p_wave(0), side, nu, courant, 0.6, rollers)
}

/// `s` made a box of `side` particles along each axis, 0.01 m apart, at rest,
/// with Poisson's ratio `nu`, Courant number `courant`, h/dx = `h_over_dx`,
/// and free faces but for `rollers`.
fn small<const D: usize>(
    mut s: Scenario<D>,
    side: usize,
    nu: f64,
    courant: f64,
    h_over_dx: f64,
    rollers: &[Face],
) -> Scenario<D> {
    s.kernel.h_over_dx = h_over_dx;
    s.body.size = [0.01 * (side - 1) as f64; D];
    s.body.particles = [side; D];
    s.initial.clear();
    s.output = Default::default();
    s.boundary = rollers
        .iter()
        .map(|&face| FaceBoundary::whole(face, FaceCondition::Roller))
        .collect();
    let taylor_sph::material::Material::Elastic(elastic) = &mut s.material else {
        panic!("the P waves are elastic");
    };
    elastic.poisson_ratio = Some(nu);
    s.time.courant = Some(courant);
    s
}

/// The matrix of one step of `scenario` (which must be elastic with
/// homogeneous boundary conditions), column by column: the step of the state
/// with one unknown at one particle set to 2^-20, divided by it (exactly: the
/// step is linear and powers of 2 scale without round-off), small so that the
/// runaway check, whose bound the scenario's load sets, lets it pass. The
/// unknowns are the D velocity components and [`stresses_read`]; rows and
/// columns are ordered particle-major, `unknowns * particle + unknown`.
fn step_matrix<const D: usize>(scenario: &Scenario<D>) -> Mat<f64>
where
    Dim<D>: Dimension<D>,
{
    let checks = Checks {
        stability: Stability::AllowUnstable,
        memory: None,
    };
    let sim = Simulation::build(scenario, &checks).expect("a valid body");
    let n = sim.state().len();
    let mut scheme = sim.scheme().clone();
    let stresses = stresses_read(D);
    let unknowns = D + stresses.len();
    let unit = (-20.0f64).exp2();
    let mut a = Mat::<f64>::zeros(unknowns * n, unknowns * n);
    for column in 0..unknowns * n {
        let (particle, unknown) = (column / unknowns, column % unknowns);
        let mut state = sim.state().clone();
        {
            let fields = state.fields_mut();
            if unknown < D {
                fields.velocity[unknown][particle] = unit;
            } else {
                fields.stress[stresses[unknown - D]][particle] = unit;
            }
        }
        scheme
            .step(&mut state)
            .expect("a linear step does not fail");
        for i in 0..n {
            for u in 0..unknowns {
                let value = if u < D {
                    state.velocity()[u][i]
                } else {
                    state.stress()[stresses[u - D]][i]
                };
                a[(unknowns * i + u, column)] = value / unit;
            }
        }
    }
    a
}

/// The largest modulus of the eigenvalues of one step of `scenario`.
fn spectral_radius<const D: usize>(scenario: &Scenario<D>) -> f64
where
    Dim<D>: Dimension<D>,
{
    step_matrix(scenario)
        .eigenvalues()
        .expect("the eigenvalues converge")
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

/// How far above 1 an eigenvalue's modulus may lie and still count as on the
/// unit circle. The step has eigenvalues of high multiplicity there: the
/// steady states at 1 (88 on the free square of 11 by 11, 114 with rollers on
/// three edges), and at C = 1 the exact waves of the 1D scheme along the
/// rollers. The computed eigenvalues of such a cluster of a non-normal matrix
/// are spread by round-off to the power 1/k for a block of size k: measured,
/// up to 6e-11 on the free square and 8e-6 with rollers, at every C in
/// [0.9, 1], with the cluster's mean within 7e-8 of 1. A mode that grows
/// leaves the circle faster: on the free square at ν = 0.45 the mode at -1
/// crosses it between C = 0.982 and 0.984 and has |z| - 1 = 5.5e-3 at 0.984,
/// so this tolerance moves the limit by under 1e-4, below the bisection's
/// 1/1024.
const ON_THE_CIRCLE: f64 = 1e-4;

/// The largest Courant number, to 1/1024 from 0.5 up to 1, at which the
/// square of `side` particles with Poisson's ratio `nu` and h/dx =
/// `h_over_dx` (edges other than `rollers` free) has no eigenvalue outside
/// the unit disc; bisected (9 halvings of 0.5), so 1 when the body is stable
/// at C = 1.
fn eigenvalue_limit(side: usize, nu: f64, h_over_dx: f64, rollers: &[Face]) -> f64 {
    let stable =
        |c: f64| spectral_radius(&square(side, nu, c, h_over_dx, rollers)) <= 1.0 + ON_THE_CIRCLE;
    taylor_sph::stability::bisect_limit(stable, [0.5, 1.0], 9)
}

/// The guard of `stability::free_corner_limit` holds on a free square of
/// 11 by 11 particles: at ν = 0.45 the step's eigenvalues stay in the unit
/// disc at the guard's C and leave it 1 % above; at ν = 0.3 the guard's C
/// is stable too. The interior alone would be stable up to C = 1, and so is
/// the same square with rollers on three edges (a free edge without a free
/// corner).
#[test]
fn the_eigenvalues_of_the_step_of_a_free_square_stay_in_the_unit_disc_at_the_guard() {
    let free = |nu: f64, c: f64| spectral_radius(&square(11, nu, c, 0.6, &[]));
    let guard = taylor_sph::stability::free_corner_limit(0.45, 11);
    assert!(free(0.45, guard) <= 1.0 + ON_THE_CIRCLE);
    let above = free(0.45, 1.01 * guard);
    assert!(above > 1.0 + 1e-3, "spectral radius {above}");
    assert!(free(0.3, taylor_sph::stability::free_corner_limit(0.3, 11)) <= 1.0 + ON_THE_CIRCLE);
    let rollers = [Face::LEFT, Face::RIGHT, Face::BOTTOM];
    assert!(spectral_radius(&square(11, 0.45, 1.0, 0.6, &rollers)) <= 1.0 + ON_THE_CIRCLE);
}

/// The boundary mode that no time step removes, as `stability::SlowGrowth`
/// describes it (ν = 0.3): a free square read by stencils wider than the
/// nearest neighbours grows at small and large C (by 3.8e-4 per step at
/// C = 0.9 on 11 by 11 at h/dx = 1), and the body's plan names it. With
/// nearest-neighbour stencils neither a free square nor the staircase of a
/// hole (radius 3.5 dx in a square of 15 by 15 with rollers outside) has it:
/// the hole's concave corners take the summation-by-parts weights of their
/// cells (`docs/theory.md`, section 4), and its eigenvalues lie on the unit
/// circle to the round-off of their clusters (measured: 3.4e-6 above it).
#[test]
fn free_edges_with_wide_stencils_grow_slowly_at_every_courant_number_and_holes_do_not() {
    use taylor_sph::geometry::Shape;
    use taylor_sph::stability::SlowGrowth;
    let growth = |s: &Scenario<2>| spectral_radius(s) - 1.0;
    let plan = |s: &Scenario<2>| {
        let checks = Checks {
            stability: Stability::AllowUnstable,
            memory: None,
        };
        *Simulation::build(s, &checks).unwrap().plan()
    };
    let wide = |c: f64| square(11, 0.3, c, 1.0, &[]);
    let small = growth(&wide(0.1));
    assert!(small > 3e-5 && small < 6e-5, "{small}");
    let large = growth(&wide(0.9));
    assert!(large > 3.3e-4 && large < 4.3e-4, "{large}");
    assert_eq!(
        plan(&wide(0.9)).slow_growth,
        Some(SlowGrowth::FreeEdgeWithWideStencils)
    );
    assert_eq!(plan(&square(11, 0.3, 0.9, 0.6, &[])).slow_growth, None);

    let rollers = [Face::LEFT, Face::RIGHT, Face::BOTTOM, Face::TOP];
    let mut holed = square(15, 0.3, 0.9, 0.6, &rollers);
    holed.body.remove = vec![Shape::Ball {
        centre: [0.07, 0.07],
        radius: 0.035,
    }];
    let hole = growth(&holed);
    assert!(hole < 1e-5, "{hole}");
    assert_eq!(plan(&holed).slow_growth, None);
    holed.kernel.h_over_dx = 1.0;
    assert_eq!(
        plan(&holed).slow_growth,
        Some(SlowGrowth::FreeEdgeWithWideStencils)
    );
}

/// The table of free-corner limits in `docs/plane-strain.md` and
/// `stability::FREE_CORNER_LIMITS`:
/// `cargo test --release -p taylor-sph --test integration print_free_corner_limits -- --ignored --nocapture`
/// (about ten minutes; the 21 by 21 squares take most of it).
#[test]
#[ignore = "prints the free-corner limits of docs/plane-strain.md (minutes)"]
fn print_free_corner_limits() {
    let nus = [0.0, 0.1, 0.2, 0.25, 0.3, 0.35, 0.3975, 0.45, 0.49];
    let row = |side: usize, rollers: &[Face]| -> String {
        let limits: Vec<String> = nus
            .iter()
            .map(|&nu| format!("{:.4}", eigenvalue_limit(side, nu, 0.6, rollers)))
            .collect();
        limits.join(" | ")
    };
    println!("nu: {nus:?}");
    for side in [2, 3, 4, 5, 7, 11, 15, 21] {
        println!("free square {side} by {side}: {}", row(side, &[]));
    }
    let rollers = [Face::LEFT, Face::RIGHT, Face::BOTTOM];
    println!(
        "11 by 11, top free, rollers elsewhere: {}",
        row(11, &rollers)
    );
}

/// The growth per step, max |z| - 1 over the eigenvalues z of the step, of
/// the bodies of the table in `docs/plane-strain.md` (ν = 0.3): free edges
/// with wider stencils, which carry a mode that grows at every Courant
/// number, and the staircase of a hole's faces, which does not;
/// `cargo test --release -p taylor-sph --test integration print_boundary_growth -- --ignored --nocapture`.
#[test]
#[ignore = "prints the boundary growth rates of docs/plane-strain.md (minutes)"]
fn print_boundary_growth() {
    use taylor_sph::geometry::Shape;
    let rollers = [Face::LEFT, Face::RIGHT, Face::BOTTOM, Face::TOP];
    let with_hole = |side: usize, radius: f64, c: f64, outer: &[Face]| {
        let mut s = square(side, 0.3, c, 0.6, outer);
        let centre = 0.005 * (side - 1) as f64;
        s.body.remove = vec![Shape::Ball {
            centre: [centre, centre],
            radius,
        }];
        s
    };
    type Case<'a> = (&'a str, Box<dyn Fn(f64) -> Scenario<2> + 'a>);
    let cases: Vec<Case> = vec![
        (
            "free 11 by 11, h/dx 0.6",
            Box::new(|c| square(11, 0.3, c, 0.6, &[])),
        ),
        (
            "free 11 by 11, h/dx 1.0",
            Box::new(|c| square(11, 0.3, c, 1.0, &[])),
        ),
        (
            "free 21 by 21, h/dx 1.0",
            Box::new(|c| square(21, 0.3, c, 1.0, &[])),
        ),
        (
            "free 11 by 11, h/dx 1.5",
            Box::new(|c| square(11, 0.3, c, 1.5, &[])),
        ),
        (
            "top free, rollers elsewhere, 11 by 11, h/dx 1.0",
            Box::new(|c| square(11, 0.3, c, 1.0, &rollers[..3])),
        ),
        (
            "rollers on every edge, 11 by 11, h/dx 1.0",
            Box::new(|c| square(11, 0.3, c, 1.0, &rollers)),
        ),
        (
            "15 by 15, hole r = 3.5 dx",
            Box::new(|c| with_hole(15, 0.035, c, &rollers)),
        ),
        (
            "15 by 15, hole r = 4.5 dx",
            Box::new(|c| with_hole(15, 0.045, c, &rollers)),
        ),
        (
            "21 by 21, hole r = 6.5 dx",
            Box::new(|c| with_hole(21, 0.065, c, &rollers)),
        ),
    ];
    let courants = [0.1, 0.3, 0.5, 0.7, 0.9, 1.0];
    println!("C: {courants:?}");
    for (name, scenario) in &cases {
        let rates: Vec<String> = courants
            .iter()
            .map(|&c| format!("{:.1e}", spectral_radius(&scenario(c)) - 1.0))
            .collect();
        println!("{name}: {}", rates.join(" | "));
    }
}

/// The largest Courant number, to 1/1024 from 0.5 up to 1, at which the
/// cube of `side` particles with Poisson's ratio `nu` (h/dx = 0.6, faces
/// other than `rollers` free) has no eigenvalue outside the unit disc.
fn cube_limit(side: usize, nu: f64, rollers: &[Face]) -> f64 {
    let stable = |c: f64| spectral_radius(&cube(side, nu, c, rollers)) <= 1.0 + ON_THE_CIRCLE;
    taylor_sph::stability::bisect_limit(stable, [0.5, 1.0], 9)
}

/// The free-corner limits of cubes, for the guard of a solid's free corners
/// (`stability::FREE_CORNER_LIMITS_3D`; on the cube of 3 by 3 by 3, faer's
/// eigenvalues do not converge in minutes, nor nalgebra's Schur form):
/// `cargo test --release -p taylor-sph --test integration print_free_corner_limits_3d -- --ignored --nocapture`.
#[test]
#[ignore = "prints the free-corner limits of cubes (minutes)"]
fn print_free_corner_limits_3d() {
    let nus = [0.0, 0.2, 0.3, 0.3975, 0.45, 0.49];
    println!("nu: {nus:?}");
    let sides: Vec<usize> = std::env::var("SIDES")
        .map(|s| s.split(',').map(|n| n.parse().unwrap()).collect())
        .unwrap_or_else(|_| vec![2]);
    for side in sides {
        let start = std::time::Instant::now();
        let limits: Vec<String> = nus
            .iter()
            .map(|&nu| format!("{:.4}", cube_limit(side, nu, &[])))
            .collect();
        println!(
            "free cube {side}: {} ({:.0?})",
            limits.join(" | "),
            start.elapsed()
        );
    }
}

/// The guard of `stability::FREE_CORNER_LIMITS_3D` holds on the free cube of
/// 2 by 2 by 2 particles: at every measured ν the step's eigenvalues stay in
/// the unit disc at the guard's C and leave it 1 % above (but at ν = 0,
/// whose limit is the interior's, 1). A corner of three free faces lowers
/// the limit below that of a free square of the same side.
#[test]
fn the_eigenvalues_of_the_step_of_a_free_cube_stay_in_the_unit_disc_at_the_guard() {
    use taylor_sph::stability::{free_corner_limit, FREE_CORNER_LIMITS_3D, FREE_CORNER_NU_3D};
    for (&nu, &guard) in FREE_CORNER_NU_3D.iter().zip(&FREE_CORNER_LIMITS_3D) {
        let radius = |c: f64| spectral_radius(&cube(2, nu, c, &[]));
        assert!(radius(guard) <= 1.0 + ON_THE_CIRCLE, "nu = {nu}");
        if guard < 1.0 {
            let above = radius(1.01 * guard);
            assert!(above > 1.0 + 1e-3, "nu = {nu}: spectral radius {above}");
            assert!(guard < free_corner_limit(nu, 2), "nu = {nu}");
        }
    }
}
