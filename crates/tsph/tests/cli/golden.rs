//! Every 1D result, bit for bit: the outputs of `tsph run`, `paper`,
//! `compare`, `sweep` and `fit` on the shipped scenarios and on variants that
//! reach the other code paths (the collocated schemes, a run that diverges,
//! linear interpolation, wide stencils, a long bar on two threads that flows
//! and damages, hardening with a table history and a stress end) are hashed
//! and compared with the hashes recorded in `golden/1d.sha256`.
//!
//! Only what depends on the machine is left out: the wall times (the
//! `wall_seconds` line of `summary.json`, the `wall_seconds` columns of
//! `compare.csv` and `sweep.csv`, the wall column of `compare.md`), the
//! figures' pixels, and where the checkout is (the scenario paths that
//! `compare.md` and `sweep.json` name are written from the checkout's root).
//! Everything else is compared byte for byte.
//!
//! The hashes were recorded with the code before the dimension-generic core
//! (`TSPH_GOLDEN=record cargo test --release -p tsph --test cli golden`, with
//! this file, at bf72180); they are never to be recorded again for a change
//! that keeps the 1D results.

use crate::{scenario, tsph};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A run's files, hashed, under `case/`.
pub(crate) type Hashes = BTreeMap<String, String>;

pub(crate) fn hash(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// `summary.json` without its wall time.
pub(crate) fn without_wall_line(text: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("\"wall_seconds\""))
        .map(|l| format!("{l}\n"))
        .collect()
}

/// A CSV file with the cells of its `wall_seconds` column emptied.
pub(crate) fn without_wall_column(bytes: &[u8]) -> Vec<u8> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(bytes);
    let mut writer = csv::Writer::from_writer(Vec::new());
    let mut wall = None;
    for (k, record) in reader.records().enumerate() {
        let record = record.unwrap();
        if k == 0 {
            wall = record.iter().position(|c| c == "wall_seconds");
        }
        let cells: Vec<&str> = record
            .iter()
            .enumerate()
            .map(|(j, c)| if Some(j) == wall && k > 0 { "" } else { c })
            .collect();
        writer.write_record(cells).unwrap();
    }
    writer.into_inner().unwrap()
}

/// `compare.md` without the cells of its wall column.
pub(crate) fn without_wall_cells(text: &str) -> String {
    let mut wall = None;
    let mut out = String::new();
    for line in text.lines() {
        let cells: Vec<&str> = line.split('|').collect();
        if wall.is_none() {
            wall = cells.iter().position(|c| c.trim() == "wall (s)");
        }
        let kept: Vec<&str> = cells
            .iter()
            .enumerate()
            .filter(|(j, _)| Some(*j) != wall)
            .map(|(_, c)| *c)
            .collect();
        out.push_str(&kept.join("|"));
        out.push('\n');
    }
    out
}

/// `text` with the checkout's own path replaced by `<checkout>`.
pub(crate) fn without_checkout(text: &str) -> String {
    text.replace(env!("CARGO_MANIFEST_DIR"), "<checkout>/crates/tsph")
}

/// Hashes every file of `dir` (recursively) whose name ends in one of
/// `extensions`, normalised as the module says.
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
        let normalised: Vec<u8> = match name.as_str() {
            "summary.json" => without_wall_line(&String::from_utf8(bytes).unwrap()).into_bytes(),
            "compare.csv" | "sweep.csv" => without_wall_column(&bytes),
            "compare.md" => {
                without_checkout(&without_wall_cells(&String::from_utf8(bytes).unwrap()))
                    .into_bytes()
            }
            "sweep.json" => without_checkout(&String::from_utf8(bytes).unwrap()).into_bytes(),
            _ if name.ends_with(".csv") || name.ends_with(".md") || name.ends_with(".json") => {
                bytes
            }
            _ => continue,
        };
        hashes.insert(format!("{case}/{name}"), hash(&normalised));
    }
}

/// Runs `tsph` with `args` (and `threads` worker threads), expecting `code`,
/// and hashes what it wrote into `out`.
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

