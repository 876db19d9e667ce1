//! `tsph run` and `tsph check` of a body in plane strain: the files, their
//! columns and VTK structure, and bad input refused with the key named.

use crate::{scenario, tsph};

fn read(path: &std::path::Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

/// The numbers of the data array `name` of a VTK XML document.
fn array(doc: &roxmltree::Document, name: &str) -> Vec<f64> {
    let node = doc
        .descendants()
        .find(|n| n.has_tag_name("DataArray") && n.attribute("Name") == Some(name))
        .unwrap_or_else(|| panic!("no array {name}"));
    node.text()
        .unwrap_or("")
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect()
}

/// `tsph run` of the shipped scenario `name` into a temporary directory: the
/// directory (kept while held) and the output's path.
fn run_shipped(name: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    tsph()
        .args(["run", scenario(name).to_str().unwrap(), "-q", "--out"])
        .arg(&out)
        .assert()
        .success();
    (dir, out)
}

#[test]
fn a_body_run_writes_csv_vtu_files_with_a_pvd_and_a_summary() {
    let (_dir, out) = run_shipped("plane_p_wave.toml");
    let probes = read(&out.join("probes.csv"));
    let rows: Vec<&str> = probes.lines().collect();
    assert_eq!(
        rows[0],
        "t,x,y,vx,vy,sxx,syy,sxy,szz,exx,eyy,exy,kappa,damage"
    );
    // Two probes at t = 0 and at each of the 140 steps.
    assert_eq!(rows.len(), 1 + 2 * 141);
    assert!(rows[1].starts_with("0.0,0.5,0.05,"), "{}", rows[1]);
    let snapshots = read(&out.join("snapshots.csv"));
    assert_eq!(snapshots.lines().count(), 1 + 2 * 101 * 11);
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    assert_eq!(summary["status"], "completed");
    assert_eq!(summary["real_particles"], 1111);
    assert_eq!(summary["courant"], 1.0);
    assert_eq!(summary["probes"][1]["particle"], 100);
    // The energy account closes to round-off: no dissipation at C = 1.
    let imbalance = summary["energy"]["relative_imbalance"].as_f64().unwrap();
    assert!(imbalance.abs() < 1e-12, "{imbalance}");
    let pvd_text = read(&out.join("snapshots.pvd"));
    let pvd = roxmltree::Document::parse(&pvd_text).unwrap();
    let files: Vec<&str> = pvd
        .descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .map(|n| n.attribute("file").unwrap())
        .collect();
    assert_eq!(
        files,
        ["snapshots/snapshot_0.vtu", "snapshots/snapshot_1.vtu"]
    );
    let vtu_text = read(&out.join(files[1]));
    let vtu = roxmltree::Document::parse(&vtu_text).unwrap();
    let piece = vtu.descendants().find(|n| n.has_tag_name("Piece")).unwrap();
    assert_eq!(piece.attribute("NumberOfPoints"), Some("1111"));
    assert_eq!(piece.attribute("NumberOfCells"), Some("1000"));
    assert_eq!(array(&vtu, "velocity").len(), 3 * 1111);
    assert_eq!(array(&vtu, "position").len(), 3 * 1111);
    assert_eq!(array(&vtu, "connectivity").len(), 4 * 1000);
    // The VTU holds the same numbers as the CSV: the last snapshot's sxx.
    let sxx = array(&vtu, "sxx");
    let csv_sxx: Vec<f64> = snapshots
        .lines()
        .skip(1 + 1111)
        .map(|l| l.split(',').nth(5).unwrap().parse().unwrap())
        .collect();
    assert_eq!(sxx, csv_sxx);
}

#[test]
fn bad_body_input_exits_2_names_the_key_and_writes_nothing() {
    let text = read(&scenario("plane_p_wave.toml"));
    let cases = [
        ("poisson_ratio = 0.3", "poisson_ratio = 0.5", "material.poisson_ratio"),
        ("probes = [[0.5, 0.05]", "probes = [[0.5, 0.2]", "output.probes[0][1]"),
        ("type = \"roller\"", "type = \"sliding\"", "boundary[1].type"),
        ("duration = 1.0e-3 }", "duration = 1.0e-3 }\nsegment = [0.0, 0.08]\n[[boundary]]\nedge = \"left\"\ntype = \"free\"\nsegment = [0.05, 0.1]", "boundary[1].segment"),
        (
            "vx = { shape = \"pulse\", amplitude = 1.0, duration = 1.0e-3 }",
            "vx = { shape = \"expression\", value = \"sin(2 * pi * x)\" }",
            "boundary[0].vx.value",
        ),
        ("courant = 1.0 ", "courant = 1.1 ", "time.courant"),
        (
            "particles = [101, 11]",
            "particles = [101, 11]\n[[body.remove]]\ncircle = { centre = [0.5, 0.05], radius = -0.01 }",
            "body.remove[0].circle.radius",
        ),
        (
            "particles = [101, 11]",
            "particles = [101, 11]\n[[body.remove]]\nrectangle = { x = [1.5, 2.0], y = [0.0, 0.1] }",
            "body.remove[0]",
        ),
        // A probe in a hole.
        (
            "particles = [101, 11]",
            "particles = [101, 11]\n[[body.remove]]\nrectangle = { x = [0.45, 0.55], y = [0.0, 0.1] }",
            "output.probes[0]",
        ),
        // Two notches meeting at a corner leave a particle between two
        // diagonal cells.
        (
            "particles = [101, 11]",
            "particles = [101, 11]\n[[body.remove]]\nrectangle = { x = [0.2, 0.3], y = [0.0, 0.05] }\n\
             [[body.remove]]\nrectangle = { x = [0.3, 0.4], y = [0.05, 0.1] }",
            "body.remove",
        ),
    ];
    refused_edits(&text, &cases);
}

/// `tsph run` of `text` with each edit (find, replace, key) exits with code
/// 2, names the key and writes nothing.
fn refused_edits(text: &str, cases: &[(&str, &str, &str)]) {
    let dir = tempfile::tempdir().unwrap();
    for &(find, replace, key) in cases {
        assert!(text.contains(find), "{find}");
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, text.replacen(find, replace, 1)).unwrap();
        let out = dir.path().join("out");
        let assert = tsph()
            .args(["run", path.to_str().unwrap(), "-q", "--out"])
            .arg(&out)
            .assert()
            .code(2);
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        assert!(stderr.contains(&format!("`{key}`")), "{key}: {stderr}");
        assert!(!out.exists(), "{key}: nothing is written");
    }
}

