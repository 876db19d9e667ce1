//! Results are bit-identical between thread counts and between runs: each pass
//! writes only its own particle, and sums are taken in fixed chunks.

use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::initial::InitialRegion;
use taylor_sph::parallel::Waiting;
use taylor_sph::problems::interval;
use taylor_sph::problems::{damage_bar, flowing_plane_square, smooth_pulse_bar};
use taylor_sph::state::State;
use taylor_sph::{Records, Scenario, Simulation};

/// A bar long enough for the passes to run in parallel (>= 2^14 particles).
fn long(mut s: Scenario<1>, steps: f64) -> Scenario<1> {
    s.body.particles[0] = 70_001;
    let dx = s.body.size[0] / 70_000.0;
    s.time.end = steps * dx / s.material.wave_speed();
    s.output.probes = vec![s.body.size, [0.5 * s.body.size[0]]];
    s.output.snapshots = vec![s.time.end];
    s
}

/// The records and last state of the simulation `build` makes, run on a pool
/// of `threads` whose idle workers wait as `waiting` says.
fn run_built_on<const D: usize>(
    threads: usize,
    waiting: Waiting,
    build: impl Fn() -> Simulation<D> + Send + Sync,
) -> (Records<D>, State<D>)
where
    Dim<D>: Dimension<D>,
{
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = build();
        sim.set_waiting(waiting);
        let r = sim.run(|_, _| {}).unwrap();
        (r, sim.state().clone())
    })
}

/// Runs the simulation `build` makes on one thread, on two, and on two
/// again with the idle worker spinning: the states and the records are the
/// same bits. The state of the first run.
fn same_bits_on_one_and_two_threads<const D: usize>(
    name: &str,
    build: impl Fn() -> Simulation<D> + Send + Sync + Copy,
) -> State<D>
where
    Dim<D>: Dimension<D>,
{
    let (r1, s1) = run_built_on(1, Waiting::Sleep, build);
    let (r2, s2) = run_built_on(2, Waiting::Sleep, build);
    assert_eq!(s1, s2, "{name}: states differ");
    assert_eq!(r1.probes, r2.probes, "{name}");
    assert_eq!(r1.snapshots, r2.snapshots, "{name}");
    assert_eq!(r1.energy, r2.energy, "{name}");
    assert_eq!(r1.peak_damage, r2.peak_damage, "{name}");
    let (r3, s3) = run_built_on(2, Waiting::Spin, build);
    assert_eq!(
        (&s2, r2.energy),
        (&s3, r3.energy),
        "{name}: a run on 2 threads spinning differs"
    );
    s1
}

#[test]
fn one_and_two_threads_give_the_same_bits() {
    // The elastic smooth pulse, and a damage bar compressed beyond its yield
    // stress everywhere from t = 0 (fluidity 500 1/s), so that flow and damage
    // run in every particle from the first step.
    let mut damage = long(damage_bar(), 150.0);
    if let taylor_sph::material::Material::ViscoplasticDamage(m) = &mut damage.material {
        m.viscoplastic.fluidity = 500.0;
    }
    damage.initial = vec![interval(0.0, damage.body.size[0], 0.0, -2.0e7)];
    // The same bar compressed beyond its yield stress in two bands only, one
    // across a block edge, the rest at rest: blocks of unequal work, whose
    // scratch comes from whichever worker takes them.
    let mut bands = damage.clone();
    bands.initial = [(0.2, 0.205), (1.5, 1.53)]
        .map(|(from, to)| interval(from, to, 0.0, -2.0e7))
        .to_vec();
    bands.name = Some("bands".into());
    for s in [long(smooth_pulse_bar(101, 1.0, 0.5), 150.0), damage, bands] {
        let name = format!("{:?}", s.name);
        let s1 = same_bits_on_one_and_two_threads(&name, || Simulation::try_from(&s).unwrap());
        if s.name.as_deref() == Some("damage-bar") {
            assert!(s1.damage().iter().all(|&d| d > 0.1), "damage everywhere");
        }
        if s.name.as_deref() == Some("bands") {
            let damaged = s1.damage().iter().filter(|&&d| d > 0.0).count();
            assert!(damaged > 100 && damaged < 10_000, "{damaged} damaged");
        }
    }
}

/// The same in plane strain: the flowing square of `tsph bench`
/// (`problems::flowing_plane_square`) at 136 by 136 particles (more than 2^14,
/// so that its steps run in parallel tasks of a block each), which flows and
/// damages at every point; and the same body past its yield stress in two
/// strips only, one across the edge of the first block (its 31st row), the
/// rest at rest.
#[test]
fn in_two_dimensions_one_and_two_threads_give_the_same_bits() {
    let mut everywhere = flowing_plane_square(136);
    everywhere.time.end = 2.0e-4;
    everywhere.output.probes = vec![[0.5, 0.5], [1.0, 0.22]];
    everywhere.output.snapshots = vec![1.0e-4, 2.0e-4];
    let mut strips = everywhere.clone();
    strips.initial = [[0.19, 0.25], [0.70, 0.72]]
        .map(|y| InitialRegion {
            region: Some([[0.0, 1.0], y]),
            ..everywhere.initial[0].clone()
        })
        .to_vec();
    let n = 136 * 136;
    let state = same_bits_on_one_and_two_threads("flowing everywhere", || {
        Simulation::try_from(&everywhere).unwrap()
    });
    assert!(state.damage().iter().all(|&d| d > 0.0), "damage everywhere");
    let state =
        same_bits_on_one_and_two_threads("two strips", || Simulation::try_from(&strips).unwrap());
    let damaged = state.damage().iter().filter(|&&d| d > 0.0).count();
    assert!(damaged > 1000 && damaged < n / 2, "{damaged} damaged");
}
