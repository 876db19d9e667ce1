use super::*;
use crate::energy::EnergyMeter;
use crate::problems::interval;

/// Weights that are not the trapezoidal rule, which no bar of the crate has
/// yet: the totals a step takes block by block are still those of the meter's
/// pass over the new state, to the bit. One meter is given the step's totals,
/// the other makes its own pass; their accounts and peak damages agree after
/// every step. The step measures the stored energies at one step in three
/// only, and the first meter measures them itself at one in two: where it
/// has, its account is the other's to the bit, and its peak damage always.
#[test]
fn a_step_sums_explicit_weights_as_the_meter_does() {
    let mut s = crate::problems::damage_bar();
    // Three blocks and a part of one; a band that flows and damages across
    // the edge of the first two.
    s.body.particles = [3_301];
    s.output = Default::default();
    s.initial = vec![interval(0.6, 0.64, 0.0, -3.0e7)];
    if let Material::ViscoplasticDamage(m) = &mut s.material {
        m.viscoplastic.fluidity = 100.0;
    }
    let mut sim = Simulation::<1>::try_from(&s).unwrap();
    let w: Vec<f64> = (0..3_301).map(|i| 1e-3 * (1.0 + (i % 7) as f64)).collect();
    let chunk = sim.scheme.problem().block_len;
    let meter = || {
        EnergyMeter::new(
            &s.material,
            &sim.state,
            (w.clone(), chunk),
            sim.regions.clone(),
        )
    };
    let (mut by_steps, mut by_passes) = (meter(), meter());
    let dt = sim.plan.dt;
    let (mut flowing, mut damaged) = (false, false);
    let mut refreshed = 0;
    for step in 0..100 {
        let stored = step % 3 == 0;
        let observer = by_steps.observer(&s.material).with_stored(stored);
        let (info, got) = sim.scheme.step_observed(&mut sim.state, &observer).unwrap();
        assert!(got.is_some(), "the Taylor step takes the totals");
        by_steps.step(&s.material, &sim.state, dt, &info.failed, got);
        by_passes.step(&s.material, &sim.state, dt, &info.failed, None);
        assert_eq!(by_steps.is_current(), stored);
        if step % 2 == 0 && !stored {
            by_steps.refresh(&s.material, &sim.state);
            refreshed += 1;
        }
        if by_steps.is_current() {
            assert_eq!(by_steps.account(), by_passes.account(), "step {step}");
        }
        assert_eq!(by_steps.peak_damage(), by_passes.peak_damage());
        flowing |= by_passes.account().dissipated > 0.0;
        damaged |= by_passes.peak_damage().is_some();
    }
    assert!(flowing && damaged, "the band flows and damages");
    assert_eq!(refreshed, 33, "steps measured by the meter itself");
    by_steps.refresh(&s.material, &sim.state);
    assert_eq!(by_steps.account(), by_passes.account());
}
