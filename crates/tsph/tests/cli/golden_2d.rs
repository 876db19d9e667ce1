//! Every 2D result, bit for bit: the probes, snapshots (CSV and VTK), edge
//! loads and results of `tsph run` on every shipped body in plane strain and
//! on variants that reach the other code paths (a collocated scheme, a run
//! that diverges, linear interpolation with wide stencils, a large body on two
//! threads that flows, damages and fails across blocks with a weak zone,
//! traction edges with shear on an inelastic damaging body, a velocity edge
//! with both components, a hole in a flowing plate), and of `compare`,
//! `sweep` and `fit` on bodies, hashed and compared with `golden/2d.sha256`.
//!
//! `summary.json` is hashed by its results alone (the lines of the time
//! step, the steps, the snapshots' times and errors, the peak damage, the
//! first failure, the failed particles and the energy account), so that its
//! layout may change and its numbers may not. Left out, as in the 1D test:
//! wall times and where the checkout is.
//!
//! The hashes were recorded with the code before the front half was written
//! once for every dimension (`TSPH_GOLDEN=record cargo test --release -p tsph
//! --test cli golden_2d`, at 6be162f); they are never to be recorded again for
//! a change that keeps the 2D results.

use crate::golden::{
    check_recorded, hash, variant, without_checkout, without_wall_cells, without_wall_column,
    Hashes,
};
use crate::{scenario, tsph};
use std::path::{Path, PathBuf};

/// The keys of `summary.json` whose lines are results.
const RESULTS: [&str; 17] = [
    "dt",
    "courant",
    "steps",
    "t_end",
    "t",
    "step",
    "l2_velocity_error",
    "energy_error",
    "value",
    "failed_particles",
    "kinetic",
    "elastic",
    "dissipated",
    "boundary_work",
    "initial",
    "relative_imbalance",
    "status",
];

/// The result lines of a `summary.json`: `key: value` for each key of
/// [`RESULTS`], in the file's order, those of the peak damage and the first
/// failure (with their place) prefixed by their object's key.
fn summary_results(text: &str) -> String {
    let mut out = String::new();
    let mut within: Option<String> = None;
    for line in text.lines() {
        let line = line.trim().trim_end_matches(',');
        let Some((key, value)) = line.split_once(": ") else {
            if line.starts_with('}') {
                within = None;
            }
            continue;
        };
        let key = key.trim_matches('"');
        if matches!(key, "peak_damage" | "first_failure") {
            if value == "{" {
                within = Some(key.to_string());
            } else {
                out.push_str(&format!("{key}: {value}\n"));
            }
            continue;
        }
        match &within {
            Some(event) if matches!(key, "t" | "x" | "y" | "value") => {
                out.push_str(&format!("{event}.{key}: {value}\n"));
            }
            _ if RESULTS.contains(&key) => out.push_str(&format!("{key}: {value}\n")),
            _ => {}
        }
    }
    out
}

/// Hashes every result file of `dir` (recursively) under `case/`.
fn hash_dir(case: &str, dir: &Path, hashes: &mut Hashes) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if path.is_dir() {
            hash_dir(&format!("{case}/{name}"), &path, hashes);
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        let text = || String::from_utf8(bytes.clone()).unwrap();
        let normalised: Vec<u8> = match name.as_str() {
            "summary.json" => summary_results(&text()).into_bytes(),
            "compare.csv" | "sweep.csv" => without_wall_column(&bytes),
            "compare.md" => without_checkout(&without_wall_cells(&text())).into_bytes(),
            "sweep.json" => without_checkout(&text()).into_bytes(),
            _ if [".csv", ".json", ".vtu", ".pvd"]
                .iter()
                .any(|e| name.ends_with(e)) =>
            {
                bytes
            }
            _ => continue,
        };
        hashes.insert(format!("{case}/{name}"), hash(&normalised));
    }
}

/// Runs `tsph` with `args` on `threads` threads, expecting `code`, and hashes
/// what it wrote into `root/name`.
fn case(name: &str, args: &[&str], threads: usize, code: i32, root: &Path, hashes: &mut Hashes) {
    let out = root.join(name);
    tsph()
        .env("RAYON_NUM_THREADS", threads.to_string())
        .args(args)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(code);
    hash_dir(name, &out, hashes);
}

