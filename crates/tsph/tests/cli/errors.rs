//! Bad input: exit code 2 and one message naming the file, the line and the key.

use crate::{edited, line_of, scenario, tsph};
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;

fn refused(file: &std::path::Path, expected: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let mut assert = tsph()
        .arg("run")
        .arg(file)
        .arg("--out")
        .arg(dir.path().join("out"))
        .assert()
        .code(2);
    for e in expected {
        assert = assert.stderr(contains(*e));
    }
    assert.stderr(contains("panicked").not());
    assert!(
        !dir.path().join("out").exists(),
        "nothing is written for bad input"
    );
}

#[test]
fn an_unknown_key_is_named_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "dyka_bar.toml",
        "particles = 41",
        "particles = 41\nparticle_count = 3",
    );
    let at = format!(
        "dyka_bar.toml:{}:1",
        line_of("dyka_bar.toml", "particles = 41") + 1
    );
    refused(
        &file,
        &[&at, "unknown field `particle_count`", "`particles`"],
    );
}

#[test]
fn a_wrong_type_is_named_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "dyka_bar.toml",
        "particles = 41",
        "particles = \"many\"",
    );
    let at = format!(
        "dyka_bar.toml:{}:",
        line_of("dyka_bar.toml", "particles = 41")
    );
    refused(&file, &[&at, "invalid type", "\"many\""]);
}

#[test]
fn a_missing_key_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "dyka_bar.toml",
        "length = 0.1333       # m\n",
        "",
    );
    refused(&file, &["dyka_bar.toml:", "missing field `length`"]);
}

#[test]
fn malformed_toml_is_placed() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(dir.path(), "dyka_bar.toml", "[kernel]", "[kernel");
    let at = format!("dyka_bar.toml:{}:", line_of("dyka_bar.toml", "[kernel]"));
    refused(&file, &[&at]);
}

#[test]
fn a_physically_invalid_value_names_its_key_line_and_range() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "dyka_bar.toml",
        "density = 7833.0",
        "density = -7833.0",
    );
    let at = format!(
        "dyka_bar.toml:{}:",
        line_of("dyka_bar.toml", "density = 7833.0")
    );
    refused(&file, &[&at, "`material.density` = -7833", "> 0"]);
}

#[test]
fn a_courant_number_above_one_is_refused_with_the_largest_stable_step() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "stability_bar.toml",
        "courant = 1.0",
        "courant = 1.2",
    );
    let at = format!(
        "stability_bar.toml:{}:",
        line_of("stability_bar.toml", "courant = 1.0")
    );
    refused(&file, &[&at, "C = 1.2000 > 1", "1.000000e-4 s", "diverges"]);
}

#[test]
fn an_unknown_boundary_type_lists_the_accepted_ones() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "dyka_bar.toml",
        "type = \"free\"",
        "type = \"clamped\"",
    );
    refused(
        &file,
        &[
            "dyka_bar.toml:",
            "clamped",
            "free",
            "fixed",
            "velocity",
            "stress",
        ],
    );
}

#[test]
fn a_missing_scenario_file_is_bad_input() {
    refused(
        &scenario("no_such_file.toml"),
        &["no_such_file.toml", "cannot read"],
    );
}

#[test]
fn a_key_that_the_chosen_model_does_not_use_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "damage_bar_viscoplastic.toml",
        "fluidity = 5.0",
        "fluidity = 5.0\ndamage_alpha = 5000.0",
    );
    refused(
        &file,
        &[
            "damage_bar_viscoplastic.toml:",
            "unknown field `damage_alpha`",
            "`fluidity`",
        ],
    );
}

#[test]
fn a_stiff_viscoplastic_source_is_refused_with_the_largest_stable_step() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "damage_bar.toml",
        "fluidity = 5.0 ",
        "fluidity = 500.0 ",
    );
    refused(&file, &["damage_bar.toml:", "relaxation time", "use dt <="]);
}