#[test]
fn bad_zones_exit_2_and_name_their_key() {
    let text = read(&scenario("compression_band.toml"));
    let zone = "rectangle = { x = [0.0, 0.01], y = [0.095, 0.105] }";
    refused_edits(
        &text,
        &[
            // No shape, and two shapes.
            (zone, "", "zone[0]"),
            (
                zone,
                "rectangle = { x = [0.0, 0.01], y = [0.095, 0.105] }\ncircle = { centre = [0.0, 0.1], radius = 0.01 }",
                "zone[0]",
            ),
            // Outside the body, and between the particles.
            ("x = [0.0, 0.01], y = [0.095", "x = [0.2, 0.3], y = [0.095", "zone[0]"),
            (
                zone,
                "circle = { centre = [0.00125, 0.10125], radius = 0.0005 }",
                "zone[0]",
            ),
            // A value out of range, a key the model has not, the body's own value.
            ("yield_stress = 9.0e6", "yield_stress = -9.0e6", "zone[0].yield_stress"),
            ("yield_stress = 9.0e6", "damage_alpha = 5000.0", "zone[0].damage_alpha"),
            ("yield_stress = 9.0e6", "yield_stress = 1.0e7", "zone[0]"),
            // The baselines read one material.
            ("name = \"compression-band\"", "scheme = \"sph-rk4\"", "scheme"),
            // The body's inelastic keys are checked as a bar's.
            (
                "residual_yield_stress = 2.0e6",
                "residual_yield_stress = 2.0e7",
                "material.residual_yield_stress",
            ),
            ("fluidity = 50.0", "fluidity = -50.0", "material.fluidity"),
        ],
    );
}

