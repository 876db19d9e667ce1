//! The whole reproduction of the paper, as a user runs it: `tsph paper`, end to
//! end (all runs, figures, report), against the budget of 5 s on 2 cores.

use criterion::{criterion_group, criterion_main, Criterion};
use std::process::Command;

fn paper(c: &mut Criterion) {
    let bin = env!("CARGO_BIN_EXE_tsph");
    let dir = tempfile::tempdir().expect("a temporary directory");
    let mut group = c.benchmark_group("paper");
    group.sample_size(10);
    group.bench_function("tsph paper (section 4 of the paper, end to end)", |b| {
        b.iter(|| {
            let status = Command::new(bin)
                .args(["paper", "--force", "--quiet", "--out"])
                .arg(dir.path())
                .output()
                .expect("tsph runs");
            assert!(status.status.success());
        })
    });
    group.finish();
}

criterion_group!(benches, paper);
criterion_main!(benches);
