//! Checkpoints and `tsph resume`: a run killed at random steps (SIGKILL) and
//! resumed ends with the files of the run never stopped, byte for byte
//! (summary.json's wall time aside), for section 4.3's bar, a bar on two
//! threads resumed on one, a 2D impact and a 3D wave (VTU series included); the states a kill during the
//! writing of a checkpoint can leave resume as well; a directory that cannot
//! resume is refused with exit code 2 and left as it was.

use super::{scenario, tsph};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Every file of a run directory (subdirectories too) with its bytes;
/// summary.json without its wall time.
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let name = path.strip_prefix(dir).unwrap().display().to_string();
            let mut bytes = std::fs::read(&path).unwrap();
            if name == "summary.json" {
                let text = String::from_utf8(bytes).unwrap();
                let kept: Vec<&str> = text
                    .lines()
                    .filter(|l| !l.contains("\"wall_seconds\""))
                    .collect();
                bytes = kept.join("\n").into_bytes();
            }
            files.insert(name, bytes);
        }
    }
    files
}

/// `tsph run` of `args` into `out`, checkpointing every `every`, with
/// `threads` rayon threads; killed with SIGKILL `delay` after its first
/// checkpoint appeared. Returns whether the kill landed before the run ended.
fn killed(args: &[&str], out: &Path, every: &str, threads: &str, delay: Duration) -> bool {
    killed_after("checkpoint.tsph", args, out, every, threads, delay)
}

/// As [`killed`], the delay counted from the appearance of `first` in `out`.
fn killed_after(
    first: &str,
    args: &[&str],
    out: &Path,
    every: &str,
    threads: &str,
    delay: Duration,
) -> bool {
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("tsph"))
        .arg("run")
        .args(args)
        .args(["--quiet", "--checkpoint-every", every, "--out"])
        .arg(out)
        .env("RAYON_NUM_THREADS", threads)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !out.join(first).exists() && start.elapsed() < Duration::from_secs(60) {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    std::thread::sleep(delay);
    let landed = child.try_wait().unwrap().is_none();
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    landed && !out.join("summary.json").exists()
}

fn resume(dir: &Path, threads: &str) -> assert_cmd::assert::Assert {
    tsph()
        .args(["resume", "--quiet"])
        .arg(dir)
        .env("RAYON_NUM_THREADS", threads)
        .assert()
}

/// The bytes of the last checkpoint of `dir`: distinct bytes, distinct
/// kill points.
fn checkpoint_bytes(dir: &Path) -> Vec<u8> {
    std::fs::read(dir.join("checkpoint.tsph"))
        .or_else(|_| std::fs::read(dir.join("checkpoint.previous.tsph")))
        .unwrap()
}

/// The run of `args` whole (no checkpoints), then with checkpoints every
/// `every`, killed after each of `delays` and resumed (on `threads.1`
/// threads, the run on `threads.0`): every resumed directory holds the
/// whole run's results, and nothing else.
fn killed_and_resumed(args: &[&str], every: &str, threads: (&str, &str), delays: &[u64]) {
    let root = tempfile::tempdir().unwrap();
    let whole = root.path().join("whole");
    tsph()
        .arg("run")
        .args(args)
        .args(["--quiet", "--out"])
        .arg(&whole)
        .env("RAYON_NUM_THREADS", threads.0)
        .assert()
        .success();
    let expected = results(&whole);
    // The fixed moments, and one that changes from run to run (said on failure).
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    let delays = [delays, &[u64::from(nanos) % 500]].concat();
    let mut kills = Vec::new();
    for (k, &ms) in delays.iter().enumerate() {
        let out = root.path().join(format!("cut{k}"));
        if !killed(args, &out, every, threads.0, Duration::from_millis(ms)) {
            continue;
        }
        kills.push(checkpoint_bytes(&out));
        resume(&out, threads.1).success();
        assert_eq!(
            results(&out).keys().collect::<Vec<_>>(),
            expected.keys().collect::<Vec<_>>(),
            "killed after {ms} ms"
        );
        for (name, bytes) in &expected {
            assert!(
                results(&out)[name] == *bytes,
                "{name} differs after a kill {ms} ms in"
            );
        }
    }
    kills.dedup();
    assert!(
        kills.len() >= 2,
        "only {} distinct kill points of {}",
        kills.len(),
        delays.len()
    );
}

#[test]
fn section_4_3_killed_and_resumed_equals_the_whole_run() {
    let bar = scenario("damage_bar.toml");
    let bar = bar.to_str().unwrap();
    killed_and_resumed(&[bar], "1", ("1", "1"), &[0, 40, 150, 400]);
}

/// The arguments of the smooth pulse `bar` with 20001 particles (its steps
/// run in parallel) to t = 2.5 ms: 20 000 steps, about a second.
fn long_bar(bar: &Path) -> Vec<&str> {
    let sets = [
        "bar.particles=20001",
        "time.end=2.5e-3",
        "output.snapshots=[1e-3, 2.5e-3]",
    ];
    let mut args = vec![bar.to_str().unwrap()];
    for set in sets {
        args.extend(["--set", set]);
    }
    args
}