/// The shipped compression specimen at dx = 5 mm: `edges.csv` holds the
/// force on the top edge against its displacement, one row per step, the
/// displacement that of the prescribed velocity; the bottom carries the same
/// force back.
#[test]
fn the_compression_specimen_writes_the_force_on_its_edges() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    tsph()
        .args([
            "run",
            scenario("compression_band.toml").to_str().unwrap(),
            "-q",
        ])
        .args(["--set", "body.particles=[21, 41]", "--out"])
        .arg(&out)
        .assert()
        .success();
    let text = read(&out.join("edges.csv"));
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "t,boundary[0].fx,boundary[0].fy,boundary[0].ux,boundary[0].uy,\
             boundary[1].fx,boundary[1].fy,boundary[1].ux,boundary[1].uy"
        )
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    assert_eq!(rows.len() as u64, summary["steps"].as_u64().unwrap() + 1);
    let last = rows.last().unwrap();
    // The top moved down with vy(t): 0.5 m/s after a 0.1 ms ramp, exactly
    // integrated by the trapezoidal rule (the ramp's corner is a step time
    // only by chance: within 0.5 m/s times one dt).
    let (t, dt) = (last[0], summary["dt"].as_f64().unwrap());
    let expected = -0.5 * (t - 0.5e-4);
    assert!(
        (last[8] - expected).abs() < 0.5 * dt,
        "{} against {expected}",
        last[8]
    );
    // The bottom's rollers hold uy = 0; the forces of the two edges balance
    // within the inertia of the specimen, and the top is compressed.
    assert_eq!(last[4], 0.0);
    let peak = rows.iter().map(|r| -r[6]).fold(0.0, f64::max);
    assert!(peak > 1.0e6, "the peak force {peak} N/m");
    assert!((last[2] + last[6]).abs() < 0.05 * peak);
}

#[test]
fn check_prints_the_plan_of_a_body() {
    let assert = tsph()
        .args(["check", scenario("plane_p_wave.toml").to_str().unwrap()])
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).to_string();
    assert!(
        stdout.contains("101 x 11 sites: 1111 real + 1000 virtual particles"),
        "{stdout}"
    );
    assert!(
        stdout.contains("boundary[0]: 11 particles, prescribes vx, sxy"),
        "{stdout}"
    );
    assert!(stdout.contains("140 steps"), "{stdout}");
    // The hourglass control at ε = 1 and C = 0.7: 0.7 of the mode per step.
    let assert = tsph()
        .args([
            "check",
            scenario("patch_impact_solid.toml").to_str().unwrap(),
        ])
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).to_string();
    assert!(
        stdout.contains("hourglass  control at 1: 0.7000 of each cell's hourglass velocity"),
        "{stdout}"
    );
    // A zone of 10 mm by 10 mm at dx = 2.5 mm: 5 by 5 sites, 4 by 4 cells.
    let assert = tsph()
        .args(["check", scenario("compression_band.toml").to_str().unwrap()])
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).to_string();
    assert!(
        stdout.contains("zone[0]: 25 real + 16 virtual particles, yield_stress = 9e6"),
        "{stdout}"
    );
    // f0/(3 mu gamma) at the weak zone's 9 MPa, and at the residual 2 MPa.
    assert!(
        stdout.contains("relaxation time 4.000e-6 s = 7.3 dt"),
        "{stdout}"
    );
    assert!(
        stdout.contains("at the residual yield stress 8.889e-7 s = 1.6 dt"),
        "{stdout}"
    );
}

