//! `tsph check`, `tsph sweep`, `tsph plot` and `tsph run --plot` as a user runs them.

use crate::{scenario, tsph};
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;
use std::path::Path;

fn has_figure(dir: &Path, stem: &str) {
    for ext in ["svg", "png"] {
        let path = dir.join(format!("{stem}.{ext}"));
        let bytes =
            std::fs::read(&path).unwrap_or_else(|_| panic!("{} is missing", path.display()));
        assert!(bytes.len() > 1000, "{} is nearly empty", path.display());
    }
}

#[test]
fn check_prints_what_the_run_would_be() {
    tsph()
        .arg("check")
        .arg(scenario("damage_bar.toml"))
        .assert()
        .success()
        .stdout(
            contains("dx = 1.000000e-2 m")
                .and(contains("dt = 2.581989e-6 s, C = 1.0000, 775 steps"))
                .and(contains("c = 3872.98"))
                .and(contains(
                    "real -> virtual: 2 to 2 neighbours; virtual -> real: 1 to 2 neighbours",
                ))
                .and(contains("memory"))
                .and(contains("relaxation time"))
                .and(contains("stability  stable")),
        );
}

/// On bodies, `tsph check` names the limit that applies (the free corners'
/// of the cantilever, by its ν and shorter side) and cautions where the
/// boundary grows at every C: the plate's hole, and free edges read by wider
/// stencils; the plane P wave, with rollers and h/dx = 0.6, has neither.
#[test]
fn check_names_the_free_corner_limit_and_cautions_on_slowly_growing_boundaries() {
    let check = |file: &str, set: &[&str]| {
        let mut cmd = tsph();
        cmd.arg("check").arg(scenario(file));
        for s in set {
            cmd.args(["--set", s]);
        }
        let out = cmd.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let cantilever = check("cantilever.toml", &[]);
    assert!(cantilever.contains(
        "C = 0.9000 <= 0.9941, the limit of a body with free corners at nu = 0.3975 and 11 \
         particles across"
    ));
    assert!(!cantilever.contains("caution"));
    assert!(!check("plate_with_hole.toml", &[]).contains("caution"));
    assert!(check("cantilever.toml", &["kernel.h_over_dx=1.0"])
        .contains("caution    free edges read by stencils wider than the nearest neighbours"));
    assert!(!check("plane_p_wave.toml", &[]).contains("caution"));
}

#[test]
fn check_states_the_exactness_of_nearest_neighbour_stencils_at_courant_one() {
    tsph()
        .arg("check")
        .arg(scenario("dyka_bar.toml"))
        .assert()
        .success()
        .stdout(contains("exact for the elastic bar"));
}

#[test]
fn check_refuses_courant_above_one_and_warns_when_allowed() {
    let args = |extra: &[&str]| {
        let mut cmd = tsph();
        cmd.arg("check")
            .arg(scenario("stability_bar.toml"))
            .args(["--set", "time.courant=1.3"])
            .args(extra);
        cmd
    };
    args(&[])
        .assert()
        .code(2)
        .stderr(contains("C = 1.3000 > 1"));
    args(&["--allow-unstable"])
        .assert()
        .success()
        .stdout(contains("UNSTABLE: C > 1 diverges"));
}

#[test]
fn sweep_tabulates_every_combination_with_refused_runs_marked() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    tsph()
        .arg("sweep")
        .arg(scenario("stability_bar.toml"))
        .args([
            "--vary",
            "kernel.h_over_dx=0.6,1.5",
            "--vary",
            "time.courant=0.5:1.5:0.5",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("kernel.h_over_dx,time.courant,status,dx,dt,courant,steps"));
    assert!(lines[0].contains("l2_velocity_error@0.0075,energy_error@0.0075"));
    assert_eq!(lines.len(), 1 + 6);
    assert!(lines[1].starts_with("0.6,0.5,completed,"));
    assert!(lines[3]
        .starts_with("0.6,1.5,\"refused: `time.courant` gives a Courant number C = 1.5000 > 1"));
    // h/dx = 0.6 at C = 1 is exact: the last column of errors is round-off.
    let exact: Vec<&str> = lines[2].split(',').collect();
    let l2: f64 = exact[exact.len() - 6].parse().unwrap();
    assert!(l2 < 1e-10, "{}", lines[2]);
    has_figure(&out, "sweep_kernel_h_over_dx");
    has_figure(&out, "sweep_time_courant");
}

#[test]
fn a_misspelt_sweep_key_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    tsph()
        .arg("sweep")
        .arg(scenario("stability_bar.toml"))
        .args(["--vary", "kernel.h_over=0.6,1.0", "--out"])
        .arg(dir.path().join("s"))
        .assert()
        .code(2)
        .stderr(contains("unknown field `h_over`"));
    tsph()
        .arg("sweep")
        .arg(scenario("stability_bar.toml"))
        .args(["--vary", "kernel.h_over_dx=1:0.5:0.1", "--out"])
        .arg(dir.path().join("s"))
        .assert()
        .code(2)
        .stderr(contains("start <= stop"));
}