#[test]
fn a_bar_on_two_threads_killed_and_resumed_on_one_equals_the_whole_run() {
    let bar = scenario("smooth_pulse_bar.toml");
    killed_and_resumed(&long_bar(&bar), "400", ("2", "1"), &[50, 300, 700]);
}

#[test]
fn a_2d_impact_killed_and_resumed_equals_the_whole_run() {
    let plate = scenario("damage_plate.toml");
    killed_and_resumed(
        &[plate.to_str().unwrap()],
        "20",
        ("2", "1"),
        &[30, 200, 600],
    );
}

#[test]
fn a_3d_wave_killed_and_resumed_equals_the_whole_run() {
    let solid = scenario("solid_p_wave.toml");
    killed_and_resumed(
        &[solid.to_str().unwrap()],
        "10",
        ("2", "1"),
        &[20, 200, 500],
    );
}

/// A directory of the section 4.3 bar killed after some checkpoints, and the
/// directory of the same run whole.
fn killed_bar(root: &Path) -> (PathBuf, BTreeMap<String, Vec<u8>>) {
    let bar = scenario("damage_bar.toml");
    let whole = root.join("whole");
    tsph()
        .arg("run")
        .arg(&bar)
        .args(["--quiet", "--out"])
        .arg(&whole)
        .assert()
        .success();
    let cut = root.join("cut");
    // Killed soon after the second checkpoint; again if the kill fell between
    // the renames of a checkpoint (then only one of the two is there), or
    // came after the run ended (a loaded machine's timings vary).
    for ms in [20, 5, 0, 50, 10, 2, 30, 1, 15, 0] {
        let _ = std::fs::remove_dir_all(&cut);
        if killed_after(
            "checkpoint.previous.tsph",
            &[bar.to_str().unwrap()],
            &cut,
            "1",
            "1",
            Duration::from_millis(ms),
        ) && cut.join("checkpoint.previous.tsph").exists()
            && cut.join("checkpoint.tsph").exists()
        {
            return (cut, results(&whole));
        }
    }
    panic!("no kill landed with two checkpoints written");
}

#[test]
fn the_states_a_kill_while_writing_a_checkpoint_leaves_resume() {
    let root = tempfile::tempdir().unwrap();
    let (cut, expected) = killed_bar(root.path());
    let latest = std::fs::read(cut.join("checkpoint.tsph")).unwrap();
    let states: [(&str, Damage); 3] = [
        // Killed while the new checkpoint was written to its temporary file.
        ("a half-written temporary", |d, latest| {
            std::fs::write(
                d.join(".checkpoint.tsph.x1Y2z3"),
                &latest[..latest.len() / 2],
            )
            .unwrap();
        }),
        // Killed after the last one became the previous, before the new one took its place.
        ("only the previous", |d, latest| {
            std::fs::rename(
                d.join("checkpoint.tsph"),
                d.join("checkpoint.previous.tsph"),
            )
            .unwrap();
            std::fs::write(d.join(".checkpoint.tsph.a1B2c3"), latest).unwrap();
        }),
        // The latest damaged on the disk: the previous one is used, with a warning.
        ("a damaged latest", |d, latest| {
            std::fs::write(d.join("checkpoint.tsph"), &latest[..latest.len() - 100]).unwrap();
        }),
    ];
    for (k, (what, make)) in states.into_iter().enumerate() {
        let dir = root.path().join(format!("state{k}"));
        copy_dir(&cut, &dir);
        make(&dir, &latest);
        let assert = resume(&dir, "1").success();
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        assert_eq!(results(&dir), expected, "{what}");
        if what == "a damaged latest" {
            assert!(
                stderr.contains("truncated") && stderr.contains("resuming from"),
                "{stderr}"
            );
        }
    }
}

/// What a kill (or the disk) did to a run directory, given its latest checkpoint's bytes.
type Damage = fn(&Path, &[u8]);

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, target).unwrap();
        }
    }
}

/// Every file of `dir` and of its directories with its bytes, checkpoints
/// included.
fn everything(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return BTreeMap::new();
    };
    let mut files = BTreeMap::new();
    for e in entries {
        let path = e.unwrap().path();
        if path.is_dir() {
            files.extend(everything(&path));
        } else {
            let bytes = std::fs::read(&path).unwrap();
            files.insert(path, bytes);
        }
    }
    files
}