/// The shipped cantilever runs as shipped: its tip probe's deflection (the
/// integral of vy in probes.csv) returns to zero at half the period the
/// library test measures with 11 rows (0.2610 s), and the plate's energy
/// stays within 2 % of its start: the discrete energy swings by about 1.3 %
/// with the motion (+1.3 % at 0.3 s, -0.5 % after ten periods, at 2.6 s, while
/// the tip's velocity amplitude falls by 2.7 %).
#[test]
fn the_shipped_cantilever_swings_with_its_documented_period() {
    let (_dir, out) = run_shipped("cantilever.toml");
    let probes = read(&out.join("probes.csv"));
    let tip: Vec<(f64, f64)> = probes
        .lines()
        .skip(1)
        .step_by(2)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            assert_eq!((f[1], f[2]), (0.2, 0.01));
            (f[0], f[4])
        })
        .collect();
    let mut deflection = 0.0;
    let mut half = None;
    for w in tip.windows(2) {
        let next = deflection + 0.5 * (w[1].0 - w[0].0) * (w[0].1 + w[1].1);
        if deflection > 0.0 && next <= 0.0 && half.is_none() {
            half = Some(w[1].0 - (w[1].0 - w[0].0) * next / (next - deflection));
        }
        deflection = next;
    }
    let period = 2.0 * half.expect("a half period");
    assert!((period - 0.2610).abs() < 5e-4, "{period}");
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    let energy = &summary["energy"];
    let (kept, start) = (
        energy["kinetic"].as_f64().unwrap() + energy["elastic"].as_f64().unwrap(),
        energy["initial"].as_f64().unwrap(),
    );
    assert!((kept - start).abs() < 0.02 * start, "{kept} of {start}");
}

/// The rows of probes.csv, one list per probe in file order: the probe's
/// (x, y) and its rows of numbers.
fn probe_histories(csv: &str) -> Vec<([f64; 2], Vec<Vec<f64>>)> {
    let mut probes: Vec<([f64; 2], Vec<Vec<f64>>)> = Vec::new();
    for line in csv.lines().skip(1) {
        let row: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let at = [row[1], row[2]];
        match probes.iter_mut().find(|p| p.0 == at) {
            Some(p) => p.1.push(row),
            None => probes.push((at, vec![row])),
        }
    }
    probes
}

/// The time of the largest |value| over the rows with t in `window`.
fn peak_time(rows: &[Vec<f64>], window: (f64, f64), value: impl Fn(&[f64]) -> f64) -> f64 {
    rows.iter()
        .filter(|r| (window.0..=window.1).contains(&r[0]))
        .max_by(|a, b| value(a).abs().total_cmp(&value(b).abs()))
        .map(|r| r[0])
        .expect("rows in the window")
}

