//! `tsph sweep`, `fit` and `compare` on a body in plane strain, checked
//! against the exact solution of uniaxial strain (the shipped plane P wave).

use crate::{scenario, tsph};

/// The rows of a CSV file as maps from its header.
fn table(path: &std::path::Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            header
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn number(row: &std::collections::HashMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key}: {}", row[key]))
}

#[test]
fn a_sweep_of_a_body_tabulates_its_errors_against_the_exact_solution() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    tsph()
        .args([
            "sweep",
            scenario("plane_p_wave.toml").to_str().unwrap(),
            "-q",
        ])
        .args([
            "--vary",
            "time.courant=0.5,1",
            "--vary",
            "scheme=taylor,sph-rk4",
        ])
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let rows = table(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 4);
    assert!(rows[0].contains_key("first_failure_y"));
    for row in &rows {
        assert_eq!(row["status"], "completed");
        let l2 = number(row, "l2_velocity_error@0.002");
        let stress = number(row, "energy_error@0.006");
        match (row["time.courant"].as_str(), row["scheme"].as_str()) {
            // Exact to round-off at C = 1, as the bar.
            ("1", "taylor") => assert!(l2 < 1e-12 && stress < 1e-12, "{l2:e} {stress:e}"),
            // Below C = 1 the two-step scheme smears the pulse's jumps
            // (measured 24 %); the baseline's dispersion does more (26-30 %).
            (_, "taylor") => assert!(l2 > 0.1, "{l2}"),
            _ => assert!(l2 > 0.2 && stress > 0.2, "{l2} {stress}"),
        }
    }
    assert!(out.join("sweep_time_courant.svg").is_file());
}

/// The lateral stress under the plane pulse is σyy = ν/(1 - ν) σxx with
/// σxx = -ρ c_p v0 and c_p² = E (1 - ν) / ((1 + ν)(1 - 2ν) ρ): the fit must
/// find the ν that gives σyy = -2e5 Pa at (0.5, 0.05) m, 2.6 ms (under the
/// pulse), to the bisection's tolerance.
#[test]
fn a_fit_on_a_body_recovers_the_poisson_ratio_of_a_lateral_stress() {
    let (e, rho, v0, target) = (8.0e7, 2000.0, 1.0, -2.0e5);
    let sigma_yy = |nu: f64| {
        let c = (e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu) * rho)).sqrt();
        -nu / (1.0 - nu) * rho * c * v0
    };
    let (mut a, mut b) = (0.1, 0.4);
    while b - a > 1e-15 {
        let m = 0.5 * (a + b);
        if (sigma_yy(m) - target) * (sigma_yy(a) - target) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fit");
    tsph()
        .args(["fit", scenario("plane_p_wave.toml").to_str().unwrap()])
        .args(["--target", "syy@0.5,0.05:2.6e-3=-2e5"])
        .args(["--free", "material.poisson_ratio=0.1:0.45"])
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let fit: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fit.json")).unwrap()).unwrap();
    let nu = fit["value"].as_f64().unwrap();
    println!("fitted nu = {nu}, closed form {a}");
    // Bisection to 1e-6 of the bracket: 3.5e-7.
    assert!((nu - a).abs() < 4e-7, "{nu} vs {a}");
    assert_eq!(fit["target"]["y"].as_f64(), Some(0.05));
    let fitted = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(
        fitted.contains(&format!("poisson_ratio = {nu:?}")),
        "{fitted}"
    );
}

#[test]
fn compare_on_a_body_runs_every_scheme_against_the_exact_solution() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("compare");
    tsph()
        .args(["compare", scenario("plane_p_wave.toml").to_str().unwrap()])
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let rows = table(&out.join("compare.csv"));
    let of = |scheme: &str| rows.iter().find(|r| r["scheme"] == scheme).unwrap();
    let taylor = of("taylor");
    assert!(number(taylor, "l2_velocity_error") < 1e-12);
    assert!(number(taylor, "overshoot").abs() < 1e-12);
    // One spacing: the jump of the pulse is carried from particle to particle.
    assert!((number(taylor, "front_width") - 0.01).abs() < 1e-9);
    assert!(number(of("sph-rk4"), "l2_velocity_error") > 0.2);
    let md = std::fs::read_to_string(out.join("compare.md")).unwrap();
    assert!(md.contains("front width of sxx (m)"), "{md}");
    for f in ["compare_probe.svg", "compare_snapshot.png"] {
        assert!(out.join(f).is_file(), "{f}");
    }
}

#[test]
fn a_fit_target_that_does_not_fit_the_body_names_the_target() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("plane_p_wave.toml", "sxx@0.5:1e-3=1", "FIELD@X,Y:T=VALUE"),
        (
            "plane_p_wave.toml",
            "sigma@0.5,0.05:1e-3=1",
            "FIELD@X,Y:T=VALUE",
        ),
        ("dyka_bar.toml", "sxx@0.5,0.05:1e-3=1", "FIELD@X:T=VALUE"),
        (
            "plane_p_wave.toml",
            "sxx@0.5,0.2:1e-3=1",
            "[0, 1] x [0, 0.1] m",
        ),
        ("plate_with_hole.toml", "sxx@0.5,0.25:1e-3=1", "body.remove"),
    ];
    for (name, target, says) in cases {
        let out = dir.path().join("fit");
        let assert = tsph()
            .args(["fit", scenario(name).to_str().unwrap(), "--target", target])
            .args(["--free", "material.density=1000:3000", "--out"])
            .arg(&out)
            .assert()
            .code(2);
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        assert!(
            stderr.contains("--target") && stderr.contains(says),
            "{target}: {stderr}"
        );
        assert!(!out.exists(), "{target}: nothing is written");
    }
}