#[test]
fn a_directory_that_cannot_resume_is_refused_and_left_as_it_was() {
    let root = tempfile::tempdir().unwrap();
    let (cut, _) = killed_bar(root.path());
    let refused = |dir: &Path, needles: &[&str]| {
        let before = everything(dir);
        let assert = resume(dir, "1").code(2);
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        for needle in needles {
            assert!(stderr.contains(needle), "`{needle}` not in: {stderr}");
        }
        assert_eq!(everything(dir), before, "{stderr}");
    };
    // `tsph run` into the directory of a stopped run points to `tsph resume`.
    let before = everything(&cut);
    let assert = tsph()
        .arg("run")
        .arg(scenario("damage_bar.toml"))
        .arg("--out")
        .arg(&cut)
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
    let hint = format!(
        "holds a stopped run; continue it with `tsph resume {}`",
        cut.display()
    );
    assert!(stderr.contains(&hint), "{stderr}");
    assert_eq!(everything(&cut), before);
    // No checkpoint: an empty directory, and that of a completed run.
    let empty = root.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    refused(&empty, &["no checkpoint to resume from"]);
    refused(&root.path().join("whole"), &["no checkpoint", "completed"]);
    refused(&root.path().join("missing"), &["not a directory"]);
    // Both checkpoints damaged: a byte changed in one, the other cut short.
    let damaged = root.path().join("damaged");
    copy_dir(&cut, &damaged);
    let mut bytes = std::fs::read(damaged.join("checkpoint.tsph")).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 1;
    std::fs::write(damaged.join("checkpoint.tsph"), &bytes).unwrap();
    let previous = std::fs::read(damaged.join("checkpoint.previous.tsph")).unwrap();
    std::fs::write(damaged.join("checkpoint.previous.tsph"), &previous[..10]).unwrap();
    refused(
        &damaged,
        &["no good checkpoint", "checksum does not match", "truncated"],
    );
    // Not a checkpoint at all.
    let other = root.path().join("other");
    copy_dir(&cut, &other);
    std::fs::remove_file(other.join("checkpoint.previous.tsph")).unwrap();
    std::fs::write(other.join("checkpoint.tsph"), "t = 1\n").unwrap();
    refused(&other, &["not a taylor-sph checkpoint"]);
    // The scenario edited since.
    let edited = root.path().join("edited");
    copy_dir(&cut, &edited);
    let text = std::fs::read_to_string(edited.join("scenario.toml")).unwrap();
    std::fs::write(edited.join("scenario.toml"), text + "# edited\n").unwrap();
    refused(
        &edited,
        &["scenario.toml", "not the scenario", "edited since"],
    );
}

#[cfg(unix)]
#[test]
fn ctrl_c_writes_a_checkpoint_and_the_resumed_run_ends_as_the_whole_run() {
    let root = tempfile::tempdir().unwrap();
    let bar = scenario("smooth_pulse_bar.toml");
    let args = [
        "--set",
        "bar.particles=20001",
        "--set",
        "time.end=5e-3",
        "--set",
        "output.snapshots=[5e-3]",
    ];
    let whole = root.path().join("whole");
    tsph()
        .arg("run")
        .arg(&bar)
        .args(args)
        .args(["--quiet", "--out"])
        .arg(&whole)
        .assert()
        .success();
    let out = root.path().join("r");
    let child = Command::new(assert_cmd::cargo::cargo_bin("tsph"))
        .arg("run")
        .arg(&bar)
        .args(args)
        .arg("--out")
        .arg(&out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the run is under way (its scenario.toml is written), then interrupt.
    let start = Instant::now();
    while !out.join("scenario.toml").exists() && start.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(Duration::from_millis(200));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130));
    let stderr = String::from_utf8_lossy(&output.stderr);
    let hint = format!("tsph resume {}", out.display());
    assert!(
        stderr.contains("interrupted") && stderr.contains(&hint),
        "{stderr}"
    );
    assert!(out.join("checkpoint.tsph").exists());
    assert!(!out.join("summary.json").exists());
    resume(&out, "2").success();
    assert_eq!(results(&out), results(&whole));
}

#[test]
fn a_cadence_that_is_neither_steps_nor_a_duration_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for bad in ["0", "ten", "5 min", "0s"] {
        let assert = tsph()
            .arg("run")
            .arg(scenario("damage_bar.toml"))
            .args(["--checkpoint-every", bad, "--out"])
            .arg(dir.path().join("r"))
            .assert()
            .code(2);
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        assert!(
            stderr.contains("--checkpoint-every") && stderr.contains("30s, 10m, 2h"),
            "{bad}: {stderr}"
        );
    }
    assert!(!dir.path().join("r").exists());
}

#[test]
fn a_cadence_in_seconds_writes_checkpoints_as_the_run_goes() {
    // Every 0.05 s of wall time: the 20001-particle bar takes about a second.
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("r");
    let bar = scenario("smooth_pulse_bar.toml");
    assert!(
        killed(
            &long_bar(&bar),
            &out,
            "0.05s",
            "2",
            Duration::from_millis(150)
        ),
        "the run ended before the kill"
    );
    assert!(out.join("checkpoint.previous.tsph").exists() || out.join("checkpoint.tsph").exists());
    resume(&out, "2").success();
    assert!(out.join("summary.json").exists());
    assert!(!out.join("checkpoint.tsph").exists());
}