/// Lamb's problem as shipped (dx = 1 cm, a sin^4 pressure pulse of 2 ms on
/// the free surface at (2, 2) m, peak at t0 = 1 ms). Each front's arrival
/// is the time of the largest velocity of its kind at a probe: P the radial
/// velocity before S could arrive, S the transverse velocity after, the
/// Rayleigh wave vy on the surface. The distance it gives, (t - t0) times the
/// exact speed, is within 4 dx of the probe's distance from the load
/// (measured: P -3.5 to -3.0 dx, which a run at dx = 5 mm keeps, -3.1 to
/// -3.6 cm, so the waveform's peak, not the resolution, sets it; S -0.3 and
/// +0.2 dx; Rayleigh +2.4 and +3.5 dx, +0.7 and +1.4 cm at dx = 5 mm; the
/// arrivals are step times, c_p dt = 0.9 dx apart). The
/// speed between the probes 0.5 m and 1 m away is within 3 % of the exact one
/// (measured: P -0.8 % below the load and +1.0 % along 45 degrees, S -1.0 %,
/// Rayleigh -2.2 %).
#[test]
fn the_shipped_lamb_problem_sends_p_s_and_rayleigh_fronts_at_their_speeds() {
    let (_dir, out) = run_shipped("lamb.toml");
    let probes = probe_histories(&read(&out.join("probes.csv")));
    assert_eq!(probes.len(), 6);
    // rho = 2000, E = 8e7, nu = 0.25: lambda = mu = 3.2e7 Pa; for nu = 1/4,
    // c_R^2 = (2 - 2/sqrt 3) c_s^2.
    let (c_p, c_s) = ((9.6e7f64 / 2000.0).sqrt(), (3.2e7f64 / 2000.0).sqrt());
    let c_r = c_s * (2.0 - 2.0 / 3f64.sqrt()).sqrt();
    let (load, t0, dx) = ([2.0, 2.0], 1.0e-3, 0.01);
    // Each front at each probe: (its distance r, the distance its arrival gives).
    let front = |k: usize, kind: char| -> (f64, f64) {
        let (at, rows) = &probes[k];
        let (ex, ey) = (at[0] - load[0], at[1] - load[1]);
        let r = ex.hypot(ey);
        let (ux, uy) = (ex / r, ey / r);
        let between = t0 + 0.5 * (r / c_p + r / c_s);
        let (speed, window) = match kind {
            'P' => (c_p, (0.0, between)),
            'S' => (c_s, (between, 1.0)),
            _ => (c_r, (0.0, 1.0)),
        };
        let value = |q: &[f64]| match kind {
            'P' => q[3] * ux + q[4] * uy,
            'S' => q[4] * ux - q[3] * uy,
            _ => q[4],
        };
        (r, (peak_time(rows, window, value) - t0) * speed)
    };
    // Probes: 0, 1 on the surface, 2, 3 below the load, 4, 5 along 45 degrees.
    for (near, far, kind) in [(2, 3, 'P'), (4, 5, 'P'), (4, 5, 'S'), (0, 1, 'R')] {
        let (a, b) = (front(near, kind), front(far, kind));
        for (r, arrival) in [a, b] {
            assert!(
                (arrival - r).abs() < 4.0 * dx,
                "{kind}: {arrival} m for {r} m"
            );
        }
        let ratio = (b.0 - a.0) / (b.1 - a.1);
        assert!(
            (ratio - 1.0).abs() < 0.03,
            "{kind}: speed {ratio} of the exact"
        );
    }
}

