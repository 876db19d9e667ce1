//! Formats of the results, separate from where they go: each function turns
//! records of a body of any dimension into the bytes of one file.
//!
//! A sample file (`probes.csv`, `snapshots.csv`, `last_state.csv`) has the
//! columns of [`columns`]: `t,x,sigma,v,eps,kappa,damage` on a bar (the
//! paper's names, the stress before the velocity as its figures have them),
//! `t,x,y,vx,vy,sxx,syy,sxy,szz,exx,eyy,exy,kappa,damage` on a body in plane
//! strain.

use serde::ser::{Serialize, SerializeMap, Serializer};
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::energy::EnergyAccount;
use taylor_sph::geometry::AXES;
use taylor_sph::{Records, Sample, Scenario, Simulation};

/// What a column of a sample file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// The time (s).
    T,
    /// The position along an axis (m).
    X(usize),
    /// A velocity component (m/s).
    V(usize),
    /// A stress component, in the order of [`Dimension::STRESS`] (Pa).
    S(usize),
    /// A strain component, in the order of [`Dimension::STRAIN`].
    E(usize),
    /// The accumulated viscoplastic strain κ.
    Kappa,
    /// The damage.
    Damage,
}

impl Column {
    /// The value of the column in `s`.
    pub fn of<const D: usize>(self, s: &Sample<D>) -> f64
    where
        Dim<D>: Dimension<D>,
    {
        match self {
            Column::T => s.t,
            Column::X(a) => s.position[a],
            Column::V(a) => s.velocity[a],
            Column::S(c) => s.stress.as_ref()[c],
            Column::E(c) => s.strain.as_ref()[c],
            Column::Kappa => s.kappa,
            Column::Damage => s.damage,
        }
    }
}

/// The columns of the sample files of a body of D dimensions, with their
/// names.
pub fn columns<const D: usize>() -> Vec<(String, Column)>
where
    Dim<D>: Dimension<D>,
{
    let named = |name: &str, c: Column| (name.to_string(), c);
    let mut out = vec![named("t", Column::T)];
    out.extend((0..D).map(|a| named(AXES[a], Column::X(a))));
    let velocity = (0..D).map(|a| {
        let name = if D == 1 {
            "v".into()
        } else {
            format!("v{}", AXES[a])
        };
        (name, Column::V(a))
    });
    let stress = Dim::<D>::STRESS
        .iter()
        .enumerate()
        .map(|(c, n)| named(n, Column::S(c)));
    if D == 1 {
        out.extend(stress);
        out.extend(velocity);
    } else {
        out.extend(velocity);
        out.extend(stress);
    }
    out.extend(
        Dim::<D>::STRAIN
            .iter()
            .enumerate()
            .map(|(c, n)| named(n, Column::E(c))),
    );
    out.extend([
        named("kappa", Column::Kappa),
        named("damage", Column::Damage),
    ]);
    out
}

/// CSV with the header of [`columns`], one row per sample.
pub fn samples_csv<'a, const D: usize>(
    samples: impl IntoIterator<Item = &'a Sample<D>>,
) -> anyhow::Result<Vec<u8>>
where
    Dim<D>: Dimension<D>,
{
    let columns = columns::<D>();
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(columns.iter().map(|(name, _)| name))?;
    for s in samples {
        w.serialize(columns.iter().map(|(_, c)| c.of(s)).collect::<Vec<f64>>())?;
    }
    Ok(w.into_inner()?)
}

/// CSV of the loads of the `[[boundary]]` entries, one row per step: t, then
/// for each entry `boundary[k].fx`, `.fy`, ... (N per unit of the dimensions
/// left out) and `.ux`, `.uy`, ... (m).
pub fn edges_csv<const D: usize>(records: &Records<D>) -> anyhow::Result<Vec<u8>>
where
    Dim<D>: Dimension<D>,
{
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["t".to_string()];
    for key in &records.edge_keys {
        for quantity in ["f", "u"] {
            header.extend(AXES[..D].iter().map(|a| format!("{key}.{quantity}{a}")));
        }
    }
    w.write_record(&header)?;
    for loads in &records.edges {
        let mut row = vec![loads.t];
        for (f, u) in loads.force.iter().zip(&loads.displacement) {
            row.extend(f);
            row.extend(u);
        }
        w.serialize(row)?;
    }
    Ok(w.into_inner()?)
}