/// A shipped scenario with lines replaced, written into `dir`.
pub(crate) fn variant(dir: &Path, name: &str, from: &str, edits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(scenario(from)).unwrap();
    for (find, replace) in edits {
        assert!(text.contains(find), "{find} is not in {from}");
        text = text.replacen(find, replace, 1);
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

fn compute(root: &Path) -> Hashes {
    let mut hashes = Hashes::new();
    let shipped = [
        "stability_bar",
        "dyka_bar",
        "smooth_pulse_bar",
        "damage_bar",
        "damage_bar_viscoplastic",
        "damage_bar_elastic",
    ];
    for name in shipped {
        let path = scenario(&format!("{name}.toml"));
        case(
            &format!("run-{name}"),
            &["run", path.to_str().unwrap(), "-q"],
            1,
            0,
            root,
            &mut hashes,
        );
    }
    let s = |name: &str| scenario(name).to_string_lossy().into_owned();
    let (damage, dyka, stability) = (
        s("damage_bar.toml"),
        s("dyka_bar.toml"),
        s("stability_bar.toml"),
    );
    let runs: [(&str, Vec<&str>, usize, i32); 4] = [
        (
            "run-damage-rk4",
            vec!["run", &damage, "-q", "--set", "scheme=sph-rk4"],
            1,
            0,
        ),
        (
            "run-dyka-rk2-unstable",
            vec![
                "run",
                &dyka,
                "-q",
                "--set",
                "scheme=sph-rk2",
                "--set",
                "time.end=1e-3",
            ],
            1,
            1,
        ),
        (
            "run-stability-linear-wide",
            vec![
                "run",
                &stability,
                "-q",
                "--set",
                "kernel.interpolation=linear",
                "--set",
                "kernel.h_over_dx=2.2",
                "--set",
                "time.courant=0.7",
            ],
            1,
            0,
        ),
        (
            "run-stability-diverging",
            vec![
                "run",
                &stability,
                "-q",
                "--allow-unstable",
                "--set",
                "time.courant=1.5",
                "--set",
                "kernel.h_over_dx=0.6",
            ],
            1,
            1,
        ),
    ];
    for (name, args, threads, code) in &runs {
        case(name, args, *threads, *code, root, &mut hashes);
    }
    // A long bar on two threads, flowing, damaging and failing in a band
    // across blocks; and a hardening bar with a table history and a stress end.
    let long = variant(
        root,
        "long.toml",
        "damage_bar.toml",
        &[
            ("particles = 201", "particles = 40001"),
            ("fluidity = 5.0", "fluidity = 200.0"),
            ("end = 2.0e-3", "end = 6.0e-5"),
            (
                "snapshots = [5.0e-4, 5.5e-4, 6.0e-4, 7.0e-4, 8.0e-4, 1.016e-3, 1.5e-3, 2.0e-3]",
                "snapshots = [3.0e-5, 6.0e-5]\n\n[[initial]]\nfrom = 0.9\nto = 1.1\nstress = -6.0e7",
            ),
        ],
    );
    case(
        "run-long-two-threads",
        &["run", &long, "-q"],
        2,
        0,
        root,
        &mut hashes,
    );
    let hardening = variant(
        root,
        "hardening.toml",
        "damage_bar_viscoplastic.toml",
        &[
            ("hardening_modulus = -3.6e9", "hardening_modulus = 2.0e9"),
            ("exponent = 1.0", "exponent = 2.0"),
            ("courant = 1.0", "courant = 0.8"),
            (
                "history = { shape = \"pulse\", amplitude = 1.0, duration = 5.0e-4 }",
                "history = { shape = \"table\", times = [0.0, 1.0e-4, 4.0e-4], values = [0.0, 1.8, 0.5] }",
            ),
            (
                "type = \"fixed\"",
                "type = \"stress\"\nhistory = { shape = \"smooth-pulse\", amplitude = -1.2e7, duration = 3.0e-4 }",
            ),
        ],
    );
    case(
        "run-hardening-table-stress",
        &["run", &hardening, "-q"],
        1,
        0,
        root,
        &mut hashes,
    );
    case("paper", &["paper", "-q"], 1, 0, root, &mut hashes);
    case("compare-dyka", &["compare", &dyka], 1, 0, root, &mut hashes);
    case(
        "compare-damage",
        &["compare", &damage],
        1,
        0,
        root,
        &mut hashes,
    );
    case(
        "sweep-stability",
        &[
            "sweep",
            &stability,
            "-q",
            "--jobs",
            "2",
            "--vary",
            "kernel.h_over_dx=0.6,1.0,1.5",
            "--vary",
            "time.courant=0.5,1",
        ],
        2,
        0,
        root,
        &mut hashes,
    );
    case(
        "fit-damage",
        &[
            "fit",
            &damage,
            "--target",
            "damage@2.0:1.5e-3=0.94",
            "--free",
            "material.fluidity=0.3:1.5",
        ],
        2,
        0,
        root,
        &mut hashes,
    );
    hashes
}

#[test]
fn every_1d_result_is_unchanged_to_the_bit() {
    check_recorded("1d", compute);
}

/// Computes the hashes with `compute` into a temporary directory (or
/// `TSPH_GOLDEN_DIR`, to compare two trees by hand) and compares them with
/// `golden/{name}.sha256`, or records them there with `TSPH_GOLDEN=record`.
pub(crate) fn check_recorded(name: &str, compute: fn(&Path) -> Hashes) {
    let golden = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/cli/golden")
        .join(format!("{name}.sha256"));
    let dir = tempfile::tempdir().unwrap();
    let root = std::env::var_os("TSPH_GOLDEN_DIR").map_or(dir.path().to_path_buf(), PathBuf::from);
    let hashes = compute(&root);
    let text: String = hashes
        .iter()
        .map(|(file, h)| format!("{h}  {file}\n"))
        .collect();
    if std::env::var("TSPH_GOLDEN").as_deref() == Ok("record") {
        std::fs::write(&golden, &text).unwrap();
        return;
    }
    let recorded = std::fs::read_to_string(&golden).expect("the recorded hashes");
    let recorded: Hashes = recorded
        .lines()
        .filter_map(|l| l.split_once("  "))
        .map(|(h, f)| (f.to_string(), h.to_string()))
        .collect();
    let differ: Vec<String> = recorded
        .keys()
        .chain(hashes.keys())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .filter(|f| recorded.get(*f) != hashes.get(*f))
        .map(|f| match (recorded.get(f), hashes.get(f)) {
            (Some(_), Some(_)) => format!("{f}: differs"),
            (Some(_), None) => format!("{f}: no longer written"),
            _ => format!("{f}: new"),
        })
        .collect();
    assert!(
        differ.is_empty(),
        "{} of {} files differ from the recorded {name} results:\n{}",
        differ.len(),
        recorded.len(),
        differ.join("\n")
    );
}
