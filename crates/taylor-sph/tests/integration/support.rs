//! Helpers shared by the verification tests.

use taylor_sph::{Errors, Scenario, Simulation, Snapshot};

/// Runs a scenario to its end and returns its snapshots.
pub fn snapshots(scenario: &Scenario<1>) -> Vec<Snapshot<1>> {
    let mut sim = Simulation::try_from(scenario).expect("valid scenario");
    sim.run(|_, _| {}).expect("stable run").snapshots
}

/// The errors of every snapshot (each defined: the exact fields are nonzero).
pub fn errors(scenario: &Scenario<1>) -> Vec<(f64, f64, f64)> {
    snapshots(scenario)
        .iter()
        .map(|s| {
            let Errors {
                l2_velocity,
                energy,
            } = s.errors.expect("an elastic bar has an exact solution");
            (s.time, l2_velocity.unwrap(), energy.unwrap())
        })
        .collect()
}
