//! A run takes its energy account's totals from its steps, block by block as
//! they write the new state; they are the bits of the meter's own pass over
//! each state (`EnergyMeter::step`), and so is the peak damage.

use std::ops::ControlFlow;
use taylor_sph::energy::EnergyMeter;
use taylor_sph::problems::interval;
use taylor_sph::problems::{damage_bar, dyka_bar, ramped_viscoplastic_bar};
use taylor_sph::scheme::{block_len, SchemeKind};
use taylor_sph::{Event, Scenario, Simulation};

/// The account and the peak damage of `s`, step by step with the meter's own
/// pass over each state.
fn by_the_meter(s: &Scenario<1>) -> (taylor_sph::energy::EnergyAccount, Option<Event<1>>) {
    by_the_meter_to(s, u64::MAX)
}

/// [`by_the_meter`] to step `stop` (or the end, if sooner).
fn by_the_meter_to(
    s: &Scenario<1>,
    stop: u64,
) -> (taylor_sph::energy::EnergyAccount, Option<Event<1>>) {
    let mut sim = Simulation::try_from(s).unwrap();
    let weights = (sim.body().weights.clone(), block_len([0]));
    let mut meter = EnergyMeter::new(&s.material, sim.state(), weights, sim.regions().to_vec());
    let mut peak: Option<Event<1>> = None;
    loop {
        let state = sim.state();
        let (i, d) = state
            .damage()
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, 0.0),
                |best, (i, d)| if d > best.1 { (i, d) } else { best },
            );
        if d > 0.0 && peak.is_none_or(|p| d > p.value) {
            peak = Some(Event {
                t: state.time,
                position: sim.body().real.positions[i],
                value: d,
            });
        }
        if state.step >= sim.plan().steps.min(stop) {
            return (meter.account(), peak);
        }
        let failed = sim.step().unwrap();
        meter.step(&s.material, sim.state(), sim.plan().dt, &failed, None);
    }
}

#[test]
fn the_account_a_run_takes_from_its_steps_is_the_meters_to_the_bit() {
    // A long damage bar (parallel steps and sums) compressed beyond its yield
    // stress in two bands, one across a block edge.
    let mut bands = damage_bar();
    bands.body.particles[0] = 70_001;
    let dx = bands.body.size[0] / 70_000.0;
    bands.time.end = 150.0 * dx / bands.material.wave_speed();
    bands.output = Default::default();
    bands.name = Some("bands".into());
    bands.initial = [(0.2, 0.205), (1.5, 1.53)]
        .map(|(from, to)| interval(from, to, 0.0, -2.0e7))
        .to_vec();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    // Section 4.3 (damage, failures, a prescribed velocity), Dyka's bar (a
    // free end: a prescribed stress), a softening viscoplastic bar; section 4.3
    // with collocated SPH, whose account is the meter's own pass.
    let mut collocated = damage_bar();
    collocated.scheme = SchemeKind::SphRk4;
    collocated.name = Some("collocated".into());
    for s in [
        damage_bar(),
        dyka_bar(),
        ramped_viscoplastic_bar(401),
        bands,
        collocated,
    ] {
        let records = pool.install(|| Simulation::try_from(&s).unwrap().run(|_, _| {}));
        let records = records.unwrap();
        let (account, peak) = pool.install(|| by_the_meter(&s));
        assert_eq!(records.energy, account, "{:?}", s.name);
        assert_eq!(records.peak_damage, peak, "{:?}", s.name);
        assert!(account.kinetic > 0.0 && account.elastic > 0.0);
        if s.name.as_deref() == Some("damage-bar") {
            assert!(records.first_failure.is_some() && account.dissipated > 0.0);
        }
    }
}

/// A run measures the kinetic and stored energies only of the state it ends
/// at: one stopped early measures them of the state it keeps, and its account
/// is the meter's to the bit, in the failure's records and in the records the
/// simulation keeps; run on, it ends with the account of one run.
#[test]
fn a_stopped_run_keeps_the_account_of_the_state_it_stopped_at() {
    let s = damage_bar();
    let stop = 300;
    let mut sim = Simulation::try_from(&s).unwrap();
    let failure = sim
        .run_until(|step, _| {
            if step >= stop {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap_err();
    let (account, _) = by_the_meter_to(&s, stop);
    assert!(account.kinetic > 0.0 && account.elastic > 0.0);
    assert_eq!(failure.records.energy, account);
    assert_eq!(sim.records().unwrap().energy, account);
    let records = sim.run(|_, _| {}).unwrap();
    let whole = Simulation::try_from(&s).unwrap().run(|_, _| {}).unwrap();
    assert_eq!(records.energy, whole.energy);
    assert_eq!(records.energy, by_the_meter(&s).0);
}