/// What `summary.json` says of a run of a body of D dimensions. A bar's
/// (D = 1) keeps the keys of the bar's format: its particles as a number,
/// `dx`, every snapshot's errors (null without an exact solution), the
/// convention at jumps; a body's has the particles along each axis, the real
/// ones, the spacings, the snapshots' VTK files and errors where they apply,
/// and the failed particles.
#[derive(Debug)]
pub struct Summary<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    scenario: &'a Scenario<D>,
    sim: &'a Simulation<D>,
    records: &'a Records<D>,
    /// The VTK file of each snapshot, where one was written.
    files: &'a [(f64, String)],
    /// The wall time of the run (s), building not included.
    pub wall_seconds: f64,
    /// Why the run failed, if it did.
    pub error: Option<String>,
}

impl<'a, const D: usize> Summary<'a, D>
where
    Dim<D>: Dimension<D>,
{
    /// The summary of a run of `scenario` by `sim`, which recorded `records`
    /// and wrote its snapshots to `files` (none from Python).
    pub fn new(
        scenario: &'a Scenario<D>,
        sim: &'a Simulation<D>,
        records: &'a Records<D>,
        files: &'a [(f64, String)],
    ) -> Self {
        Self {
            scenario,
            sim,
            records,
            files,
            wall_seconds: 0.0,
            error: None,
        }
    }

    /// The bytes of `summary.json`: "completed", "failed" with the error that
    /// stopped it, or "in progress" at a state before its end.
    pub fn to_json(&self) -> anyhow::Result<Vec<u8>> {
        let mut bytes = serde_json::to_vec_pretty(self)?;
        bytes.push(b'\n');
        Ok(bytes)
    }
}

/// A point (m): a number on a bar, an array on a body.
struct Point<'a, const D: usize>(&'a [f64; D]);

impl<const D: usize> Serialize for Point<'_, D> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self.0[..] {
            [x] => serializer.serialize_f64(x),
            _ => self.0[..].serialize(serializer),
        }
    }
}

/// One probe: the point asked for, the particle's position and index.
struct ProbeSummary<'a, const D: usize> {
    requested: &'a [f64; D],
    at: &'a [f64; D],
    particle: usize,
}

impl<const D: usize> Serialize for ProbeSummary<'_, D> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("requested", &Point(self.requested))?;
        for (axis, x) in AXES.iter().zip(self.at) {
            map.serialize_entry(axis, x)?;
        }
        map.serialize_entry("particle", &self.particle)?;
        map.end()
    }
}

impl<const D: usize> Serialize for Summary<'_, D>
where
    Dim<D>: Dimension<D>,
{
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let bar = D == 1;
        let (s, sim, plan) = (self.scenario, self.sim, self.sim.plan());
        let (status, steps, t_end) =
            unfinished(sim, self.error.is_some()).unwrap_or(("completed", plan.steps, plan.t_end));
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("name", &s.name)?;
        map.serialize_entry("status", status)?;
        if status != "completed" {
            if let Some(error) = &self.error {
                map.serialize_entry("error", error)?;
            }
        }
        map.serialize_entry("particles", &Counts(&s.body.particles))?;
        if !bar {
            map.serialize_entry("real_particles", &sim.body().real.len())?;
        }
        map.serialize_entry("virtual_particles", &sim.body().virtual_.len())?;
        map.serialize_entry("h_over_dx", &s.kernel.h_over_dx)?;
        if bar {
            map.serialize_entry("dx", &plan.dx)?;
        } else {
            map.serialize_entry("spacing", &s.body.spacing()[..])?;
        }
        map.serialize_entry("dt", &plan.dt)?;
        map.serialize_entry("courant", &plan.courant)?;
        let speed = if bar { "wave_speed" } else { "p_wave_speed" };
        map.serialize_entry(speed, &plan.wave_speed)?;
        map.serialize_entry("steps", &steps)?;
        map.serialize_entry("t_end", &t_end)?;
        map.serialize_entry("wall_seconds", &self.wall_seconds)?;
        let positions = &sim.body().real.positions;
        let probes: Vec<ProbeSummary<D>> = s
            .output
            .probes
            .iter()
            .zip(sim.probe_indices())
            .map(|(requested, &i)| ProbeSummary {
                requested,
                at: &positions[i],
                particle: i,
            })
            .collect();
        map.serialize_entry("probes", &probes)?;
        let snapshots: Vec<SnapshotSummary> = self
            .records
            .snapshots
            .iter()
            .enumerate()
            .map(|(k, snapshot)| SnapshotSummary {
                requested: snapshot.requested,
                t: snapshot.time,
                step: snapshot.step,
                file: (!bar)
                    .then(|| self.files.get(k).map(|(_, f)| f.as_str()))
                    .flatten(),
                errors: snapshot
                    .errors
                    .map_or((None, None), |e| (e.l2_velocity, e.energy)),
                nulls: bar,
            })
            .collect();
        map.serialize_entry("snapshots", &snapshots)?;
        map.serialize_entry("peak_damage", &self.records.peak_damage)?;
        map.serialize_entry("first_failure", &self.records.first_failure)?;
        if !bar {
            let failed = sim.state().failed().iter().filter(|&&f| f).count();
            map.serialize_entry("failed_particles", &failed)?;
        }
        map.serialize_entry("energy", &Account(&self.records.energy))?;
        if bar {
            map.serialize_entry(
                "jump_convention",
                "a particle exactly on a jump of the exact solution takes the mean of both sides",
            )?;
        }
        map.end()
    }
}

