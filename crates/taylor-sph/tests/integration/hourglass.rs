//! The hourglass mode of nearest-neighbour stencils. At h/dx < 0.75 a
//! virtual particle reads the 2^D real particles at the corners of its cell,
//! with equal weights: its interpolated value is their mean and its gradient
//! along an axis the difference of the means of the two faces of the cell
//! across it. A field that alternates in sign from each real particle to the
//! next along every axis, (-1)^(i + j (+ k)), has mean zero and equal face
//! means on every cell, so no virtual particle sees it: a velocity of that
//! pattern makes no strain rate and no force, and a step leaves it as it
//! is. It is a steady state of the step (an eigenvalue 1), which no stress
//! resists: what pushes it, however little, it accumulates. About a cell's
//! centre the pattern is odd across each of the cell's mid-planes, so every
//! stencil symmetric about the centre misses it, however wide: only the
//! one-sided stencils of boundaries can push it or feel it.

use taylor_sph::boundary::{FaceBoundary, FaceCondition, History};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::geometry::Face;
use taylor_sph::problems::{plane_p_wave, solid_p_wave};
use taylor_sph::scenario::Scenario;
use taylor_sph::state::State;
use taylor_sph::Simulation;

/// A box of 9 particles along each axis, 0.01 m apart, of the shipped P
/// waves' material at C = 0.9 and `h_over_dx`, on which a velocity along y
/// is free everywhere: faces normal to y hold vx = 0 (and vz = 0) and are
/// free of σyy; the others are rollers, which leave the tangential vy free.
fn box_free_along_y<const D: usize>(mut s: Scenario<D>, h_over_dx: f64) -> Scenario<D> {
    s.kernel.h_over_dx = h_over_dx;
    s.body.size = [0.08; D];
    s.body.particles = [9; D];
    s.initial.clear();
    s.output = Default::default();
    s.time.courant = Some(0.9);
    s.boundary = Face::all(D)
        .map(|face| {
            let condition = if face.axis == 1 {
                FaceCondition::Velocity(std::array::from_fn(|d| (d != 1).then(History::zero)))
            } else {
                FaceCondition::Roller
            };
            FaceBoundary::whole(face, condition)
        })
        .collect();
    s
}

/// ±1 alternating from each real particle of `sim` to the next along every
/// axis, (-1)^(i + j (+ k)).
fn alternating<const D: usize>(sim: &Simulation<D>) -> Vec<f64>
where
    Dim<D>: Dimension<D>,
{
    let sign = |site: &[usize; D]| 1.0 - 2.0 * (site.iter().sum::<usize>() % 2) as f64;
    sim.lattice().sites.iter().map(sign).collect()
}

/// The velocity along y of the state after `steps` steps of `scenario` from
/// rest with vy = ±1 m/s alternating from particle to particle along every
/// axis, its largest change, and the largest stress (Pa).
fn alternating_vy<const D: usize>(scenario: &Scenario<D>, steps: usize) -> (f64, f64)
where
    Dim<D>: Dimension<D>,
{
    let sim = Simulation::try_from(scenario).expect("a valid box");
    let mut scheme = sim.scheme().clone();
    let mut state = sim.state().clone();
    let pattern = alternating(&sim);
    state.fields_mut().velocity[1].copy_from_slice(&pattern);
    for _ in 0..steps {
        scheme.step(&mut state).expect("a linear step");
    }
    let change = state.velocity()[1]
        .iter()
        .zip(&pattern)
        .map(|(v, p)| (v - p).abs())
        .fold(0.0, f64::max);
    let stress = state
        .stress()
        .iter()
        .flatten()
        .map(|s| s.abs())
        .fold(0.0, f64::max);
    (change, stress)
}

/// A velocity alternating from particle to particle is a steady state of the
/// step in plane strain and in 3D, to round-off: 200 steps leave it and the
/// zero stress as they were. In 3D the stencils of h/dx = 1 leave it too.
#[test]
fn a_velocity_alternating_from_particle_to_particle_is_a_steady_state_of_the_step() {
    // The weights of a cell's corners are equal but for their last bits: a
    // velocity change of 1e-12 of the pattern's 1 m/s at most, a stress of
    // 1e-12 of the 4.6e5 Pa that ρ c_p makes of 1 m/s (measured: 2e-14 m/s
    // and 8e-10 Pa in plane strain, 2e-15 m/s and 4e-9 Pa in 3D, 6e-16 m/s
    // and 7e-10 Pa in 3D at h/dx = 1).
    let impedance = 2000.0 * 232.0;
    let cases = [
        (
            "plane strain",
            alternating_vy(&box_free_along_y(plane_p_wave(), 0.6), 200),
        ),
        (
            "3D",
            alternating_vy(&box_free_along_y(solid_p_wave(0), 0.6), 200),
        ),
        (
            "3D, h/dx = 1",
            alternating_vy(&box_free_along_y(solid_p_wave(0), 1.0), 200),
        ),
    ];
    for (what, (change, stress)) in cases {
        println!("{what}: velocity changed by {change:.1e} m/s, stress {stress:.1e} Pa");
        assert!(change < 1e-12 && stress < 1e-12 * impedance, "{what}");
    }
}

