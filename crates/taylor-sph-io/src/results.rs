//! The results of a run in its output directory, for a body of any
//! dimension: `probes.csv`, `edges.csv` (where `[[boundary]]` entries are
//! loaded), `snapshots.csv`, the snapshots as VTK files (`snapshots/*.vtu`
//! and `snapshots.pvd`), `summary.json`, and `last_state.csv` of a failed run;
//! each written whole.

use crate::output::OutputDir;
use crate::records::{edges_csv, samples_csv, Summary};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::geometry::Lattice;
use taylor_sph::{Records, Scenario, Simulation, Snapshot};

/// The files a run writes besides `snapshots/`; a failed run writes
/// `last_state.csv` too.
pub const RESULT_FILES: [&str; 7] = [
    "probes.csv",
    "edges.csv",
    "snapshots.csv",
    "snapshots.pvd",
    "summary.json",
    "scenario.toml",
    "last_state.csv",
];

/// How a run that wrote results ended: its wall time (s) and why it failed,
/// if it did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ending {
    /// The wall time of the run (s), building not included.
    pub wall_seconds: f64,
    /// Why it stopped before its end.
    pub failure: Option<String>,
}

/// Writes the results of the run of `scenario` by `sim`, which recorded
/// `records`, into `out`.
pub fn write_results<const D: usize>(
    out: &OutputDir,
    scenario: &Scenario<D>,
    sim: &Simulation<D>,
    records: &Records<D>,
    ending: &Ending,
) -> anyhow::Result<()>
where
    Dim<D>: Dimension<D>,
{
    let files = write_vtk(out, &records.snapshots, sim.lattice())?;
    let mut summary = Summary::new(scenario, sim, records, &files);
    summary.wall_seconds = ending.wall_seconds;
    summary.error = ending.failure.clone();
    out.write("probes.csv", &samples_csv(&records.probes)?)?;
    if !records.edge_keys.is_empty() {
        out.write("edges.csv", &edges_csv(records)?)?;
    }
    let all = records.snapshots.iter().flat_map(|s| &s.samples);
    out.write("snapshots.csv", &samples_csv(all)?)?;
    out.write("snapshots.pvd", &crate::vtu::pvd(&files))?;
    if ending.failure.is_some() {
        let state = sim.state();
        out.write(
            "last_state.csv",
            &samples_csv(&sim.samples(0..state.len()))?,
        )?;
    }
    out.write("summary.json", &summary.to_json()?)
}

/// The name of snapshot `k` of `count` in `snapshots/`, numbered from 0 with
/// as many digits as the last needs.
fn snapshot_file(k: usize, count: usize) -> String {
    let width = count.saturating_sub(1).to_string().len();
    format!("snapshot_{k:0width$}.vtu")
}

/// Writes the VTK files of `snapshots` on the cells of `lattice` into
/// `snapshots/` of `out`, in place of any there, and returns their times and
/// paths relative to `out`. The cells are listed only if there is a snapshot
/// (64 bytes a cell in 3D).
fn write_vtk<const D: usize>(
    out: &OutputDir,
    snapshots: &[Snapshot<D>],
    lattice: &Lattice<D>,
) -> anyhow::Result<Vec<(f64, String)>>
where
    Dim<D>: Dimension<D>,
{
    let dir = out.path().join("snapshots");
    let vtk = OutputDir::existing(&dir);
    if dir.exists() {
        for entry in std::fs::read_dir(&dir)? {
            let path = entry?.path();
            if path.extension().is_some_and(|e| e == "vtu") {
                std::fs::remove_file(path)?;
            }
        }
    }
    std::fs::create_dir_all(&dir)?;
    let mut files = Vec::new();
    if snapshots.is_empty() {
        return Ok(files);
    }
    let cells = lattice.cells();
    for (k, snapshot) in snapshots.iter().enumerate() {
        let name = snapshot_file(k, snapshots.len());
        vtk.write(&name, &crate::vtu::vtu(snapshot, &cells))?;
        files.push((snapshot.time, format!("snapshots/{name}")));
    }
    Ok(files)
}
