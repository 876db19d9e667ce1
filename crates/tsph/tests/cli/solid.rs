//! `tsph plot` of a solid: colour maps on slices through the body (the
//! three mid-planes by default, or the planes `--slice` chooses) and the
//! probes' histories with every component.

use crate::{scenario, tsph};
use std::collections::HashMap;

fn read(path: &std::path::Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

/// The fill colours of an SVG's rectangles and how many rectangles take each.
fn fills(svg: &str) -> HashMap<&str, usize> {
    let mut counts = HashMap::new();
    for rect in svg.split("<rect").skip(1) {
        if let Some(fill) = rect
            .split("fill=\"")
            .nth(1)
            .and_then(|f| f.split('"').next())
        {
            *counts.entry(fill).or_insert(0) += 1;
        }
    }
    counts
}

/// The shipped P wave along x (101 by 11 by 11 particles, snapshots at 2 and
/// 6 ms): by default each field is drawn on the planes x = 0.5, y = 0.05 and
/// z = 0.05 m at every snapshot, one cell per particle of the plane. At
/// 2 ms the pulse covers x = 0.3 m, where it is the same across the body to
/// round-off (it depends on x alone): every cell of that plane has one
/// colour. `--slice` draws the lattice plane
/// nearest the one asked for; a plane outside the body, an axis that is not
/// one, and a slice of a plane body are bad input (exit code 2).
#[test]
fn plot_draws_a_solid_on_its_mid_planes_or_the_slices_chosen() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    tsph()
        .args([
            "run",
            scenario("solid_p_wave.toml").to_str().unwrap(),
            "-q",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    tsph()
        .arg("plot")
        .arg(&out)
        .args(["--field", "sxx"])
        .assert()
        .success();
    for k in [0, 1] {
        for plane in ["x0.5", "y0.05", "z0.05"] {
            let png = std::fs::read(out.join(format!("map_sxx_{k}_{plane}.png"))).unwrap();
            assert_eq!(&png[1..4], b"PNG", "{k} {plane}");
        }
    }
    assert!(read(&out.join("map_sxx_1_x0.5.svg")).contains("x = 0.5 m"));
    tsph()
        .arg("plot")
        .arg(&out)
        .args(["--field", "sxx", "--snapshot", "0", "--slice", "x=0.3"])
        .assert()
        .success();
    let across = read(&out.join("map_sxx_0_x0.3.svg"));
    assert!(across.contains("solid-p-wave: sxx at t = ") && across.contains("x = 0.3 m"));
    assert!(across.contains("y (m)") && across.contains("z (m)"));
    let most = fills(&across).into_values().max().unwrap();
    assert!(most >= 121, "{most} cells of one colour");
    let along = read(&out.join("map_sxx_1_z0.05.svg"));
    assert!(along.contains("x (m)") && along.contains("y (m)"));
    assert!(along.matches("<rect").count() >= 101 * 11);
    let probes = read(&out.join("probes.svg"));
    assert!(probes.contains("(0.5000, 0.0500, 0.0500) m"));
    for component in ["vz (m/s)", "sxz (Pa)", "syz (Pa)"] {
        assert!(probes.contains(component), "{component}");
    }

    tsph()
        .arg("plot")
        .arg(&out)
        .args(["--field", "mises", "--snapshot", "0", "--slice", "y=0.031"])
        .assert()
        .success();
    assert!(out.join("map_mises_0_y0.03.svg").exists());
    assert!(!out.join("map_mises_0_x0.5.svg").exists());

    for (slice, says) in [
        (
            "z=0.2",
            "--slice z=0.2: outside the body, whose particles span z = 0 to 0.1 m",
        ),
        ("w=0.1", "expected AXIS=VALUE with AXIS x, y or z"),
    ] {
        tsph()
            .arg("plot")
            .arg(&out)
            .args(["--slice", slice])
            .assert()
            .code(2)
            .stderr(predicates::str::contains(says));
    }
    let plane = dir.path().join("plane");
    tsph()
        .args([
            "run",
            scenario("plane_p_wave.toml").to_str().unwrap(),
            "-q",
            "--out",
        ])
        .arg(&plane)
        .assert()
        .success();
    tsph()
        .arg("plot")
        .arg(&plane)
        .args(["--slice", "x=0.5"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("slices are of a solid's"));
}