#[test]
fn run_with_plot_draws_probes_snapshots_and_stress_strain() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    tsph()
        .arg("run")
        .arg(scenario("damage_bar.toml"))
        .arg("--plot")
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    for stem in ["probes", "snapshots", "stress_strain"] {
        has_figure(&out, stem);
    }
    let svg = std::fs::read_to_string(out.join("snapshots.svg")).unwrap();
    assert!(svg.contains("damage D (-)") && svg.contains("x (m)") && svg.contains("stress (Pa)"));
}

#[test]
fn plot_redraws_a_run_directory_with_the_exact_solution_overlaid() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    tsph()
        .arg("run")
        .arg(scenario("stability_bar.toml"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    assert!(!out.join("probes.svg").exists());
    tsph().arg("plot").arg(&out).assert().success();
    has_figure(&out, "probes");
    let svg = std::fs::read_to_string(out.join("probes.svg")).unwrap();
    assert!(svg.contains("exact") && svg.contains("t (s)") && svg.contains("velocity (m/s)"));
}

#[test]
fn plot_of_a_directory_without_results_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    tsph()
        .arg("plot")
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(contains("neither probes.csv"));
}

#[test]
fn help_explains_every_subcommand_with_an_example() {
    for sub in ["check", "run", "sweep", "plot"] {
        tsph()
            .args([sub, "--help"])
            .assert()
            .success()
            .stdout(contains("Example: tsph").and(contains("Usage: tsph")));
    }
    tsph()
        .arg("--help")
        .assert()
        .success()
        .stdout(contains("Examples:"));
}

#[test]
fn no_progress_bar_is_drawn_when_stderr_is_not_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    // About two seconds of work.
    tsph()
        .arg("run")
        .arg(scenario("smooth_pulse_bar.toml"))
        .args(["--set", "bar.particles=3201", "--out"])
        .arg(dir.path().join("r"))
        .assert()
        .success()
        .stderr(predicates::str::is_empty());
}

#[test]
fn paper_reproduces_section_4_with_its_report_figures_and_data() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    tsph()
        .args(["paper", "--quiet", "--out"])
        .arg(&out)
        .assert()
        .success()
        .stdout(contains("reproduced section 4 of the paper"));
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    for needle in [
        "| paper's claim | paper | ours | agree? |",
        "Table 1",
        "Table 2",
        "D_max = 0.94",
        "fig11_stress_strain.png",
    ] {
        assert!(report.contains(needle), "REPORT.md lacks {needle}");
    }
    for stem in [
        "fig03_dyka_c0606_stress",
        "fig04_05_dyka_c1",
        "fig06_table1_h",
        "fig07_table2_courant",
        "fig08_stress_at_l",
        "fig09_damage_along_bar",
        "fig10_damage_at_l",
        "fig11_stress_strain",
    ] {
        has_figure(&out, stem);
        let data = std::fs::read_to_string(out.join("data").join(format!("{stem}.csv"))).unwrap();
        assert!(
            data.starts_with("panel,series,x,y\n") && data.lines().count() > 10,
            "{stem}.csv"
        );
    }
    // A second run does not overwrite silently.
    tsph()
        .args(["paper", "--quiet", "--out"])
        .arg(&out)
        .assert()
        .code(2);
}

