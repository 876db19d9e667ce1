//! Invalid scenarios are refused with the key at fault, never run into a NaN.

use taylor_sph::material::{Elastic, Material};
use taylor_sph::problems::stability_bar;
use taylor_sph::{InputError, Simulation};

fn elastic(density: f64, young_modulus: f64) -> Material {
    Material::Elastic(Elastic {
        density,
        young_modulus,
        poisson_ratio: None,
    })
}

fn refused(edit: impl FnOnce(&mut taylor_sph::Scenario<1>)) -> InputError {
    let mut s = stability_bar();
    edit(&mut s);
    Simulation::try_from(&s).expect_err("scenario must be refused")
}

#[test]
fn courant_above_one_is_refused_unless_allowed() {
    let err = refused(|s| s.time.courant = Some(1.2));
    assert!(matches!(err, InputError::Unstable { .. }), "{err}");
    assert_eq!(err.key(), "time.courant");
    let mut s = stability_bar();
    s.time.courant = Some(1.2);
    let allowed = taylor_sph::Checks {
        stability: taylor_sph::scenario::Stability::AllowUnstable,
        memory: None,
    };
    assert!(Simulation::build(&s, &allowed).is_ok());
}

#[test]
fn a_support_too_small_to_reach_the_other_set_names_h_over_dx() {
    let err = refused(|s| s.kernel.h_over_dx = 0.25);
    assert_eq!(err.key(), "kernel.h_over_dx");
    assert!(err.to_string().contains("0.25"), "{err}");
}

#[test]
fn out_of_range_values_name_their_keys() {
    let key = |edit: fn(&mut taylor_sph::Scenario<1>)| refused(edit).key().to_string();
    assert_eq!(key(|s| s.body.size[0] = -1.0), "body.size[0]");
    assert_eq!(key(|s| s.body.particles[0] = 2), "body.particles");
    assert_eq!(key(|s| s.time.end = 0.0), "time.end");
    assert_eq!(key(|s| s.time.dt = Some(1e-5)), "time");
    assert_eq!(key(|s| s.output.probes[1] = [1.5]), "output.probes[1][0]");
    assert_eq!(key(|s| s.output.snapshots[0] = 1.0), "output.snapshots[0]");
    assert_eq!(
        key(|s| s.material = elastic(f64::NAN, 1.0)),
        "material.density"
    );
    assert_eq!(
        key(|s| s.material = elastic(1.0, 0.0)),
        "material.young_modulus"
    );
}

/// With `time.source = "explicit"`; by default (`auto`) the same scenario is
/// accepted, and so are a collocated scheme's, which integrates explicitly
/// and keeps the guard.
#[test]
fn a_source_that_relaxes_faster_than_the_step_is_refused_with_the_largest_stable_step() {
    use taylor_sph::material::Material;
    use taylor_sph::material::SourceIntegration;
    use taylor_sph::problems::{damage_bar, section_4_3_material};
    use taylor_sph::scheme::SchemeKind;
    let mut s = damage_bar();
    assert!(Simulation::try_from(&s).is_ok());
    let mut m = section_4_3_material();
    m.viscoplastic.fluidity = 50.0;
    s.material = Material::ViscoplasticDamage(m);
    assert!(
        Simulation::try_from(&s).is_ok(),
        "auto takes backward Euler"
    );
    let mut collocated = s.clone();
    collocated.scheme = SchemeKind::SphRk4;
    assert!(matches!(
        Simulation::try_from(&collocated),
        Err(InputError::StiffSource { .. })
    ));
    collocated.time.source = SourceIntegration::Implicit;
    assert_eq!(
        Simulation::try_from(&collocated).unwrap_err().key(),
        "time.source"
    );
    s.time.source = SourceIntegration::Explicit;
    let err = Simulation::try_from(&s).unwrap_err();
    let InputError::StiffSource { dt, dt_max, .. } = err else {
        panic!("{err}")
    };
    assert!(dt_max < dt);
    assert!(err.to_string().contains("material.fluidity"), "{err}");
    // The named step passes the guard.
    s.time.courant = None;
    s.time.dt = Some(0.99 * dt_max);
    assert!(Simulation::try_from(&s).is_ok());
}

#[test]
fn keys_of_the_inelastic_models_are_checked() {
    use taylor_sph::material::{Material, ViscoplasticDamage};
    use taylor_sph::problems::{damage_bar, section_4_3_material};
    let with = |edit: fn(&mut ViscoplasticDamage)| {
        let mut m = section_4_3_material();
        edit(&mut m);
        let mut s = damage_bar();
        s.material = Material::ViscoplasticDamage(m);
        Simulation::try_from(&s).unwrap_err().key().to_string()
    };
    assert_eq!(
        with(|m| m.viscoplastic.yield_stress = 0.0),
        "material.yield_stress"
    );
    assert_eq!(
        with(|m| m.viscoplastic.fluidity = -1.0),
        "material.fluidity"
    );
    assert_eq!(with(|m| m.viscoplastic.exponent = 0.5), "material.exponent");
    assert_eq!(with(|m| m.damage_alpha = 0.0), "material.damage_alpha");
    assert_eq!(
        with(|m| m.damage_threshold = -1e-4),
        "material.damage_threshold"
    );
    assert_eq!(
        with(|m| m.critical_damage = 1.5),
        "material.critical_damage"
    );
    assert_eq!(
        with(|m| m.viscoplastic.hardening_modulus = f64::INFINITY),
        "material.hardening_modulus"
    );
}

/// The memory a run needs at least: section 4.3 has 201 particles, 775 steps,
/// 3 probes and 8 snapshots, with samples of seven f64.
#[test]
fn the_memory_a_run_needs_counts_the_bar_the_probes_at_every_step_and_the_snapshots() {
    let s = taylor_sph::problems::damage_bar();
    let plan = s.plan(Default::default()).unwrap();
    assert_eq!(plan.steps, 775);
    let need = s.memory_needed(&plan);
    assert_eq!(need.particles, 201.0 * 90.0);
    assert_eq!(need.probes, 776.0 * 3.0 * 56.0);
    assert_eq!(need.snapshots, 8.0 * 201.0 * 56.0);
    assert_eq!(need.total(), need.particles + need.probes + need.snapshots);
    // A lower bound: the bar a simulation holds is at least its two states.
    let sim = Simulation::try_from(&s).unwrap();
    let state = sim.state();
    let fields = [
        &state.stress()[0],
        &state.velocity()[0],
        &state.strain()[0],
        state.kappa(),
        state.damage(),
    ];
    let one_state = fields.iter().map(|f| 8 * f.len()).sum::<usize>() + state.failed().len();
    assert!(need.particles <= (2 * one_state + 8 * 201) as f64);
}

#[test]
fn a_poisson_ratio_on_a_bar_is_refused_naming_its_key() {
    let err = refused(|s| {
        if let Material::Elastic(m) = &mut s.material {
            m.poisson_ratio = Some(0.3);
        }
    });
    assert_eq!(err.key(), "material.poisson_ratio");
    assert!(err.to_string().contains("uniaxial stress"), "{err}");
}
