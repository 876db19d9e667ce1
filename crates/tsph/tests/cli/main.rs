//! The `tsph` command as a user runs it.

mod commands;
mod errors;
mod golden;
mod golden_2d;
mod plane;
mod plane_studies;
mod resume;
mod run;
mod scenarios;
mod solid;

use assert_cmd::Command;
use std::path::PathBuf;

/// The `tsph` binary built by cargo.
pub fn tsph() -> Command {
    Command::cargo_bin("tsph").expect("the tsph binary is built")
}

/// A shipped scenario file.
pub fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name)
}

/// A shipped scenario's text with `replace` substituted for `find`, written to `dir`.
pub fn edited(dir: &std::path::Path, name: &str, find: &str, replace: &str) -> PathBuf {
    let text = std::fs::read_to_string(scenario(name)).unwrap();
    assert!(text.contains(find), "{find} is not in {name}");
    let path = dir.join(name);
    std::fs::write(&path, text.replacen(find, replace, 1)).unwrap();
    path
}

/// The 1-based line of the first line of a shipped scenario that contains `needle`.
pub fn line_of(name: &str, needle: &str) -> usize {
    let text = std::fs::read_to_string(scenario(name)).unwrap();
    1 + text
        .lines()
        .position(|l| l.contains(needle))
        .expect("needle in file")
}