/// The kinetic energy of `state` with quadrature `weights` and density `rho`.
fn kinetic<const D: usize>(state: &State<D>, weights: &[f64], rho: f64) -> f64
where
    Dim<D>: Dimension<D>,
{
    state
        .velocity()
        .iter()
        .flat_map(|v| v.iter().zip(weights))
        .map(|(v, w)| 0.5 * rho * w * v * v)
        .sum()
}

/// The hourglass control with `kernel.hourglass` = 0.5 on the box of
/// [`box_free_along_y`] started with vy = ±1 m/s alternating: after
/// `steps` steps, the largest departure of vy from the pattern times
/// (1 - α)^steps (α = 0.5 C), and the energy the steps say they took
/// against the kinetic energy lost, relative to the first.
fn damped_alternating_vy<const D: usize>(mut scenario: Scenario<D>, steps: i32) -> (f64, f64)
where
    Dim<D>: Dimension<D>,
{
    scenario.kernel.hourglass = 0.5;
    let sim = Simulation::try_from(&scenario).expect("a valid box");
    let alpha = 0.5 * sim.plan().courant;
    let (weights, rho) = (&sim.body().weights, sim.material().density());
    let mut scheme = sim.scheme().clone();
    let mut state = sim.state().clone();
    let pattern = alternating(&sim);
    state.fields_mut().velocity[1].copy_from_slice(&pattern);
    let first = kinetic(&state, weights, rho);
    let mut taken = 0.0;
    for _ in 0..steps {
        taken += scheme.step(&mut state).expect("a linear step").damped;
    }
    let left = (1.0 - alpha).powi(steps);
    let departure = state.velocity()[1]
        .iter()
        .zip(&pattern)
        .map(|(v, p)| (v - left * p).abs())
        .fold(0.0, f64::max);
    let lost = first - kinetic(&state, weights, rho);
    (departure, (taken - lost).abs() / first)
}

/// The hourglass control takes the fraction α = ε C of the alternating
/// velocity at every step, at every particle (those of the faces and
/// corners, with fewer cells, too), and the energy it says it took is the
/// kinetic energy the body lost: after 20 steps at ε = 0.5, C = 0.9 the
/// pattern is (0.55)^20 = 6.3e-6 of itself to 1e-12 m/s, and the account of
/// the energy taken closes to 1e-12 of the first (measured: 3e-17 m/s and
/// 1e-15 in plane strain, 6e-18 m/s and 6e-15 in 3D).
#[test]
fn the_hourglass_control_takes_its_fraction_of_the_alternating_velocity_every_step() {
    let cases = [
        (
            "plane strain",
            damped_alternating_vy(box_free_along_y(plane_p_wave(), 0.6), 20),
        ),
        (
            "3D",
            damped_alternating_vy(box_free_along_y(solid_p_wave(0), 0.6), 20),
        ),
    ];
    for (what, (departure, account)) in cases {
        println!("{what}: departure {departure:.1e} m/s, energy taken against lost {account:.1e}");
        assert!(departure < 1e-12 && account < 1e-12, "{what}");
    }
}

