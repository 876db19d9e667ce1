//! `tsph run` of a body in plane strain: `probes.csv`, `snapshots.csv`, the
//! snapshots as VTK files (`snapshots/*.vtu` and `snapshots.pvd`), and
//! `summary.json`, each written whole.

use crate::checkpoints::{Checkpointer, Note};
use crate::cli::{RunArgs, RunFailed};
use crate::output::OutputDir;
use crate::run::{failure, run_with_progress, start};
use crate::scenario_file::ScenarioFile;
use serde::Serialize;
use taylor_sph::energy::EnergyAccount;
use taylor_sph::scenario::PlaneScenario;
use taylor_sph::{Event, Records, Sample, Simulation, Snapshot};

/// The columns of every sample file of a body.
pub const COLUMNS: [&str; 14] = [
    "t", "x", "y", "vx", "vy", "sxx", "syy", "sxy", "szz", "exx", "eyy", "exy", "kappa", "damage",
];

/// The files a run of a body writes besides `snapshots/`; a failed run
/// writes `last_state.csv` too.
pub const RESULT_FILES: [&str; 7] = [
    "probes.csv",
    "edges.csv",
    "snapshots.csv",
    "snapshots.pvd",
    "summary.json",
    "scenario.toml",
    "last_state.csv",
];

/// CSV with the header of [`COLUMNS`], one row per sample.
pub fn samples_csv<'a>(
    samples: impl IntoIterator<Item = &'a Sample<2>>,
) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(COLUMNS)?;
    for s in samples {
        let [x, y] = s.position;
        let [vx, vy] = s.velocity;
        let [sxx, syy, sxy, szz] = s.stress;
        let [exx, eyy, exy] = s.strain;
        w.serialize((
            s.t, x, y, vx, vy, sxx, syy, sxy, szz, exx, eyy, exy, s.kappa, s.damage,
        ))?;
    }
    Ok(w.into_inner()?)
}

/// CSV of the loads of the `[[boundary]]` entries, one row per step: t, then
/// for each entry `boundary[k].fx`, `.fy` (N/m) and `.ux`, `.uy` (m).
pub fn edges_csv(records: &Records<2>) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["t".to_string()];
    for key in &records.edge_keys {
        header.extend(["fx", "fy", "ux", "uy"].map(|f| format!("{key}.{f}")));
    }
    w.write_record(&header)?;
    for loads in &records.edges {
        let mut row = vec![loads.t];
        for (f, u) in loads.force.iter().zip(&loads.displacement) {
            row.extend([f[0], f[1], u[0], u[1]]);
        }
        w.serialize(row)?;
    }
    Ok(w.into_inner()?)
}

/// What `summary.json` says of a run of a body.
#[derive(Debug, Serialize)]
struct PlaneSummary<'a> {
    name: Option<&'a str>,
    /// "completed", "failed", or "in progress" (a run from Python not yet
    /// at its end).
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
    /// Sites of the lattice along x and y (the real particles of the whole
    /// rectangle).
    particles: [usize; 2],
    real_particles: usize,
    virtual_particles: usize,
    h_over_dx: f64,
    /// dx, dy (m).
    spacing: [f64; 2],
    dt: f64,
    /// c_p dt / min(dx, dy).
    courant: f64,
    /// c_p (m/s).
    p_wave_speed: f64,
    steps: u64,
    t_end: f64,
    wall_seconds: f64,
    probes: Vec<ProbeSummary>,
    snapshots: Vec<SnapshotSummary>,
    /// The largest damage reached, with where and when first reached.
    peak_damage: Option<Event<2>>,
    /// The first particle to fail: time and place.
    first_failure: Option<Event<2>>,
    /// The real particles failed at the last state.
    failed_particles: usize,
    /// Kinetic, stored elastic and dissipated energy, and the work through the
    /// edges (J/m: per metre of depth).
    energy: EnergyAccount,
}

#[derive(Debug, Serialize)]
struct ProbeSummary {
    requested: [f64; 2],
    x: f64,
    y: f64,
    particle: usize,
}

#[derive(Debug, Serialize)]
struct SnapshotSummary {
    requested: f64,
    t: f64,
    step: u64,
    /// Its VTK file, where `tsph run` wrote one.
    #[serde(skip_serializing_if = "Option::is_none")]
    file: Option<String>,
    /// Relative L2 error of the velocity against the exact solution (eq.
    /// 35), where the body is in uniaxial strain; else absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    l2_velocity_error: Option<f64>,
    /// Relative energy-norm error of the stress (eq. 36), likewise.
    #[serde(skip_serializing_if = "Option::is_none")]
    energy_error: Option<f64>,
}

