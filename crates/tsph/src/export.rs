//! Formats of the results, separate from where they go: each function turns
//! records into the bytes of one file.

use crate::bar::BarSample;
use serde::Serialize;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::energy::EnergyAccount;
use taylor_sph::{Event, Plan, Records, Sample, Scenario, Simulation, Snapshot};

/// The columns of every sample file.
pub const COLUMNS: [&str; 7] = ["t", "x", "sigma", "v", "eps", "kappa", "damage"];

/// CSV with the header `t,x,sigma,v,eps,kappa,damage`, one row per sample.
pub fn samples_csv<'a>(
    samples: impl IntoIterator<Item = &'a Sample<1>>,
) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(COLUMNS)?;
    for s in samples {
        w.serialize((s.t, s.x(), s.sigma(), s.v(), s.eps(), s.kappa, s.damage))?;
    }
    Ok(w.into_inner()?)
}

/// The snapshots, one row per real particle per snapshot.
pub fn snapshots_csv(snapshots: &[Snapshot<1>]) -> anyhow::Result<Vec<u8>> {
    samples_csv(snapshots.iter().flat_map(|s| &s.samples))
}

/// What `summary.json` says of a run.
#[derive(Debug, Serialize)]
pub struct Summary<'a> {
    pub name: Option<&'a str>,
    /// "completed", "failed", or "in progress" (a run from Python not yet
    /// at its end).
    pub status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    pub particles: usize,
    pub virtual_particles: usize,
    pub h_over_dx: f64,
    pub dx: f64,
    pub dt: f64,
    pub courant: f64,
    pub wave_speed: f64,
    /// Steps taken (the planned number for a completed run).
    pub steps: u64,
    /// Time of the last state reached (s).
    pub t_end: f64,
    pub wall_seconds: f64,
    pub probes: Vec<ProbeSummary>,
    pub snapshots: Vec<SnapshotSummary>,
    /// The largest damage reached, with where and when first reached.
    pub peak_damage: Option<Event<1>>,
    /// The first particle to fail: time and place.
    pub first_failure: Option<Event<1>>,
    /// Kinetic, stored elastic, dissipated energy and work through the ends (J/m^2).
    pub energy: EnergyAccount,
    /// How errors treat points on a jump.
    pub jump_convention: &'static str,
}

#[derive(Debug, Serialize)]
pub struct ProbeSummary {
    pub requested: f64,
    pub x: f64,
    pub particle: usize,
}

#[derive(Debug, Serialize)]
pub struct SnapshotSummary {
    pub requested: f64,
    pub t: f64,
    pub step: u64,
    /// Relative L2 error of the velocity against the exact solution (eq. 35).
    pub l2_velocity_error: Option<f64>,
    /// Relative energy-norm error of the stress (eq. 36).
    pub energy_error: Option<f64>,
}

impl<'a> Summary<'a> {
    pub fn new(scenario: &'a Scenario, plan: &Plan, records: &Records<1>) -> Self {
        let snapshots = &records.snapshots;
        Summary {
            name: scenario.name.as_deref(),
            status: "completed",
            error: None,
            particles: scenario.bar.particles,
            virtual_particles: scenario.bar.particles - 1,
            h_over_dx: scenario.kernel.h_over_dx,
            dx: plan.dx,
            dt: plan.dt,
            courant: plan.courant,
            wave_speed: plan.wave_speed,
            steps: plan.steps,
            t_end: plan.t_end,
            wall_seconds: 0.0,
            probes: Vec::new(),
            snapshots: snapshots
                .iter()
                .map(|s| SnapshotSummary {
                    requested: s.requested,
                    t: s.time,
                    step: s.step,
                    l2_velocity_error: s.errors.and_then(|e| e.l2_velocity),
                    energy_error: s.errors.and_then(|e| e.energy),
                })
                .collect(),
            peak_damage: records.peak_damage,
            first_failure: records.first_failure,
            energy: records.energy,
            jump_convention:
                "a particle exactly on a jump of the exact solution takes the mean of both sides",
        }
    }

    /// The summary of a run of `scenario` by `sim`, which recorded `records`
    /// in `wall_seconds`: "completed", "failed" with the `error` that stopped
    /// it, or "in progress" at a state before its end.
    pub fn of_run(
        scenario: &'a Scenario,
        sim: &Simulation<1>,
        records: &Records<1>,
        wall_seconds: f64,
        error: Option<String>,
    ) -> Self {
        let mut summary = Summary::new(scenario, sim.plan(), records);
        summary.wall_seconds = wall_seconds;
        summary.probes = scenario
            .output
            .probes
            .iter()
            .zip(sim.probe_indices())
            .map(|(&requested, &i)| ProbeSummary {
                requested,
                x: sim.body().real.positions[i][0],
                particle: i,
            })
            .collect();
        if let Some((status, steps, t)) = unfinished(sim, error.is_some()) {
            (summary.status, summary.steps, summary.t_end) = (status, steps, t);
            summary.error = error;
        }
        summary
    }

    pub fn to_json(&self) -> anyhow::Result<Vec<u8>> {
        let mut bytes = serde_json::to_vec_pretty(self)?;
        bytes.push(b'\n');
        Ok(bytes)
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
