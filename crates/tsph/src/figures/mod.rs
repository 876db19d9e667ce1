//! The figures of a run or sweep directory, drawn from its files: for a run,
//! the probe histories and the profiles of the snapshots along a bar
//! (`profiles.rs`), or colour maps of a body's fields (`maps.rs`), by the
//! dimension of its scenario; for a sweep, its errors against each varied key
//! (`sweep.rs`). `plot.rs` and `colour_map.rs` draw them.

pub mod colour_map;
pub mod compare;
mod maps;
pub mod plot;
mod profiles;
mod sweep;

pub use maps::{Maps, Slice, DEFAULT_FIELDS};
pub use sweep::plot_sweep;

use clap::Args;
use plot::{Panel, Series, Stroke};
use std::path::{Path, PathBuf};
use taylor_sph::AnyScenario;
use taylor_sph_io::scenario_file::ScenarioFile;
use taylor_sph_io::BadInput;

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A directory written by `tsph run` or `tsph sweep`.
    pub dir: PathBuf,
    /// A body's run: the field mapped at the snapshots (repeatable; default
    /// speed and mises): a column of snapshots.csv besides t and the
    /// coordinates, or speed (|v|), mises (von Mises stress) or pressure.
    #[arg(long = "field", value_name = "NAME")]
    pub fields: Vec<String>,
    /// A body's run: the snapshot mapped, numbered from 0 as in snapshots/
    /// (repeatable; default every snapshot).
    #[arg(long = "snapshot", value_name = "K")]
    pub snapshots: Vec<usize>,
    /// A solid's run: the plane of the colour maps, as AXIS=VALUE in m, e.g.
    /// z=0.05; the lattice plane nearest it is drawn (repeatable; default the
    /// three mid-planes).
    #[arg(long = "slice", value_name = "AXIS=VALUE")]
    pub slices: Vec<Slice>,
}

/// Items grouped by a key, in the order the keys first appear.
pub fn group_by<T, K: PartialEq>(
    items: impl IntoIterator<Item = T>,
    key: impl Fn(&T) -> K,
) -> Vec<(K, Vec<T>)> {
    let mut groups: Vec<(K, Vec<T>)> = Vec::new();
    for item in items {
        let k = key(&item);
        match groups.iter_mut().find(|g| g.0 == k) {
            Some(g) => g.1.push(item),
            None => groups.push((k, vec![item])),
        }
    }
    groups
}

/// Draws the figures of whatever `args.dir` holds: the run of a scenario,
/// or a sweep.
pub fn plot_dir(args: &PlotArgs) -> anyhow::Result<()> {
    let dir = args.dir.as_path();
    let maps = Maps {
        fields: &args.fields,
        snapshots: &args.snapshots,
        slices: &args.slices,
    };
    if dir.join("sweep.csv").is_file() {
        plot_sweep(dir)
    } else if dir.join("probes.csv").is_file() {
        plot_run(dir, &maps)
    } else {
        Err(BadInput::new(format!(
            "{}: holds neither probes.csv (from tsph run) nor sweep.csv (from tsph sweep)",
            dir.display()
        ))
        .into())
    }
}

/// The figures of the run in `dir`, by the dimension of its `scenario.toml`:
/// profiles along a bar, colour maps (`maps`: the fields and snapshots
/// chosen) of a body.
pub fn plot_run(dir: &Path, maps: &Maps) -> anyhow::Result<()> {
    let path = dir.join("scenario.toml");
    let file = ScenarioFile::read(&path)
        .map_err(|e| BadInput::new(format!("{}: not a tsph run directory: {e}", dir.display())))?;
    let chosen = !maps.fields.is_empty() || !maps.snapshots.is_empty() || !maps.slices.is_empty();
    if chosen && file.scenario.dimension() == 1 {
        return Err(BadInput::new(format!(
            "{}: --field, --snapshot and --slice choose the colour maps of a body's run; this is a bar's",
            dir.display()
        ))
        .into());
    }
    let name = file.scenario.name().unwrap_or("run").to_string();
    match &file.scenario {
        AnyScenario::One(_) => profiles::plot_bar(dir, &name, &file.scenario),
        _ => maps::plot_body(dir, &name, maps),
    }
}

fn series(label: String, points: Vec<(f64, f64)>, stroke: Stroke, colour: usize) -> Series {
    Series {
        label,
        points,
        stroke,
        colour: Some(colour),
    }
}

fn panel(title: String, x: &str, y: &str, series: Vec<Series>) -> Panel {
    Panel {
        title,
        x_label: x.into(),
        y_label: y.into(),
        series,
        log_y: false,
        y_limits: None,
    }
}
