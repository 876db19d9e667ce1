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

/// The orders observed between successive errors of runs each on a grid
/// twice as fine as the last: log2 of their ratios.
pub fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect()
}

/// Prints the errors of `what` with their [`orders`], and asserts each order
/// is at least 1.9: second order, with room for what is left of the
/// pre-asymptotic range.
pub fn assert_second_order(what: &str, errors: &[f64]) {
    let orders = orders(errors);
    println!("{what}: errors {errors:?}, orders {orders:?}");
    for order in &orders {
        assert!(
            *order >= 1.9,
            "{what}: orders {orders:?}, errors {errors:?}"
        );
    }
}
