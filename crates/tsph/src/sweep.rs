//! `tsph sweep`: the cartesian product of varied keys, run in parallel, tabulated.

use crate::args::{at_least, OutputArgs, ScenarioArgs};
use crate::progress::{catch_interrupts, interrupted, Progress};
use clap::Args;
use rayon::prelude::*;
use std::sync::Mutex;
use taylor_sph::with_dimension;
use taylor_sph_io::output::OutputDir;
use taylor_sph_io::records::{cell, table_csv};
use taylor_sph_io::scenario_file::ScenarioFile;
use taylor_sph_io::sweep::{
    cartesian, numeric_columns, parse_vary, run_one, Row, Vary, STEPS_COLUMN,
};
use taylor_sph_io::Interrupted;

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// A key and its values: key=v1,v2,... or key=start:stop:step (stop included).
    /// Repeat for a cartesian product, e.g. --vary kernel.h_over_dx=0.6,1.0
    /// --vary time.courant=0.5:1:0.25
    #[arg(long, required = true, value_name = "KEY=VALUES")]
    pub vary: Vec<String>,
    #[command(flatten)]
    pub output: OutputArgs,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Number of runs at once, at least 1 (default: one per core).
    #[arg(long, short, value_parser = at_least(1))]
    pub jobs: Option<usize>,
}

pub fn sweep(args: SweepArgs) -> anyhow::Result<()> {
    let varies: Vec<Vary> = args
        .vary
        .iter()
        .map(|v| parse_vary(v))
        .collect::<Result<_, _>>()?;
    let base =
        ScenarioFile::read(&args.scenario.scenario)?.with_overrides(&args.scenario.overrides)?;
    // Every combination must parse: a misspelt key is bad input for the whole
    // sweep, while a value the physics refuses (C > 1) is one refused run.
    let combos = cartesian(&varies);
    let files: Vec<ScenarioFile> = combos
        .iter()
        .map(|values| {
            let overrides: Vec<String> = varies
                .iter()
                .zip(values)
                .map(|(v, value)| format!("{}={value}", v.key))
                .collect();
            base.clone_with_overrides(&overrides)
        })
        .collect::<Result<_, _>>()?;
    let out = OutputDir::prepare(&args.output.out, args.output.force)?;
    catch_interrupts();
    let snapshots = base.scenario.snapshot_times().to_vec();
    let dimension = base.scenario.dimension();
    let rows = run_all(&args, &files, &combos, &snapshots)?;
    if interrupted() || rows.iter().any(Option::is_none) {
        return Err(Interrupted("sweep interrupted; nothing was written".into()).into());
    }
    let table = table(&varies, &snapshots, dimension, rows.into_iter().flatten())?;
    for name in ["sweep.csv", "sweep.json", "scenario.toml"] {
        out.remove_stale(name)?;
    }
    out.write("scenario.toml", base.text.as_bytes())?;
    let meta = serde_json::json!({
        "scenario": base.path,
        "varied": varies.iter().map(|v| &v.key).collect::<Vec<_>>(),
        "runs": combos.len(),
        "snapshots": snapshots,
    });
    out.write("sweep.json", &serde_json::to_vec_pretty(&meta)?)?;
    out.write("sweep.csv", &table)?;
    crate::figures::plot_sweep(out.path())
}

/// Runs every file of the sweep (its values `combos`) on a pool of
/// `--jobs` threads, each run on one; a row each, or none for a run not
/// started because of Ctrl-C.
fn run_all(
    args: &SweepArgs,
    files: &[ScenarioFile],
    combos: &[Vec<String>],
    snapshots: &[f64],
) -> anyhow::Result<Vec<Option<Row>>> {
    let progress = Mutex::new(Progress::new(files.len() as u64, "runs", args.quiet));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()?;
    let allow_unstable = args.scenario.allow_unstable;
    let rows = pool.install(|| {
        files
            .par_iter()
            .zip(combos)
            .map(|(file, values)| {
                if interrupted() {
                    return None;
                }
                let row = with_dimension!(&file.scenario, s => {
                    run_one(s, values.clone(), allow_unstable, snapshots)
                });
                if let Ok(mut p) = progress.lock() {
                    p.inc();
                }
                Some(row)
            })
            .collect()
    });
    if let Ok(p) = progress.lock() {
        p.finish();
    }
    Ok(rows)
}

/// `sweep.csv`: the varied keys, the status and the numbers of each run.
fn table(
    varies: &[Vary],
    snapshots: &[f64],
    dimension: usize,
    rows: impl Iterator<Item = Row>,
) -> anyhow::Result<Vec<u8>> {
    let mut header: Vec<String> = varies.iter().map(|v| v.key.clone()).collect();
    header.push("status".into());
    header.extend(numeric_columns(snapshots, dimension));
    let records: Vec<Vec<String>> = rows
        .map(|row| {
            let mut record = row.values;
            record.push(row.status);
            record.extend(row.numbers.iter().enumerate().map(|(j, n)| match n {
                // The step count is a whole number.
                Some(v) if j == STEPS_COLUMN => format!("{}", *v as u64),
                v => cell(*v),
            }));
            record
        })
        .collect();
    table_csv(&header, &records)
}