/// A field of one coordinate has no hourglass part: the shipped plane P
/// wave in a solid runs with the control at its strongest as without it, but
/// for the round-off by which its lines differ (a field constant to the bit
/// along an axis of a mode has no hourglass velocity at all), and the
/// control takes the energy of that round-off only (measured: 2.3e-15 m/s
/// and 1.7e-9 Pa apart, -6.9e-16 J of 4.6 J of work).
#[test]
fn the_hourglass_control_leaves_a_plane_wave_as_it_was() {
    let plain = solid_p_wave(0);
    let mut damped = plain.clone();
    damped.kernel.hourglass = 1.0;
    let run = |s: &Scenario<3>| {
        let mut sim = Simulation::try_from(s).expect("the shipped wave");
        let records = sim.run(|_, _| {}).expect("the run completes");
        (sim.state().clone(), records.energy)
    };
    let ((a, plain), (b, damped)) = (run(&plain), run(&damped));
    let apart = |x: &[Vec<f64>], y: &[Vec<f64>]| {
        x.iter()
            .flatten()
            .zip(y.iter().flatten())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let (velocity, stress) = (
        apart(a.velocity(), b.velocity()),
        apart(a.stress(), b.stress()),
    );
    println!(
        "apart by {velocity:.1e} m/s and {stress:.1e} Pa; the control took {:.1e} J of {:.3e} J",
        damped.hourglass, damped.boundary_work
    );
    // 1e-12 of the pulse's 1 m/s and of the 4.6e5 Pa ρ c_p makes of it.
    assert!(velocity < 1e-12 && stress < 1e-12 * 2000.0 * 232.0);
    assert!(damped.hourglass.abs() < 1e-12 * damped.boundary_work);
    assert_eq!(plain.hourglass, 0.0);
}

/// What a cut-out does to the energy of a block under a sustained load: the
/// elastic block of the plane compression specimen (0.1 m by 0.2 m, 21 by 41
/// particles, E = 36 GPa, ν = 0.2, ρ = 2400 kg/m³, on rollers, its top pushed
/// down at 0.5 m/s after a 0.1 ms ramp, its sides free), at C = 0.8 to 2 ms,
/// with each cut-out in turn: the energy imbalance of its account (positive:
/// energy made), the largest |vy|, and the largest alternating part of the
/// velocity on a cell, |v00 - v10 - v01 + v11| / 4 over its corners, against
/// the largest mean. The concave corners of the cut-outs weigh their cells
/// by summation by parts (`docs/theory.md`, section 4): every account closes
/// and the alternating part stays a few per cent of the load's speed
/// (`docs/plane-strain.md`, Stability);
/// `cargo test --release -p taylor-sph --test integration print_cut_outs -- --ignored --nocapture`.
#[test]
#[ignore = "prints the energy that cut-outs make under a sustained load (seconds)"]
fn print_cut_outs_in_a_compressed_block() {
    use taylor_sph::geometry::Shape;
    use taylor_sph::material::{Material, Model};
    use taylor_sph::problems::compression_band;
    let cases: [(&str, Option<Shape<2>>); 7] = [
        ("none", None),
        (
            "one cell, inside",
            Some(Shape::Box([[0.05, 0.055], [0.095, 0.1]])),
        ),
        (
            "2 x 2 cells, inside",
            Some(Shape::Box([[0.045, 0.055], [0.095, 0.105]])),
        ),
        (
            "4 x 4 cells, inside",
            Some(Shape::Box([[0.04, 0.06], [0.09, 0.11]])),
        ),
        (
            "one cell, notch on the left",
            Some(Shape::Box([[0.0, 0.005], [0.095, 0.1]])),
        ),
        (
            "2 x 2 cells, notch on the left",
            Some(Shape::Box([[0.0, 0.01], [0.095, 0.105]])),
        ),
        (
            "half disc of radius dx, notch on the left",
            Some(Shape::Ball {
                centre: [0.0, 0.1],
                radius: 0.005,
            }),
        ),
    ];
    println!(
        "| cut-out | imbalance | largest abs(vy) (m/s) | alternating part (m/s) | mean (m/s) |"
    );
    println!("|---|---|---|---|---|");
    for (name, shape) in cases {
        let mut s = compression_band(21);
        s.material = Material::Elastic(*s.material.elastic());
        s.zone.clear();
        s.time.courant = Some(0.8);
        s.time.end = 2.0e-3;
        s.output = Default::default();
        s.body.remove = shape.into_iter().collect();
        let mut sim = Simulation::try_from(&s).expect("a valid block");
        let records = sim.run(|_, _| {}).expect("the run completes");
        let (lattice, v) = (sim.lattice(), sim.state().velocity());
        let at = |i: usize, j: usize| lattice.site_particle[i + 21 * j];
        let (mut alternating, mut mean) = (0.0f64, 0.0f64);
        for j in 0..40 {
            for i in 0..20 {
                let corners = [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)];
                let Some(c) = corners.into_iter().collect::<Option<Vec<usize>>>() else {
                    continue;
                };
                for component in v.iter() {
                    let f = |k: usize| component[c[k]];
                    alternating = alternating.max((f(0) - f(1) - f(2) + f(3)).abs() / 4.0);
                    mean = mean.max((f(0) + f(1) + f(2) + f(3)).abs() / 4.0);
                }
            }
        }
        let peak = v[1].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        println!(
            "| {name} | {:+.4} | {peak:.2} | {alternating:.2} | {mean:.2} |",
            records.energy.relative_imbalance
        );
    }
}
