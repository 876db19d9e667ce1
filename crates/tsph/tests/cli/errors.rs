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
        &[
            &at,
            "`bar.particle_count`: unknown field `particle_count`",
            "`particles`",
        ],
    );
}

#[test]
fn a_key_that_a_free_or_fixed_end_does_not_have_is_refused() {
    // A free end has no history: a `history` left there is a mistake, not
    // something to ignore.
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "dyka_bar.toml",
        "type = \"free\"",
        "type = \"free\"\nhistory = { shape = \"step\", amplitude = 1.0 }",
    );
    let at = format!(
        "dyka_bar.toml:{}:",
        line_of("dyka_bar.toml", "type = \"free\"") + 1
    );
    refused(&file, &[&at, "`left.history`: unknown field `history`"]);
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
    refused(&file, &[&at, "`bar.particles`: invalid type", "\"many\""]);
}

/// Inside the internally tagged tables (the material, the histories) the
/// parser places an error at the table; the message still names the key, at
/// its own line.
#[test]
fn a_wrong_type_inside_the_material_names_its_key_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "damage_bar.toml",
        "fluidity = 5.0",
        "fluidity = \"fast\"",
    );
    let at = format!(
        "damage_bar.toml:{}:",
        line_of("damage_bar.toml", "fluidity = 5.0")
    );
    refused(
        &file,
        &[&at, "`material.fluidity`: invalid type: string \"fast\""],
    );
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
    refused(
        &file,
        &["dyka_bar.toml:", "`bar.length`: missing field `length`"],
    );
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
            "`left.type`: unknown variant `clamped`",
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

