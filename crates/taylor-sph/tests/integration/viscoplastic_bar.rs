//! The viscoplastic and damage bars of section 4.3 and a smoothly loaded
//! viscoplastic bar: elastic below the yield stress, convergent, finite up to
//! complete failure, and energy-consistent.

use taylor_sph::problems::{
    damage_bar, damage_bar_elastic, damage_bar_viscoplastic, ramped_viscoplastic_bar,
};
use taylor_sph::{Records, Scenario, Simulation};

fn run(s: &Scenario<1>) -> Records<1> {
    Simulation::try_from(s)
        .expect("valid scenario")
        .run(|_, _| {})
        .expect("stable run")
}

#[test]
fn below_the_yield_stress_the_inelastic_bars_are_bit_for_bit_elastic() {
    // Before the reflection at x = L (0.516 ms) the stress is Z v = 9.29 MPa < 10 MPa.
    let before = |mut s: Scenario<1>| {
        s.time.end = 5.0e-4;
        s.output.snapshots = vec![2.0e-4, 5.0e-4];
        run(&s)
    };
    let elastic = before(damage_bar_elastic());
    for other in [before(damage_bar_viscoplastic()), before(damage_bar())] {
        assert_eq!(other.probes, elastic.probes);
        for (a, b) in other.snapshots.iter().zip(&elastic.snapshots) {
            assert_eq!(a.samples, b.samples);
        }
        assert!(other.peak_damage.is_none() && other.first_failure.is_none());
    }
}

#[test]
fn ramped_viscoplastic_bar_converges_under_refinement() {
    let runs: Vec<Records<1>> = [201, 401, 801, 1601]
        .iter()
        .map(|&n| run(&ramped_viscoplastic_bar(n)))
        .collect();
    for k in 0..3 {
        // Relative L2 difference of the stress between successive refinements, at
        // the coarse particles (every second particle of the finer set).
        let diffs: Vec<f64> = runs
            .windows(2)
            .map(|w| {
                let (coarse, fine) = (&w[0].snapshots[k].samples, &w[1].snapshots[k].samples);
                assert_eq!(w[0].snapshots[k].time, w[1].snapshots[k].time);
                let (mut num, mut den) = (0.0, 0.0);
                for (i, a) in coarse.iter().enumerate() {
                    let b = &fine[2 * i];
                    assert_eq!(a.position, b.position);
                    num += (a.stress[0] - b.stress[0]).powi(2);
                    den += b.stress[0].powi(2);
                }
                (num / den).sqrt()
            })
            .collect();
        // Measured: differences 9e-3 .. 3e-3 shrinking at orders 0.94 to 1.07. The
        // kinks of the ramp and of the yield switch limit the order to 1: the
        // elastic bar under the same ramp converges at the same order.
        for pair in diffs.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            assert!(
                order >= 0.9,
                "snapshot {k}: order {order:.3}, differences {diffs:?}"
            );
        }
        assert!(diffs[2] < 7e-3, "snapshot {k}: {diffs:?}");
    }
}

#[test]
fn energy_balances_on_the_smoothly_loaded_viscoplastic_bar() {
    let imbalance = |n| run(&ramped_viscoplastic_bar(n)).energy.relative_imbalance;
    let (coarse, fine) = (imbalance(201), imbalance(801));
    // Measured: -2.41e-4 at N = 201, -7.34e-5 at N = 801 (first order in dx).
    assert!(coarse.abs() < 3e-4, "N = 201: {coarse:e}");
    assert!(
        fine.abs() < 1e-4 && fine.abs() < 0.5 * coarse.abs(),
        "N = 801: {fine:e}"
    );
    let e = run(&ramped_viscoplastic_bar(201)).energy;
    // Most of the work done at x = 0 is dissipated by viscoplastic flow.
    assert!(e.dissipated > 0.8 * e.boundary_work, "{e:?}");
}

#[test]
fn section_4_3_as_stated_runs_to_complete_failure_at_the_fixed_end() {
    let s = damage_bar();
    let r = run(&s);
    let failure = r.first_failure.expect("the end fails");
    assert_eq!(failure.position, [2.0]);
    // Measured: step 238, t = 0.6145 ms (NOTES.md: D reaches 1 near 0.64 ms).
    assert!(
        (failure.t - 238.0 * 0.01 / s.material.wave_speed()).abs() < 1e-12,
        "{failure:?}"
    );
    let peak = r.peak_damage.unwrap();
    assert_eq!((peak.value, peak.position), (1.0, [2.0]));
    let finite = |s: &taylor_sph::Sample<1>| {
        [
            s.t,
            s.position[0],
            s.stress[0],
            s.velocity[0],
            s.strain[0],
            s.kappa,
            s.damage,
        ]
        .iter()
        .all(|v| v.is_finite())
    };
    assert!(r.probes.iter().all(finite));
    assert!(r.snapshots.iter().flat_map(|s| &s.samples).all(finite));
    assert!(r
        .snapshots
        .iter()
        .flat_map(|s| &s.samples)
        .all(|s| (0.0..=1.0).contains(&s.damage)));
    // A failed particle carries no stress.
    let last = r.snapshots.last().unwrap();
    assert!(last
        .samples
        .iter()
        .filter(|s| s.damage == 1.0)
        .all(|s| s.stress[0] == 0.0));
}

#[test]
fn a_failed_particles_material_state_and_strain_stay_frozen() {
    let mut sim = Simulation::try_from(&damage_bar()).unwrap();
    let mut frozen: Vec<Option<(f64, f64)>> = vec![None; sim.state().len()];
    for _ in 0..sim.plan().steps {
        for f in sim.step().unwrap() {
            let s = sim.state();
            frozen[f.index] = Some((s.strain()[0][f.index], s.kappa()[f.index]));
        }
    }
    let s = sim.state();
    let failed: Vec<usize> = (0..frozen.len()).filter(|&i| frozen[i].is_some()).collect();
    assert!(!failed.is_empty());
    for i in failed {
        assert!(s.failed()[i] && s.damage()[i] == 1.0 && s.stress()[0][i] == 0.0);
        assert_eq!(
            Some((s.strain()[0][i], s.kappa()[i])),
            frozen[i],
            "particle {i}"
        );
    }
}

#[test]
fn complete_failure_stays_stable_and_energy_consistent_at_coarse_resolution() {
    // Without predictive failure (a point fails when its damage rate would carry
    // it past the critical damage within the step) the coarse bar blew up next to
    // its failed particles: |v| of 280 m/s, a 99.9 % energy imbalance.
    for (particles, bound) in [(101, 0.01), (201, 0.03), (401, 0.015)] {
        let mut s = damage_bar();
        s.body.particles[0] = particles;
        let r = run(&s);
        let imbalance = r.energy.relative_imbalance.abs();
        // Measured: 0.67 %, 2.45 %, 1.10 %.
        assert!(
            imbalance < bound,
            "N = {particles}: imbalance {imbalance:e}"
        );
        let vmax = r
            .snapshots
            .iter()
            .flat_map(|s| &s.samples)
            .map(|p| p.velocity[0].abs())
            .fold(0.0, f64::max);
        // The loads move at 1 m/s; doubled on reflection, measured 2.2.
        assert!(vmax < 3.0, "N = {particles}: |v| up to {vmax}");
    }
}