#[test]
fn compare_runs_every_scheme_on_the_same_bar() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    tsph()
        .arg("compare")
        .arg(scenario("dyka_bar.toml"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .stdout(
            contains("| taylor | completed |").and(contains("| sph-rk2 | diverged at step 145 |")),
        );
    let csv = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    assert!(csv.starts_with("scheme,status,steps,wall_seconds,front_width,overshoot,snapshot_t,l2_velocity_error,energy_error\n"));
    assert_eq!(
        csv.lines()
            .filter(|l| l.starts_with("sph-rk4,completed,152,"))
            .count(),
        4
    );
    has_figure(&out, "compare_probe");
    has_figure(&out, "compare_snapshot");
}

#[test]
fn an_unknown_scheme_lists_the_accepted_ones() {
    let dir = tempfile::tempdir().unwrap();
    tsph()
        .arg("run")
        .arg(scenario("dyka_bar.toml"))
        .args(["--set", "scheme=leapfrog", "--out"])
        .arg(dir.path().join("r"))
        .assert()
        .code(2)
        .stderr(contains("unknown variant `leapfrog`").and(contains("sph-rk4")));
}

/// The JSON report of a short `tsph bench` (5 steps, one repetition, a
/// triad of 1e5 elements) with `args` besides, which must succeed.
fn bench_json(args: &[&str]) -> serde_json::Value {
    let out = tsph()
        .arg("bench")
        .args(args)
        .args([
            "--steps",
            "5",
            "--repeat",
            "1",
            "--triad-elements",
            "100000",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn bench_reports_bandwidth_section_4_3_steps_per_second_and_memory_as_json() {
    const CASES: [&str; 3] = ["elastic", "damage", "flowing"];
    let report = bench_json(&["--max-particles", "1000"]);
    let triad = report["triad"].as_array().unwrap();
    assert_eq!(triad.len(), 2);
    assert!(triad
        .iter()
        .all(|t| t["bytes_per_second"].as_f64().unwrap() > 0.0));
    let section = &report["section_4_3"];
    assert_eq!(section["particles"], 201);
    assert_eq!(section["steps"], 775);
    for key in ["solver_seconds", "run_seconds"] {
        assert!(section[key].as_f64().unwrap() > 0.0);
    }
    let rows = report["bars"].as_array().unwrap();
    // Elastic, damage and flowing, h/dx = 0.6 and 1.0, 1 and 2 threads, N = 1001.
    assert_eq!(rows.len(), 12);
    for case in CASES {
        assert_eq!(rows.iter().filter(|r| r["case"] == case).count(), 4);
    }
    for r in rows {
        assert_eq!(r["particles"], 1001);
        assert!(r["particle_steps_per_second"].as_f64().unwrap() > 0.0);
    }
}

/// `--case solid` measures the elastic cube alone: at `--max-particles
/// 10000` the cube of 23 particles along each axis, on one thread and two.
#[test]
fn bench_measures_the_solid_rows_it_is_asked_for() {
    let report = bench_json(&["--case", "solid", "--max-particles", "10000"]);
    let rows = report["bars"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for (r, threads) in rows.iter().zip([1, 2]) {
        assert_eq!(
            (&r["case"], &r["particles"], &r["threads"]),
            (&"solid".into(), &(23 * 23 * 23).into(), &threads.into())
        );
        assert!(r["particle_steps_per_second"].as_f64().unwrap() > 0.0);
    }
}
