//! The shipped scenario files are the library's test problems, key for key.

use crate::scenario;
use taylor_sph::problems::{dyka_bar, smooth_pulse_bar, stability_bar};
use taylor_sph::Scenario;

fn read(name: &str) -> Scenario {
    toml::from_str(&std::fs::read_to_string(scenario(name)).unwrap()).unwrap()
}

#[test]
fn shipped_scenarios_are_the_papers_problems() {
    assert_eq!(read("stability_bar.toml"), stability_bar());
    assert_eq!(read("dyka_bar.toml"), dyka_bar());
    assert_eq!(
        read("smooth_pulse_bar.toml"),
        smooth_pulse_bar(201, 1.0, 0.5)
    );
}