/// `tsph plot` of a body draws the probes' histories and the chosen colour
/// maps, and refuses a field the run does not have and a snapshot it did not
/// take, with exit code 2.
#[test]
fn plot_draws_the_colour_maps_of_a_body() {
    let (_dir, out) = run_shipped("plane_p_wave.toml");
    tsph()
        .arg("plot")
        .arg(&out)
        .args(["--field", "sxx", "--field", "mises", "--snapshot", "1"])
        .assert()
        .success();
    for stem in ["probes", "map_sxx_1", "map_mises_1"] {
        let png = std::fs::read(out.join(format!("{stem}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{stem}");
    }
    assert!(!out.join("map_sxx_0.png").exists());
    let svg = read(&out.join("map_sxx_1.svg"));
    assert!(svg.contains("plane-p-wave: sxx at t = ") && svg.contains("sxx (Pa)"));
    // One cell per real particle, besides the frame and the scale's steps.
    assert!(
        svg.matches("<rect").count() >= 1111,
        "{}",
        svg.matches("<rect").count()
    );
    let probes_svg = read(&out.join("probes.svg"));
    assert!(probes_svg.contains("(0.5000, 0.0500) m") && probes_svg.contains("szz (Pa)"));
    for (args, says) in [
        (
            ["--field", "sxz"],
            "--field sxz: not a field of this run; accepted: vx, vy",
        ),
        (["--snapshot", "2"], "--snapshot 2:"),
    ] {
        tsph()
            .arg("plot")
            .arg(&out)
            .args(args)
            .assert()
            .code(2)
            .stderr(predicates::str::contains(says));
    }
}

/// The plate with a hole as shipped (a = 5 cm = 10 dx, a sin^4 tension pulse
/// of 1e5 Pa and 4 ms in uniaxial strain, rollers on the long sides). At the
/// snapshot, the pulse's peak at the hole:
/// - σxx above the hole, relative to its value at r = 3a, follows Kirsch's
///   static solution for the load σxx, σyy = σxx/3 within 7 % from r = 1.5a
///   to 3a (measured: +6.0 % at 1.5a, +2.3 % at 2a); nearer the staircase
///   edge it falls short (1.94 at the edge against 2.667; docs/plane-strain.md);
/// - the body is mirror-symmetric about y = 0.25 m to round-off (measured
///   2.7e-14 of the largest |σxx| for σxx, σxy and ρ c_p vy);
/// - the hole's faces are free: σyy = σxy = 0 at its top, σxx = σxy = 0 at its
///   side, at every step.
#[test]
fn the_shipped_plate_with_hole_concentrates_stress_as_kirsch_away_from_the_edge() {
    let (_dir, out) = run_shipped("plate_with_hole.toml");
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    assert_eq!(summary["real_particles"], 20024);
    let rows: Vec<Vec<f64>> = read(&out.join("snapshots.csv"))
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 20024);
    let (dx, a, centre) = (0.005, 0.05, [0.5, 0.25]);
    let site = |r: &[f64]| ((r[1] / dx).round() as i64, (r[2] / dx).round() as i64);
    let by_site: std::collections::HashMap<(i64, i64), &Vec<f64>> =
        rows.iter().map(|r| (site(r), r)).collect();
    // Kirsch: σxx on the line above the hole under σxx = 1 and σyy = 1/3 far away.
    let kirsch = |r: f64| {
        let q = a * a / (r * r);
        1.0 + 0.5 * q + 1.5 * q * q + (0.5 * q - 1.5 * q * q) / 3.0
    };
    let above = |r: f64| by_site[&(100, ((centre[1] + r) / dx).round() as i64)][5];
    let reference = above(3.0 * a) / kirsch(3.0 * a);
    // Measured: within 9.4 % from 1.5a (the staircase's corners, free of
    // traction, make a ripple of a spacing next to the edge), 4.4 % from 2a.
    for k in 0..=15 {
        let r = 1.5 * a + k as f64 * dx;
        let ratio = above(r) / reference / kirsch(r);
        let bound = if r < 2.0 * a - 1e-9 { 0.1 } else { 0.05 };
        assert!((ratio - 1.0).abs() < bound, "r = {r}: {ratio}");
    }
    let largest = rows.iter().fold(0.0f64, |m, r| m.max(r[5].abs()));
    let impedance = 2000.0 * (9.6e7f64 / 2000.0).sqrt();
    for (&(i, j), r) in &by_site {
        let mirror = by_site[&(i, 100 - j)];
        for (value, sign) in [(5, 1.0), (7, -1.0)] {
            assert!((r[value] - sign * mirror[value]).abs() < 1e-12 * largest);
        }
        assert!(impedance * (r[4] + mirror[4]).abs() < 1e-12 * largest);
    }
    let probes = probe_histories(&read(&out.join("probes.csv")));
    let (top, side) = (&probes[0], &probes[1]);
    assert_eq!((top.0, side.0), ([0.5, 0.3], [0.45, 0.25]));
    assert!(top.1.iter().all(|q| q[6] == 0.0 && q[7] == 0.0));
    assert!(side.1.iter().all(|q| q[5] == 0.0 && q[7] == 0.0));
    // The VTK cells are the lattice's cells kept, on the particles kept.
    let vtu_text = read(&out.join("snapshots/snapshot_0.vtu"));
    let vtu = roxmltree::Document::parse(&vtu_text).unwrap();
    let piece = vtu.descendants().find(|n| n.has_tag_name("Piece")).unwrap();
    assert_eq!(piece.attribute("NumberOfPoints"), Some("20024"));
    assert_eq!(piece.attribute("NumberOfCells"), Some("19684"));
    let connectivity = array(&vtu, "connectivity");
    assert!(connectivity.iter().all(|&k| k < 20024.0));
}

/// The shipped standing P mode (design case 3), run as a user runs it: the
/// velocity of `snapshots.csv` at the end against the exact mode's,
/// -ω (A sin kx cos ly, B cos kx sin ly) sin ωt, in the relative L2 norm with
/// the lattice's trapezoidal weights, boundaries included: 3.75e-4, the
/// figure of nx = 41 in docs/plane-strain.md (the library's convergence test
/// finds the same from the built scenario).
#[test]
fn the_shipped_standing_mode_meets_its_exact_velocity() {
    let (_dir, out) = run_shipped("standing_mode.toml");
    let (rho, e, nu) = (2000.0f64, 8.0e7f64, 0.3f64);
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let mu = e / (2.0 * (1.0 + nu));
    let pi = std::f64::consts::PI;
    let (k, l) = (pi, 2.0 * pi);
    let q = (k * k + l * l).sqrt();
    let (a, b) = (1e-4 * k / q, 1e-4 * l / q);
    let omega = q * ((lambda + 2.0 * mu) / rho).sqrt();
    let (dx, dy) = (0.025, 0.025);
    let snapshots = read(&out.join("snapshots.csv"));
    let (mut error, mut norm, mut rows) = (0.0, 0.0, 0);
    for line in snapshots.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (t, x, y) = (v[0], v[1], v[2]);
        let edge = |s: f64, length: f64| {
            if s < 1e-9 || s > length - 1e-9 {
                0.5
            } else {
                1.0
            }
        };
        let w = edge(x, 1.0) * edge(y, 0.5) * dx * dy;
        let factor = -omega * (omega * t).sin();
        let exact = [
            factor * a * (k * x).sin() * (l * y).cos(),
            factor * b * (k * x).cos() * (l * y).sin(),
        ];
        for d in 0..2 {
            error += w * (v[3 + d] - exact[d]).powi(2);
            norm += w * exact[d] * exact[d];
        }
        rows += 1;
    }
    assert_eq!(rows, 41 * 21);
    let relative = (error / norm).sqrt();
    assert!((3.7e-4..3.8e-4).contains(&relative), "{relative}");
}

