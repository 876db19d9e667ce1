//! Zones of material: a part of a body with other inelastic keys.

use super::plane_materials::{damage_material, softening_material, Path};
use taylor_sph::geometry::Shape;
use taylor_sph::material::{Material, ZoneSpec, ZoneValues};
use taylor_sph::Simulation;

/// The zone's keys of `material`, and the body's: f0 and γ twice the zone's.
fn zone_and_body(material: &Material) -> (ZoneValues, Material) {
    let mut body = material.clone();
    let viscoplastic = match &mut body {
        Material::Viscoplastic(m) => m,
        Material::ViscoplasticDamage(m) => &mut m.viscoplastic,
        Material::Elastic(_) => unreachable!("the materials here are inelastic"),
    };
    let zone = ZoneValues {
        yield_stress: Some(viscoplastic.yield_stress),
        fluidity: Some(viscoplastic.fluidity),
        ..Default::default()
    };
    viscoplastic.yield_stress *= 2.0;
    viscoplastic.fluidity *= 2.0;
    (zone, body)
}

/// A zone over the whole body makes it a body of the zone's material, to the
/// bit: every real and virtual particle reads the zone's model (through the
/// zones' dispatch, where the body alone is compiled for its model), through
/// yield, softening and failure.
#[test]
fn a_zone_over_the_whole_body_gives_the_bits_of_its_material() {
    for (material, end) in [(damage_material(), 2.5e-4), (softening_material(), 2.5e-4)] {
        let plain = Path::UniaxialStrain.scenario(material.clone(), 1.0, end);
        let (values, body) = zone_and_body(&material);
        let zone = ZoneSpec {
            shape: Shape::Box([[-1.0, 1.0], [-1.0, 1.0]]),
            values,
        };
        let mut zoned = plain.clone();
        zoned.material = body.clone();
        zoned.zone = vec![zone];
        let mut without = plain.clone();
        without.material = body;
        let mut runs =
            [&plain, &zoned, &without].map(|s| Simulation::try_from(s).expect("a valid body"));
        let mut differed = false;
        for _ in 0..runs[0].plan().steps {
            for run in &mut runs {
                run.step().expect("a stable step");
            }
            let [plain, zoned, without] = [0, 1, 2].map(|r| runs[r].state());
            assert_eq!(zoned.stress(), plain.stress());
            assert_eq!(zoned.velocity(), plain.velocity());
            assert_eq!(zoned.kappa(), plain.kappa());
            assert_eq!(zoned.damage(), plain.damage());
            assert_eq!(zoned.failed(), plain.failed());
            differed |= without.stress() != plain.stress();
        }
        assert!(runs[0].state().kappa()[0] > 1e-3, "past yield");
        // The body's own material goes another way.
        assert!(differed);
    }
}
