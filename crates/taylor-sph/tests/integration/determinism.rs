//! Results are bit-identical between thread counts and between runs: each pass
//! writes only its own particle, and sums are taken in fixed chunks.

use taylor_sph::problems::{damage_bar, smooth_pulse_bar};
use taylor_sph::{Records, Scenario, Simulation};

/// A bar long enough for the passes to run in parallel (>= 2^14 particles).
fn long(mut s: Scenario, steps: f64) -> Scenario {
    s.bar.particles = 70_001;
    let dx = s.bar.length / 70_000.0;
    s.time.end = steps * dx / s.material.wave_speed();
    s.output.probes = vec![s.bar.length, 0.5 * s.bar.length];
    s.output.snapshots = vec![s.time.end];
    s
}

fn run_on(threads: usize, s: &Scenario) -> (Records<1>, taylor_sph::state::State<1>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = Simulation::try_from(s).unwrap();
        let r = sim.run(|_, _| {}).unwrap();
        (r, sim.state().clone())
    })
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
    damage.initial = vec![taylor_sph::initial::Interval {
        from: 0.0,
        to: damage.bar.length,
        velocity: 0.0,
        stress: -2.0e7,
    }];
    // The same bar compressed beyond its yield stress in two bands only, one
    // across a block edge, the rest at rest: blocks of unequal work, whose
    // scratch comes from whichever worker takes them.
    let mut bands = damage.clone();
    bands.initial = [(0.2, 0.205), (1.5, 1.53)]
        .map(|(from, to)| taylor_sph::initial::Interval {
            from,
            to,
            velocity: 0.0,
            stress: -2.0e7,
        })
        .to_vec();
    bands.name = Some("bands".into());
    for s in [long(smooth_pulse_bar(101, 1.0, 0.5), 150.0), damage, bands] {
        let (r1, s1) = run_on(1, &s);
        let (r2, s2) = run_on(2, &s);
        assert_eq!(s1, s2, "{:?}: states differ", s.name);
        assert_eq!(r1.probes, r2.probes);
        assert_eq!(r1.snapshots, r2.snapshots);
        assert_eq!(r1.energy, r2.energy);
        assert_eq!(r1.peak_damage, r2.peak_damage);
        let (r3, s3) = run_on(2, &s);
        assert_eq!(
            (s2, r2.energy),
            (s3, r3.energy),
            "two runs on 2 threads differ"
        );
        if s.name.as_deref() == Some("damage-bar") {
            assert!(s1.damage().iter().all(|&d| d > 0.1), "damage everywhere");
        }
        if s.name.as_deref() == Some("bands") {
            let damaged = s1.damage().iter().filter(|&&d| d > 0.0).count();
            assert!(damaged > 100 && damaged < 10_000, "{damaged} damaged");
        }
    }
}
