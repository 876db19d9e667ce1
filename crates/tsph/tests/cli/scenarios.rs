//! The shipped scenario files are the library's test problems, key for key.

use crate::scenario;
use taylor_sph::problems::{
    damage_bar, damage_bar_elastic, damage_bar_viscoplastic, dyka_bar, smooth_pulse_bar,
    stability_bar,
};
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
    assert_eq!(read("damage_bar.toml"), damage_bar());
    assert_eq!(
        read("damage_bar_viscoplastic.toml"),
        damage_bar_viscoplastic()
    );
    assert_eq!(read("damage_bar_elastic.toml"), damage_bar_elastic());
    let plane: taylor_sph::scenario::PlaneScenario =
        toml::from_str(&std::fs::read_to_string(scenario("plane_p_wave.toml")).unwrap()).unwrap();
    assert_eq!(plane, taylor_sph::problems::plane_p_wave());
    let plate: taylor_sph::scenario::PlaneScenario =
        toml::from_str(&std::fs::read_to_string(scenario("cantilever.toml")).unwrap()).unwrap();
    assert_eq!(plate, taylor_sph::problems::cantilever());
    let impact: taylor_sph::scenario::PlaneScenario =
        toml::from_str(&std::fs::read_to_string(scenario("damage_plate.toml")).unwrap()).unwrap();
    assert_eq!(impact, taylor_sph::problems::damage_plate());
    let specimen: taylor_sph::scenario::PlaneScenario =
        toml::from_str(&std::fs::read_to_string(scenario("compression_band.toml")).unwrap())
            .unwrap();
    assert_eq!(specimen, taylor_sph::problems::compression_band(41));
    let limit: taylor_sph::scenario::PlaneScenario = toml::from_str(
        &std::fs::read_to_string(scenario("compression_band_rate_independent.toml")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        limit,
        taylor_sph::problems::compression_band_rate_independent(41)
    );
}