/// The damage bar with a fluidity 100 times its own, whose relaxation time
/// (1.1e-7 s) is a 24th of dt, and `extra` in its `[time]` table.
fn stiff_damage_bar(dir: &std::path::Path, extra: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(scenario("damage_bar.toml")).unwrap();
    let text = text
        .replacen("fluidity = 5.0 ", "fluidity = 500.0 ", 1)
        .replacen("[time]\n", &format!("[time]\n{extra}\n"), 1);
    let path = dir.join("damage_bar.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_stiff_explicit_source_is_refused_with_the_largest_stable_step() {
    let dir = tempfile::tempdir().unwrap();
    let file = stiff_damage_bar(dir.path(), "source = \"explicit\"");
    refused(
        &file,
        &[
            "damage_bar.toml:",
            "relaxation time",
            "use dt <=",
            "`time.source` = \"auto\"",
        ],
    );
}

/// By default (`auto`) the stiff bar runs, its stiff points by backward Euler,
/// and `tsph check` says so; a collocated scheme refuses `implicit`.
#[test]
fn a_stiff_source_runs_by_backward_euler_and_check_says_where() {
    let dir = tempfile::tempdir().unwrap();
    let file = stiff_damage_bar(dir.path(), "");
    tsph().arg("check").arg(&file).assert().success().stdout(
        contains("source     auto: backward Euler where").and(contains(
            "shortest relaxation time 1.110e-7 s = 4.30e-2 dt (backward Euler from yield on)",
        )),
    );
    let out = dir.path().join("out");
    tsph()
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    let collocated = stiff_damage_bar(dir.path(), "source = \"implicit\"");
    let text = std::fs::read_to_string(&collocated).unwrap();
    std::fs::write(&collocated, format!("scheme = \"sph-rk4\"\n{text}")).unwrap();
    refused(
        &collocated,
        &["time.source", "integrates its sources explicitly"],
    );
}

/// One scenario line replaced: exit code 2, the line of the key, and the message.
fn refused_edit(name: &str, find: &str, replace: &str, expected: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(dir.path(), name, find, replace);
    let at = format!("{name}:{}:", line_of(name, find));
    let mut all = vec![at.as_str()];
    all.extend_from_slice(expected);
    refused(&file, &all);
}

/// A body of 2D `size` given three counts of particles is refused, naming
/// `body.particles` at its line, before anything is written.
#[test]
fn particles_of_another_length_than_the_size_are_refused() {
    refused_edit(
        "plane_p_wave.toml",
        "particles = [101, 11]",
        "particles = [101, 11, 5]",
        &["`body.particles`", "has 3 entries and `body.size` 2"],
    );
}

#[test]
fn every_class_of_physically_invalid_value_is_refused_with_its_key_and_range() {
    let s = "stability_bar.toml";
    refused_edit(
        s,
        "length = 1.0 ",
        "length = 0.0 ",
        &["`bar.length` = 0", "> 0"],
    );
    refused_edit(
        s,
        "particles = 51",
        "particles = 2",
        &["`bar.particles` = 2", "at least 3"],
    );
    refused_edit(
        s,
        "h_over_dx = 1.5",
        "h_over_dx = 0.2",
        &["`kernel.h_over_dx` = 0.2", "(0.25, 10]"],
    );
    refused_edit(
        s,
        "young_modulus = 8.0e7",
        "young_modulus = 0.0",
        &["`material.young_modulus` = 0"],
    );
    refused_edit(s, "end = 7.5e-3", "end = -1.0", &["`time.end` = -1", "> 0"]);
    let dir = tempfile::tempdir().unwrap();
    let both = edited(dir.path(), s, "courant = 1.0", "courant = 1.0\ndt = 1e-4");
    let table = format!("{s}:{}:", line_of(s, "[time]"));
    refused(&both, &[&table, "`time`", "exactly one of `courant`"]);
    refused_edit(
        s,
        "probes = [0.5, 1.0]",
        "probes = [0.5, 1.5]",
        &["`output.probes[1]` = 1.5", "on the bar"],
    );
    refused_edit(
        s,
        "snapshots = [2.0e-3,",
        "snapshots = [2.0e-2,",
        &["`output.snapshots[0]`", "time.end"],
    );
    refused_edit(
        s,
        "history = { shape = \"pulse\", amplitude = 1.0, duration = 2.5e-3 }",
        "history = { shape = \"pulse\", amplitude = 1.0, duration = 0.0 }",
        &["`left.history.duration` = 0"],
    );
    refused_edit(
        s,
        "history = { shape = \"pulse\", amplitude = 1.0, duration = 2.5e-3 }",
        "history = { shape = \"table\", times = [0.0, 2e-3, 1e-3], values = [0.0, 1.0, 0.0] }",
        &["`left.history.times[2]` = 0.001", "increase strictly"],
    );
    refused_edit(
        s,
        "history = { shape = \"pulse\", amplitude = 1.0, duration = 2.5e-3 }",
        "history = { shape = \"table\", times = [0.0, 2e-3], values = [0.0, 1.0, 0.0] }",
        &[
            "`left.history.values`",
            "`times` has 2 entries and `values` 3",
        ],
    );
    let d = "dyka_bar.toml";
    refused_edit(
        d,
        "to = 0.033325",
        "to = 0.2",
        &["`initial[0].to` = 0.2", "(from = 0, 0.1333]"],
    );
}

#[test]
fn an_unknown_history_shape_lists_the_accepted_ones() {
    let dir = tempfile::tempdir().unwrap();
    let file = edited(
        dir.path(),
        "stability_bar.toml",
        "shape = \"pulse\"",
        "shape = \"ramp\"",
    );
    refused(
        &file,
        &[
            "`left.history.shape`: unknown variant `ramp`",
            "constant",
            "pulse",
            "smooth-pulse",
            "table",
        ],
    );
}

mod fuzz {
    //! No input may cause a panic: numbers of a valid scenario replaced by
    //! arbitrary values, including strings, and checked (not run, to bound the
    //! work), give exit code 0 or 2 and a message.

    use crate::{scenario, tsph};
    use proptest::prelude::*;

    fn value() -> impl Strategy<Value = String> {
        prop_oneof![
            any::<f64>().prop_map(|v| format!("{v:e}")),
            (-1e3f64..1e3).prop_map(|v| format!("{v}")),
            Just("0".to_string()),
            Just("-1".to_string()),
            Just("1e308".to_string()),
            Just("\"text\"".to_string()),
            Just("[]".to_string()),
            Just("nan".to_string()),
            Just("inf".to_string()),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn mutated_scenarios_never_panic(
            line in 0usize..200,
            replacement in value(),
        ) {
            let text = std::fs::read_to_string(scenario("damage_bar.toml")).unwrap();
            let lines: Vec<&str> = text.lines().collect();
            // Replace the value of the k-th `key = value` line (the particle count
            // is left alone: a valid huge bar is work, not an error).
            let candidates: Vec<usize> = (0..lines.len())
                .filter(|&i| lines[i].contains(" = ") && !lines[i].starts_with('#') && !lines[i].contains("particles"))
                .collect();
            let i = candidates[line % candidates.len()];
            let key = lines[i].split(" = ").next().unwrap();
            let mut mutated: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            mutated[i] = format!("{key} = {replacement}");
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("fuzz.toml");
            std::fs::write(&path, mutated.join("\n")).unwrap();
            let out = tsph().arg("check").arg(&path).output().unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr);
            prop_assert!(!stderr.contains("panicked"), "{}: {stderr}", mutated[i]);
            let code = out.status.code();
            prop_assert!(code == Some(0) || (code == Some(2) && stderr.starts_with("error: ")), "{}: {code:?} {stderr}", mutated[i]);
        }
    }
}

/// A count that would measure or run nothing is refused before any work.
#[test]
fn counts_that_would_do_nothing_are_refused() {
    for (args, expected) in [
        (
            vec!["bench", "--max-particles", "999"],
            "999 is not in 1000..",
        ),
        (vec!["bench", "--repeat", "0"], "0 is not in 1.."),
        (vec!["bench", "--steps", "0"], "0 is not in 1.."),
        (vec!["bench", "--triad-elements", "0"], "0 is not in 1.."),
    ] {
        tsph()
            .args(&args)
            .assert()
            .code(2)
            .stdout("")
            .stderr(contains(expected));
    }
    let dir = tempfile::tempdir().unwrap();
    tsph()
        .arg("sweep")
        .arg(scenario("stability_bar.toml"))
        .args(["--vary", "kernel.h_over_dx=0.6", "--jobs", "0", "--out"])
        .arg(dir.path().join("s"))
        .assert()
        .code(2)
        .stderr(contains("'--jobs <JOBS>': 0 is not in 1.."));
    assert!(!dir.path().join("s").exists());
}

/// A fit's target off the bar, or before t = 0, is blamed on --target.
#[test]
fn a_fit_target_off_the_bar_or_before_the_start_names_the_target() {
    for target in ["damage@9.0:1.5e-3=0.94", "damage@2.0:-1e-3=0.94"] {
        tsph()
            .arg("fit")
            .arg(scenario("damage_bar.toml"))
            .args(["--target", target, "--free", "material.fluidity=0.3:1.5"])
            .assert()
            .code(2)
            .stderr(
                contains(format!(
                    "--target {target}: the place must lie on the bar, in [0, 2] m"
                ))
                .and(contains("probes").not()),
            );
    }
}

/// A bar that cannot fit in memory is refused before anything is allocated,
/// with the line of `bar.particles`, instead of an allocation failure.
#[test]
fn a_bar_too_large_for_the_memory_is_refused_before_it_is_built() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("huge.toml");
    let text = "[bar]\nlength = 1.0\nparticles = 4000000000\n[kernel]\nh_over_dx = 0.6\n\
                [material]\nmodel = \"elastic\"\ndensity = 1.0\nyoung_modulus = 1.0\n\
                [time]\ncourant = 1.0\nend = 1e-9\n[left]\ntype = \"fixed\"\n[right]\ntype = \"free\"\n";
    std::fs::write(&file, text).unwrap();
    // 4e9 particles of at least 90 bytes: 360 GB. Without /proc/meminfo (not
    // Linux) there is no check, and a machine with that much memory free would
    // build the bar instead.
    let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
    if meminfo.is_empty() || available_kb(&meminfo) > 3.0e8 {
        return;
    }
    refused(
        &file,
        &[
            "huge.toml:3:13: `bar.particles`: 4000000000",
            "needs at least 360.0 GB",
            "use fewer particles",
        ],
    );
    // The benchmark's largest bar, 1e9 particles: 90 GB.
    if available_kb(&meminfo) < 8.0e7 {
        tsph()
            .args(["bench", "--max-particles", "1000000000"])
            .assert()
            .code(2)
            .stdout("")
            .stderr(contains(
                "--max-particles 1000000000: `body.particles`: 1000000001: the run needs at least 90.0 GB",
            ));
    }
}