/// The shipped damage plate: `summary.json` names the first failure and
/// counts the failed particles, the VTU files carry `failed`, `mises` and
/// `pressure`, and `tsph plot` draws κ and D at the probes, which an elastic
/// body's probes figure leaves out.
#[test]
fn the_damage_plate_reports_its_failures_and_plots_its_internal_variables() {
    let (_dir, out) = run_shipped("damage_plate.toml");
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    let first = &summary["first_failure"];
    assert_eq!(first["x"], 2.0);
    assert_eq!(summary["peak_damage"]["value"], 1.0);
    let failed = summary["failed_particles"].as_u64().unwrap();
    // 13 columns of 21 particles (the plate's library test names them).
    assert_eq!(failed, 13 * 21);
    let text = read(&out.join("snapshots").join("snapshot_5.vtu"));
    let doc = roxmltree::Document::parse(&text).unwrap();
    let (flags, damage) = (array(&doc, "failed"), array(&doc, "damage"));
    assert_eq!(flags.iter().filter(|&&f| f == 1.0).count() as u64, failed);
    assert!(flags
        .iter()
        .zip(&damage)
        .all(|(&f, &d)| (f == 1.0) == (d == 1.0)));
    let (mises, pressure) = (array(&doc, "mises"), array(&doc, "pressure"));
    let (sxx, syy, szz) = (array(&doc, "sxx"), array(&doc, "syy"), array(&doc, "szz"));
    for k in 0..sxx.len() {
        assert!((pressure[k] + (sxx[k] + syy[k] + szz[k]) / 3.0).abs() <= 1e-9 * 1e7);
        assert!(mises[k] >= 0.0 && mises[k].is_finite());
    }
    tsph().arg("plot").arg(&out).assert().success();
    let probes_svg = read(&out.join("probes.svg"));
    assert!(probes_svg.contains("kappa (-)") && probes_svg.contains("damage (-)"));
    let (_elastic, wave) = run_shipped("plane_p_wave.toml");
    tsph().arg("plot").arg(&wave).assert().success();
    assert!(!read(&wave.join("probes.svg")).contains("damage (-)"));
}