impl<'a> PlaneSummary<'a> {
    fn new(
        s: &'a PlaneScenario,
        sim: &Simulation<2>,
        records: &Records<2>,
        files: &[(f64, String)],
    ) -> Self {
        let plan = sim.plan();
        PlaneSummary {
            name: s.name.as_deref(),
            status: "completed",
            error: None,
            particles: s.body.particles,
            real_particles: sim.body().real.len(),
            virtual_particles: sim.body().virtual_.len(),
            h_over_dx: s.kernel.h_over_dx,
            spacing: s.spacing(),
            dt: plan.dt,
            courant: plan.courant,
            p_wave_speed: plan.wave_speed,
            steps: plan.steps,
            t_end: plan.t_end,
            wall_seconds: 0.0,
            probes: Vec::new(),
            snapshots: records
                .snapshots
                .iter()
                .enumerate()
                .map(|(k, snapshot)| SnapshotSummary {
                    requested: snapshot.requested,
                    t: snapshot.time,
                    step: snapshot.step,
                    file: files.get(k).map(|(_, file)| file.clone()),
                    l2_velocity_error: snapshot.errors.and_then(|e| e.l2_velocity),
                    energy_error: snapshot.errors.and_then(|e| e.energy),
                })
                .collect(),
            peak_damage: records.peak_damage,
            first_failure: records.first_failure,
            failed_particles: sim.state().failed().iter().filter(|&&f| f).count(),
            energy: records.energy,
        }
    }
}

/// The bytes of `summary.json` of a run of `s` by `sim`, which recorded
/// `records` in `wall_seconds`, its snapshots written to `files` (none from
/// Python): "completed", "failed" with the `error` that stopped it, or "in
/// progress" at a state before its end.
pub fn summary_json(
    s: &PlaneScenario,
    sim: &Simulation<2>,
    records: &Records<2>,
    files: &[(f64, String)],
    wall_seconds: f64,
    error: Option<String>,
) -> anyhow::Result<Vec<u8>> {
    let mut summary = PlaneSummary::new(s, sim, records, files);
    summary.wall_seconds = wall_seconds;
    summary.probes = s
        .output
        .probes
        .iter()
        .zip(sim.probe_indices())
        .map(|(&requested, &i)| {
            let [x, y] = sim.body().real.positions[i];
            ProbeSummary {
                requested,
                x,
                y,
                particle: i,
            }
        })
        .collect();
    if let Some((status, steps, t)) = crate::export::unfinished(sim, error.is_some()) {
        (summary.status, summary.steps, summary.t_end) = (status, steps, t);
        summary.error = error;
    }
    let mut json = serde_json::to_vec_pretty(&summary)?;
    json.push(b'\n');
    Ok(json)
}

/// The name of snapshot `k` of `count` in `snapshots/`, numbered from 0 with
/// as many digits as the last needs.
fn snapshot_file(k: usize, count: usize) -> String {
    let width = count.saturating_sub(1).to_string().len();
    format!("snapshot_{k:0width$}.vtu")
}

/// Writes the VTK files of `snapshots` into `snapshots/` of `out`, and
/// returns their times and paths relative to `out`.
fn write_vtk(
    out: &OutputDir,
    snapshots: &[Snapshot<2>],
    cells: &[[usize; 4]],
) -> anyhow::Result<Vec<(f64, String)>> {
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
    for (k, snapshot) in snapshots.iter().enumerate() {
        let name = snapshot_file(k, snapshots.len());
        vtk.write(&name, &crate::vtu::vtu(snapshot, cells))?;
        files.push((snapshot.time, format!("snapshots/{name}")));
    }
    Ok(files)
}

pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let (file, sim) = ScenarioFile::load_plane(&args.scenario)?;
    let out = OutputDir::prepare(&args.output.out, args.output.force)?;
    let note = start(&out, &file, &args, &RESULT_FILES)?;
    complete(file, sim, &out, note, (args.quiet, args.plot))
}

/// Runs the body `sim` of `file` to its end, with the checkpoints of
/// `note`, and writes its results into `out` (with the figures if `plot`,
/// no progress bar if `quiet`); the checkpoints are removed once the
/// results are whole.
pub fn complete(
    file: ScenarioFile<PlaneScenario>,
    sim: Simulation<2>,
    out: &OutputDir,
    note: Note,
    (quiet, plot): (bool, bool),
) -> anyhow::Result<()> {
    let mut checkpoints = Checkpointer::new(out, note);
    let outcome = run_with_progress(sim, quiet, &mut checkpoints, &file.path)?;
    let (sim, records) = (&outcome.sim, &outcome.records);
    let failure = failure(&outcome);
    let s = &file.scenario;
    // The lattice as the simulation built it, for the cells of the VTK files.
    let (_, lattice) = s.lattice()?;
    let files = write_vtk(out, &records.snapshots, &lattice.cells)?;
    let error = failure.map(ToString::to_string);
    let summary = summary_json(s, sim, records, &files, outcome.wall_seconds, error)?;
    out.write("probes.csv", &samples_csv(&records.probes)?)?;
    if !records.edge_keys.is_empty() {
        out.write("edges.csv", &edges_csv(records)?)?;
    }
    let all = records.snapshots.iter().flat_map(|s| &s.samples);
    out.write("snapshots.csv", &samples_csv(all)?)?;
    out.write("snapshots.pvd", &crate::vtu::pvd(&files))?;
    if failure.is_some() {
        let state = sim.state();
        out.write(
            "last_state.csv",
            &samples_csv(&sim.samples(0..state.len()))?,
        )?;
    }
    out.write("summary.json", &summary)?;
    checkpoints.remove()?;
    if plot {
        let name = s.name.as_deref().unwrap_or("run");
        crate::plane_figures::plot_body(out.path(), name, &Default::default())?;
    }
    match failure {
        None => Ok(()),
        Some(error) => Err(RunFailed(format!(
            "{}: {error}; the last finite state is in {}",
            file.path,
            out.path().join("last_state.csv").display()
        ))
        .into()),
    }
}