/// A body of 3.6e9 sites needs at least 698 GB (194 bytes a site): refused
/// with the key `body.particles` before anything is built or written.
#[test]
fn a_body_too_large_for_the_memory_is_refused_before_it_is_built() {
    let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
    if meminfo.is_empty() || available_kb(&meminfo) > 6.0e8 {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    tsph()
        .args(["run", crate::scenario("plane_p_wave.toml").to_str().unwrap()])
        .args(["--set", "body.particles=[60000, 60000]"])
        .args(["--set", "output.snapshots=[]", "--set", "time.end=1e-6"])
        .args(["-q", "--out"])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(contains(
            "`body.particles`: [60000, 60000]: the run needs at least 698.4 GB of memory (the body 698.4 GB,",
        ));
    assert!(!out.exists());
}

fn available_kb(meminfo: &str) -> f64 {
    meminfo
        .lines()
        .find_map(|l| l.strip_prefix("MemAvailable:"))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .unwrap_or(0.0)
}

/// `kernel.hourglass` outside [0, 1], in a bar (no hourglass mode) and with
/// a collocated scheme (no two particle sets) is refused at its line.
#[test]
fn an_hourglass_control_that_cannot_be_is_refused_at_its_line() {
    refused_edit(
        "patch_impact_solid.toml",
        "hourglass = 1.0 ",
        "hourglass = 1.5 ",
        &["`kernel.hourglass` = 1.5", "must be in [0, 1]"],
    );
    let dir = tempfile::tempdir().unwrap();
    let bar = edited(
        dir.path(),
        "stability_bar.toml",
        "h_over_dx = 1.5",
        "hourglass = 0.5\nh_over_dx = 1.5",
    );
    let line = line_of("stability_bar.toml", "h_over_dx = 1.5");
    refused(
        &bar,
        &[
            &format!("stability_bar.toml:{line}:"),
            "`kernel.hourglass`",
            "a bar has no hourglass mode",
        ],
    );
    let collocated = edited(
        dir.path(),
        "plane_p_wave.toml",
        "h_over_dx = 0.6",
        "hourglass = 0.5\nh_over_dx = 0.6",
    );
    let text = std::fs::read_to_string(&collocated).unwrap();
    std::fs::write(&collocated, format!("scheme = \"sph-rk2\"\n{text}")).unwrap();
    refused(
        &collocated,
        &["`kernel.hourglass`", "use `scheme` = \"taylor\""],
    );
}
