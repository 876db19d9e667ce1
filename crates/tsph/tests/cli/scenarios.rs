//! The shipped scenario files are the library's test problems, key for key,
//! whatever spelling the file uses.

use crate::scenario;
use taylor_sph::problems::{
    cantilever, compression_band, compression_band_rate_independent, compression_band_solid,
    damage_bar, damage_bar_elastic, damage_bar_viscoplastic, damage_plate, dyka_bar,
    notched_band_solid, patch_impact_solid, plane_p_wave, smooth_pulse_bar, solid_p_wave,
    solid_s_wave, stability_bar,
};
use taylor_sph::scenario::ScenarioDoc;
use taylor_sph::AnyScenario;

/// The shipped scenario `name`, its spelling forgotten.
fn read(name: &str) -> AnyScenario {
    let text = std::fs::read_to_string(scenario(name)).unwrap();
    let doc: ScenarioDoc = toml::from_str(&text).unwrap();
    let mut any = AnyScenario::try_from(doc).unwrap();
    taylor_sph::with_dimension!(&mut any, s => s.spelling = Default::default());
    any
}

#[test]
fn shipped_scenarios_are_the_papers_problems() {
    let one = AnyScenario::One;
    assert_eq!(read("stability_bar.toml"), one(stability_bar()));
    assert_eq!(read("dyka_bar.toml"), one(dyka_bar()));
    assert_eq!(
        read("smooth_pulse_bar.toml"),
        one(smooth_pulse_bar(201, 1.0, 0.5))
    );
    assert_eq!(read("damage_bar.toml"), one(damage_bar()));
    assert_eq!(
        read("damage_bar_viscoplastic.toml"),
        one(damage_bar_viscoplastic())
    );
    assert_eq!(read("damage_bar_elastic.toml"), one(damage_bar_elastic()));
    let two = AnyScenario::Two;
    assert_eq!(read("plane_p_wave.toml"), two(plane_p_wave()));
    assert_eq!(read("cantilever.toml"), two(cantilever()));
    assert_eq!(read("damage_plate.toml"), two(damage_plate()));
    assert_eq!(read("compression_band.toml"), two(compression_band(41)));
    assert_eq!(
        read("compression_band_rate_independent.toml"),
        two(compression_band_rate_independent(41))
    );
    assert_eq!(
        read("solid_p_wave.toml"),
        AnyScenario::Three(solid_p_wave(0))
    );
    assert_eq!(
        read("compression_band_solid.toml"),
        AnyScenario::Three(compression_band_solid(41))
    );
    assert_eq!(
        read("notched_band_solid.toml"),
        AnyScenario::Three(notched_band_solid(41))
    );
    assert_eq!(
        read("patch_impact_solid.toml"),
        AnyScenario::Three(patch_impact_solid(41))
    );
    assert_eq!(
        read("solid_s_wave.toml"),
        AnyScenario::Three(solid_s_wave(1, 2))
    );
}
