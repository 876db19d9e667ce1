//! Checkpoints: a run stopped, saved to bytes, restored into a new simulation
//! of the same scenario and run on ends with the same bits as the run that was
//! never stopped, in 1D, 2D and 3D, elastic and damaging, on any number of threads;
//! bytes that are not a good checkpoint of the simulation are refused.

use proptest::prelude::*;
use std::ops::ControlFlow;
use taylor_sph::boundary::{FaceCondition, History};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::material::Material;
use taylor_sph::problems::{
    compression_band, damage_bar, damage_plate, section_4_3_material, smooth_pulse_bar,
    solid_p_wave,
};
use taylor_sph::scheme::SchemeKind;
use taylor_sph::{Checkpoint, CheckpointError, Simulation};

fn on<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// The records and the last state of a whole run, as `{:?}` writes them:
/// every float to its shortest round trip, so equal text is equal bits
/// (signed zeros included).
fn whole<const D: usize>(mut sim: Simulation<D>, threads: usize) -> String
where
    Dim<D>: Dimension<D>,
{
    on(threads, || {
        let records = sim.run(|_, _| {}).expect("the run completes");
        format!("{records:?}\n{:?}", sim.state())
    })
}

/// The same run stopped after each step of `stops`, saved to bytes and
/// restored into a new simulation from `build` each time, the pieces run on
/// `threads[k]` threads in turn.
fn pieced<const D: usize>(
    build: impl Fn() -> Simulation<D>,
    stops: &[u64],
    threads: &[usize],
) -> String
where
    Dim<D>: Dimension<D>,
{
    let mut bytes: Option<Vec<u8>> = None;
    for (k, &stop) in stops.iter().enumerate() {
        let mut sim = build();
        if let Some(b) = &bytes {
            let checkpoint = Checkpoint::from_bytes(b).expect("a good checkpoint");
            sim.restore(&checkpoint).expect("of this scenario");
        }
        let stopped = on(threads[k % threads.len()], || {
            sim.run_until(|step, _| {
                if step >= stop {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
        });
        assert!(stopped.is_err(), "stopped at step {stop}");
        assert_eq!(sim.state().step, stop);
        bytes = Some(sim.checkpoint("a note").to_bytes().unwrap());
    }
    let mut sim = build();
    let checkpoint = Checkpoint::from_bytes(&bytes.unwrap()).unwrap();
    assert_eq!(checkpoint.step(), *stops.last().unwrap());
    assert_eq!(checkpoint.note(), "a note");
    sim.restore(&checkpoint).unwrap();
    whole(sim, threads[stops.len() % threads.len()])
}

#[test]
fn a_restored_bar_ends_with_the_bits_of_the_whole_run() {
    // Section 4.3's bar yields, damages and fails at its fixed end: the records
    // carry the peak damage, the first failure and the dissipation.
    let s = damage_bar();
    let build = || Simulation::try_from(&s).unwrap();
    let steps = build().plan().steps;
    let expected = whole(build(), 1);
    assert!(expected.contains("first_failure: Some"));
    for stops in [vec![1], vec![steps / 3, steps / 2, steps - 1], vec![steps]] {
        assert_eq!(pieced(build, &stops, &[1]), expected, "stops {stops:?}");
    }
}

#[test]
fn a_restored_bar_on_other_threads_ends_with_the_same_bits() {
    // Long enough (2^14 particles or more) for its steps to run in parallel.
    let mut s = smooth_pulse_bar(20_001, 0.6, 0.8);
    s.time.end *= 0.02;
    s.output.probes = vec![[0.0], [0.5 * s.body.size[0]]];
    s.output.snapshots = vec![0.5 * s.time.end, s.time.end];
    let build = || Simulation::try_from(&s).unwrap();
    assert!(build().steps_in_parallel());
    let steps = build().plan().steps;
    assert!(steps > 20, "{steps} steps");
    let expected = whole(build(), 2);
    assert_eq!(pieced(build, &[7, 13], &[2, 1]), expected);
    assert_eq!(pieced(build, &[5], &[1, 2]), expected);
}

#[test]
fn a_restored_collocated_bar_ends_with_the_same_bits() {
    for scheme in [SchemeKind::SphRk4, SchemeKind::SphRk2] {
        let mut s = smooth_pulse_bar(201, 1.0, 0.3);
        s.scheme = scheme;
        let build = || Simulation::try_from(&s).unwrap();
        let steps = build().plan().steps;
        assert_eq!(pieced(build, &[steps / 2], &[1]), whole(build(), 1));
    }
}

#[test]
fn a_restored_body_ends_with_the_bits_of_the_whole_run() {
    // The 2D impact fails particles at its fixed end; the compression specimen
    // has zones of material, edge loads and flowing, softening points.
    let mut plate = damage_plate();
    plate.body.particles = [101, 5];
    plate.body.size[1] = 0.08;
    plate.output.probes = vec![[2.0, 0.04], [1.0, 0.04]];
    let mut band = compression_band(9);
    band.time.end = 1.2e-3;
    band.output.snapshots = vec![0.6e-3, 1.2e-3];
    for s in [plate, band] {
        let build = || Simulation::build(&s, &Default::default()).unwrap();
        let steps = build().plan().steps;
        let expected = whole(build(), 2);
        assert_eq!(
            pieced(build, &[steps / 4, steps / 2], &[1, 2]),
            expected,
            "{:?}",
            s.name
        );
    }
}

/// A box in 3D, its far end pushed along z by a 6 m/s pulse into section
/// 4.3's damaging material: it flows and damages, and a run stopped twice,
/// saved and restored on one and two threads ends with the bits of the whole
/// run.
#[test]
fn a_restored_solid_ends_with_the_bits_of_the_whole_run() {
    let mut solid = solid_p_wave(2);
    solid.body.particles = [7, 7, 61];
    solid.body.size = [0.06, 0.06, 0.6];
    let mut material = section_4_3_material();
    material.viscoplastic.elastic.poisson_ratio = Some(0.2);
    solid.material = Material::ViscoplasticDamage(material);
    solid.time.end = 2.0e-4;
    solid.output.probes = vec![[0.03, 0.03, 0.3]];
    solid.output.snapshots = vec![1.0e-4, 2.0e-4];
    let FaceCondition::Velocity(pushed) = &mut solid.boundary[0].condition else {
        unreachable!("the pushed face comes first")
    };
    pushed[2] = Some(History::Pulse {
        amplitude: 6.0,
        duration: 1.0e-4,
    });
    let build = || Simulation::build(&solid, &Default::default()).unwrap();
    let steps = build().plan().steps;
    let mut sim = build();
    sim.run(|_, _| {}).unwrap();
    let kappa = sim.state().kappa().iter().fold(0.0f64, |m, k| m.max(*k));
    let damage = sim.state().damage().iter().fold(0.0f64, |m, d| m.max(*d));
    assert!(
        kappa > 0.0 && damage > 0.0,
        "flows and damages: {kappa}, {damage}"
    );
    assert_eq!(
        pieced(build, &[steps / 3, 2 * steps / 3], &[1, 2]),
        whole(build(), 2)
    );
}

/// A checkpoint of the damage bar a third of the way through, and its bytes.
fn checkpoint_bytes() -> (Simulation<1>, Vec<u8>) {
    let build = || Simulation::try_from(&damage_bar()).unwrap();
    let mut sim = build();
    let third = sim.plan().steps / 3;
    let _ = sim.run_until(|step, _| {
        if step >= third {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    let bytes = sim.checkpoint("").to_bytes().unwrap();
    (build(), bytes)
}

#[test]
fn bad_bytes_are_refused_saying_what_is_wrong() {
    let (mut sim, bytes) = checkpoint_bytes();
    let read = |b: &[u8]| Checkpoint::from_bytes(b).map(|_| ());
    assert_eq!(read(b""), Err(CheckpointError::NotACheckpoint));
    assert_eq!(read(b"t = 1\n"), Err(CheckpointError::NotACheckpoint));
    for cut in [5, 30, bytes.len() / 2, bytes.len() - 1] {
        assert!(
            matches!(read(&bytes[..cut]), Err(CheckpointError::Truncated { .. })),
            "cut at {cut}: {:?}",
            read(&bytes[..cut])
        );
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(matches!(read(&longer), Err(CheckpointError::Corrupt(_))));
    let mut flipped = bytes.clone();
    let last = flipped.len() - 9;
    flipped[last] ^= 0x10;
    assert_eq!(
        read(&flipped),
        Err(CheckpointError::Corrupt(
            "the checksum does not match the contents".into()
        ))
    );
    // The version follows the format's name (a length byte and 21 letters).
    let mut other_version = bytes.clone();
    other_version[22] = 7;
    assert_eq!(
        read(&other_version),
        Err(CheckpointError::Version { found: 7 })
    );
    // A good checkpoint of another scenario or another dimension.
    let checkpoint = Checkpoint::from_bytes(&bytes).unwrap();
    let mut other = damage_bar();
    other.body.particles[0] += 2;
    let mut other = Simulation::try_from(&other).unwrap();
    let before = format!("{:?}", other.state());
    assert!(matches!(
        other.restore(&checkpoint),
        Err(CheckpointError::Mismatch(m)) if m.contains("another scenario")
    ));
    assert_eq!(format!("{:?}", other.state()), before, "left as it was");
    let mut plane = Simulation::build(&damage_plate(), &Default::default()).unwrap();
    assert!(matches!(
        plane.restore(&checkpoint),
        Err(CheckpointError::Mismatch(m)) if m.contains("1 dimensions")
    ));
    sim.restore(&checkpoint).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Any one byte changed, or any cut, is refused (by the reader or by the
    /// restore), and nothing panics.
    #[test]
    fn a_changed_byte_is_refused(at in 0.0..1.0f64, by in 1u8..=255, cut in 0.0..1.0f64) {
        let (mut sim, bytes) = CHECKPOINT.with(|c| c.clone());
        let i = ((bytes.len() - 1) as f64 * at) as usize;
        let mut changed = bytes.clone();
        changed[i] ^= by;
        let restored = Checkpoint::from_bytes(&changed).and_then(|c| sim.restore(&c));
        prop_assert!(restored.is_err(), "byte {i} ^ {by} accepted");
        let cut = ((bytes.len() - 1) as f64 * cut) as usize;
        prop_assert!(Checkpoint::from_bytes(&bytes[..cut]).is_err());
    }
}

thread_local! {
    static CHECKPOINT: (Simulation<1>, Vec<u8>) = checkpoint_bytes();
}