/// The energy account as `summary.json` writes it: the hourglass control's
/// term only where the control took energy.
struct Account<'a>(&'a EnergyAccount);

impl Serialize for Account<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let a = self.0;
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("kinetic", &a.kinetic)?;
        map.serialize_entry("elastic", &a.elastic)?;
        map.serialize_entry("dissipated", &a.dissipated)?;
        if a.hourglass != 0.0 {
            map.serialize_entry("hourglass", &a.hourglass)?;
        }
        map.serialize_entry("boundary_work", &a.boundary_work)?;
        map.serialize_entry("initial", &a.initial)?;
        map.serialize_entry("relative_imbalance", &a.relative_imbalance)?;
        map.end()
    }
}

/// The particles along each axis: a number on a bar.
struct Counts<'a, const D: usize>(&'a [usize; D]);

impl<const D: usize> Serialize for Counts<'_, D> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self.0[..] {
            [n] => serializer.serialize_u64(n as u64),
            _ => self.0[..].serialize(serializer),
        }
    }
}

/// One snapshot of `summary.json`.
struct SnapshotSummary<'a> {
    requested: f64,
    t: f64,
    step: u64,
    /// Its VTK file, where one is listed.
    file: Option<&'a str>,
    /// The relative L2 error of the velocity against the exact solution
    /// (eq. 35) and the relative energy-norm error of the stress (eq. 36).
    errors: (Option<f64>, Option<f64>),
    /// Whether errors without an exact solution are written as null (a
    /// bar's) rather than left out.
    nulls: bool,
}

impl Serialize for SnapshotSummary<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("requested", &self.requested)?;
        map.serialize_entry("t", &self.t)?;
        map.serialize_entry("step", &self.step)?;
        if let Some(file) = self.file {
            map.serialize_entry("file", file)?;
        }
        for (key, value) in [
            ("l2_velocity_error", self.errors.0),
            ("energy_error", self.errors.1),
        ] {
            if value.is_some() || self.nulls {
                map.serialize_entry(key, &value)?;
            }
        }
        map.end()
    }
}

/// A table of text cells as CSV, its header first.
pub fn table_csv<R: AsRef<[String]>>(header: &[String], rows: &[R]) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for row in rows {
        w.write_record(row.as_ref())?;
    }
    Ok(w.into_inner()?)
}

/// A number of a table: `{:?}` (every digit of an f64), empty where missing.
pub fn cell(value: Option<f64>) -> String {
    value.map(|x| format!("{x:?}")).unwrap_or_default()
}

/// How far a run of `sim` has got, if not to its end: "failed" (if
/// `failed`) or "in progress", with its steps and its time; `None` for a
/// completed run.
pub fn unfinished<const D: usize>(
    sim: &Simulation<D>,
    failed: bool,
) -> Option<(&'static str, u64, f64)>
where
    Dim<D>: Dimension<D>,
{
    let state = sim.state();
    let status = if failed {
        "failed"
    } else if state.step < sim.plan().steps {
        "in progress"
    } else {
        return None;
    };
    Some((status, state.step, state.time))
}