/// The variants of the shipped bodies that reach the other code paths, as
/// (case, file written, the shipped file, its edits).
fn variants(root: &Path) -> Vec<(&'static str, String)> {
    let band_top = "[[boundary]]\nedge = \"top\"\ntype = \"velocity\"\n\
                    vy = { shape = \"table\", times = [0.0, 1.0e-4, 1.0], values = [0.0, -0.5, -0.5] }   # m/s; vx free";
    vec![
        (
            // 16441 particles on two threads: flowing, damaging and failing
            // in a weak zone across blocks, with an initial region.
            "run-damage-plate-large-zone",
            variant(
                root,
                "damage_plate_large.toml",
                "damage_plate.toml",
                &[
                    ("particles = [201, 21]", "particles = [401, 41]"),
                    ("fluidity = 5.0", "fluidity = 200.0"),
                    ("end = 2.0e-3", "end = 1.2e-4"),
                    (
                        "snapshots = [5.0e-4, 6.0e-4, 8.0e-4, 1.0e-3, 1.5e-3, 2.0e-3]",
                        "snapshots = [6.0e-5, 1.2e-4]\n\n[[initial]]\n\
                         region = { x = [0.9, 1.1], y = [0.0, 0.2] }\nsxx = -6.0e7\n\n\
                         [[zone]]\nrectangle = { x = [0.95, 1.05], y = [0.05, 0.15] }\n\
                         yield_stress = 8.0e6\ndamage_alpha = 8000.0",
                    ),
                ],
            ),
        ),
        (
            // Traction edges with shear on an inelastic, damaging body with a
            // weak zone: the top pushed and sheared, the right edge pulled.
            "run-band-damage-traction",
            variant(
                root,
                "band_traction.toml",
                "compression_band.toml",
                &[
                    ("particles = [41, 81]", "particles = [21, 41]"),
                    (
                        "model = \"viscoplastic\"",
                        "model = \"viscoplastic-damage\"\ndamage_alpha = 5000.0\n\
                         damage_threshold = 1.0e-4\ncritical_damage = 0.99",
                    ),
                    (
                        band_top,
                        "[[boundary]]\nedge = \"top\"\ntype = \"traction\"\n\
                         normal = { shape = \"smooth-pulse\", amplitude = -3.0e7, duration = 2.0e-3 }\n\
                         shear = { shape = \"table\", times = [0.0, 1.0e-3], values = [0.0, 4.0e6] }\n\n\
                         [[boundary]]\nedge = \"right\"\nsegment = [0.05, 0.15]\ntype = \"traction\"\n\
                         normal = { shape = \"constant\", value = 1.0e6 }",
                    ),
                ],
            ),
        ),
        (
            // A velocity edge with both components, and a fixed segment.
            "run-band-velocity-xy",
            variant(
                root,
                "band_velocity.toml",
                "compression_band.toml",
                &[
                    ("particles = [41, 81]", "particles = [21, 41]"),
                    ("end = 3.0e-3", "end = 1.0e-3"),
                    (
                        "snapshots = [1.0e-3, 2.0e-3, 3.0e-3]",
                        "snapshots = [5.0e-4, 1.0e-3]",
                    ),
                    (
                        band_top,
                        "[[boundary]]\nedge = \"top\"\ntype = \"velocity\"\n\
                         vx = { shape = \"pulse\", amplitude = 0.2, duration = 5.0e-4 }\n\
                         vy = { shape = \"table\", times = [0.0, 1.0e-4, 1.0], values = [0.0, -0.5, -0.5] }\n\n\
                         [[boundary]]\nedge = \"left\"\nsegment = [0.0, 0.05]\ntype = \"fixed\"",
                    ),
                ],
            ),
        ),
        (
            // A hole in a plate that flows, with the source explicit.
            "run-hole-flowing-explicit",
            variant(
                root,
                "hole_flowing.toml",
                "plate_with_hole.toml",
                &[
                    ("particles = [201, 101]", "particles = [101, 51]"),
                    (
                        "model = \"elastic\"",
                        "model = \"viscoplastic\"\nyield_stress = 6.0e4\n\
                         hardening_modulus = 1.0e6\nfluidity = 2.0\nexponent = 2.0",
                    ),
                    ("end = 5.5e-3", "end = 5.5e-3\nsource = \"explicit\""),
                ],
            ),
        ),
    ]
}

fn compute(root: &Path) -> Hashes {
    let mut hashes = Hashes::new();
    let shipped = [
        "cantilever",
        "compression_band",
        "compression_band_rate_independent",
        "damage_plate",
        "lamb",
        "plane_p_wave",
        "plate_with_hole",
        "standing_mode",
    ];
    let s = |name: &str| scenario(name).to_string_lossy().into_owned();
    for name in shipped {
        let path = s(&format!("{name}.toml"));
        case(
            &format!("run-{name}"),
            &["run", &path, "-q"],
            1,
            0,
            root,
            &mut hashes,
        );
    }
    let (p_wave, standing, plate) = (
        s("plane_p_wave.toml"),
        s("standing_mode.toml"),
        s("damage_plate.toml"),
    );
    let runs: [(&str, Vec<&str>, usize, i32); 3] = [
        (
            "run-p-wave-rk4",
            vec!["run", &p_wave, "-q", "--set", "scheme=sph-rk4"],
            1,
            0,
        ),
        (
            "run-standing-linear-wide",
            vec![
                "run",
                &standing,
                "-q",
                "--set",
                "kernel.interpolation=linear",
                "--set",
                "kernel.h_over_dx=1.0",
            ],
            1,
            0,
        ),
        (
            "run-p-wave-diverging",
            vec![
                "run",
                &p_wave,
                "-q",
                "--allow-unstable",
                "--set",
                "time.courant=1.5",
            ],
            1,
            1,
        ),
    ];
    for (name, args, threads, code) in &runs {
        case(name, args, *threads, *code, root, &mut hashes);
    }
    for (name, path) in variants(root) {
        let threads = if name.contains("large") { 2 } else { 1 };
        case(name, &["run", &path, "-q"], threads, 0, root, &mut hashes);
    }
    case(
        "compare-p-wave",
        &["compare", &p_wave],
        1,
        0,
        root,
        &mut hashes,
    );
    case(
        "sweep-standing",
        &[
            "sweep",
            &standing,
            "-q",
            "--jobs",
            "2",
            "--vary",
            "kernel.h_over_dx=0.6,1.0",
            "--vary",
            "time.courant=0.5,0.25",
        ],
        2,
        0,
        root,
        &mut hashes,
    );
    case(
        "fit-damage-plate",
        &[
            "fit",
            &plate,
            "--target",
            "sxx@1.9,0.1:1.0e-3=-8.0e6",
            "--free",
            "material.fluidity=1:20",
        ],
        2,
        0,
        root,
        &mut hashes,
    );
    hashes
}

#[test]
fn every_2d_result_is_unchanged_to_the_bit() {
    check_recorded("2d", compute);
}
