//! `tsph run`: what it writes, and that it never overwrites or half-writes.

use crate::{edited, scenario, tsph};
use predicates::prelude::PredicateBooleanExt;

fn lines(path: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(String::from)
        .collect()
}

#[test]
fn run_writes_probes_snapshots_and_a_summary_with_the_exact_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    tsph()
        .args([
            "run",
            scenario("stability_bar.toml").to_str().unwrap(),
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let probes = lines(&out.join("probes.csv"));
    assert_eq!(probes[0], "t,x,sigma,v,eps,kappa,damage");
    // Two probes at every one of the 75 steps and at t = 0.
    assert_eq!(probes.len(), 1 + 2 * 76);
    assert_eq!(probes[1], "0.0,0.5,0.0,0.0,0.0,0.0,0.0");
    let snapshots = lines(&out.join("snapshots.csv"));
    assert_eq!(snapshots[0], "t,x,sigma,v,eps,kappa,damage");
    assert_eq!(snapshots.len(), 1 + 4 * 51);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    assert_eq!(summary["steps"], 75);
    assert_eq!(summary["dx"], 0.02);
    assert_eq!(summary["courant"], 1.0);
    assert_eq!(summary["wave_speed"], 200.0);
    let first = &summary["snapshots"][0];
    assert_eq!(first["step"], 20);
    assert!((first["l2_velocity_error"].as_f64().unwrap() - 0.22087442739369798).abs() < 1e-9);
    assert!(summary["wall_seconds"].as_f64().unwrap() >= 0.0);
    assert!(!out.read_dir().unwrap().any(|e| e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with('.')));
}

#[test]
fn a_non_empty_output_directory_is_refused_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("notes.txt"), "mine").unwrap();
    let run = || {
        let mut cmd = tsph();
        cmd.args(["run", scenario("dyka_bar.toml").to_str().unwrap(), "--out"])
            .arg(dir.path());
        cmd
    };
    run()
        .assert()
        .code(2)
        .stderr(predicates::str::contains("not empty").and(predicates::str::contains("--force")));
    assert!(!dir.path().join("summary.json").exists());
    run().arg("--force").assert().success();
    assert!(dir.path().join("summary.json").exists());
    assert_eq!(
        std::fs::read_to_string(dir.path().join("notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn a_diverging_run_exits_1_says_when_and_where_and_keeps_the_last_finite_state() {
    let dir = tempfile::tempdir().unwrap();
    // Nearest-neighbour stencils diverge for C > 1 (docs/theory.md).
    let file = edited(
        dir.path(),
        "stability_bar.toml",
        "courant = 1.0",
        "courant = 1.5",
    );
    let out = dir.path().join("out");
    tsph()
        .arg("run")
        .arg(&file)
        .args(["--set", "kernel.h_over_dx=0.6", "--allow-unstable", "--out"])
        .arg(&out)
        .assert()
        .code(1)
        .stderr(
            predicates::str::contains("diverged at step").and(predicates::str::contains("x = ")),
        );
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"failed\""));
    for name in [
        "probes.csv",
        "snapshots.csv",
        "last_state.csv",
        "summary.json",
    ] {
        let text = std::fs::read_to_string(out.join(name))
            .unwrap()
            .to_lowercase();
        assert!(
            !text.contains("nan") && !text.contains("inf"),
            "{name} holds a non-finite value"
        );
    }
    assert_eq!(lines(&out.join("last_state.csv")).len(), 1 + 51);
}

#[test]
fn the_damage_bar_reports_its_first_failure_peak_damage_and_energy_account() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    tsph()
        .args([
            "run",
            scenario("damage_bar.toml").to_str().unwrap(),
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["first_failure"]["x"], 2.0);
    assert_eq!(summary["peak_damage"]["value"], 1.0);
    for key in [
        "kinetic",
        "elastic",
        "dissipated",
        "boundary_work",
        "relative_imbalance",
    ] {
        assert!(summary["energy"][key].is_f64(), "{key}");
    }
    // No exact solution for an inelastic bar.
    assert!(summary["snapshots"][0]["l2_velocity_error"].is_null());
    let probes = lines(&out.join("probes.csv"));
    assert_eq!(probes.len(), 1 + 3 * 776);
}
