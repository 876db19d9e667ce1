//! What a run records, apart from the solver: probe histories, snapshots, the
//! peak damage, the first failure and the energy account, taken by a
//! [`Recorder`] that the run loop calls after every step.

use crate::boundary::Region;
use crate::dimension::{Components, Dim, Dimension, Strain, Tensor};
use crate::energy::{EnergyAccount, EnergyMeter, Measure, Totals};
use crate::material::Material;
use crate::scheme::Failed;
use crate::state::State;
use serde::ser::{Serialize, SerializeMap, Serializer};

/// The names of the axes, in order.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// One recorded point: time, position and the fields there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// Time of the state (s).
    pub t: f64,
    /// Position of the real particle (m).
    pub position: [f64; D],
    /// Velocity (m/s).
    pub velocity: [f64; D],
    /// Stress (Pa).
    pub stress: Tensor<D>,
    /// Total strain.
    pub strain: Strain<D>,
    /// Accumulated viscoplastic strain.
    pub kappa: f64,
    /// Damage.
    pub damage: f64,
}

impl<const D: usize> Sample<D>
where
    Dim<D>: Dimension<D>,
{
    /// Particle `i` of `state`, at `position`.
    pub fn of(state: &State<D>, i: usize, position: [f64; D]) -> Self {
        Sample {
            t: state.time,
            position,
            velocity: std::array::from_fn(|a| state.velocity[a][i]),
            stress: Tensor::<D>::from_fn(|c| state.stress[c][i]),
            strain: Strain::<D>::from_fn(|c| state.strain[c][i]),
            kappa: state.kappa[i],
            damage: state.damage[i],
        }
    }
}

/// Relative errors against the exact solution (eq. 35, 36).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// Relative L2 error of the velocity; `None` where the exact velocity vanishes.
    pub l2_velocity: Option<f64>,
    /// Relative energy-norm error of the stress; `None` where the exact stress vanishes.
    pub energy: Option<f64>,
}

/// All real particles at one requested time.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// The time asked for (s).
    pub requested: f64,
    /// The step recorded: the first at or after `requested`.
    pub step: u64,
    /// Its actual time (s).
    pub time: f64,
    /// One sample per real particle.
    pub samples: Vec<Sample<D>>,
    /// Errors against the exact solution where it applies.
    pub errors: Option<Errors>,
}

/// Where and when something happened in the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event<const D: usize> {
    /// Time (s).
    pub t: f64,
    /// Position of the real particle (m).
    pub position: [f64; D],
    /// The value (the damage, for the peak damage).
    pub value: f64,
}

impl<const D: usize> Serialize for Event<D> {
    /// `{"t": ..., "x": ..., "value": ...}`, one key per axis.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(D + 2))?;
        map.serialize_entry("t", &self.t)?;
        for (axis, x) in AXES.iter().zip(&self.position) {
            map.serialize_entry(axis, x)?;
        }
        map.serialize_entry("value", &self.value)?;
        map.end()
    }
}

/// The loads of a body's `[[boundary]]` entries at one step.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeLoads<const D: usize> {
    /// Time (s).
    pub t: f64,
    /// For each entry, the force the body receives through it, ∫ σ·n ds
    /// with n the outward normal (N per metre of thickness in plane strain).
    pub force: Vec<[f64; D]>,
    /// For each entry, its displacement: the mean over its length of
    /// ∫ v dt from t = 0 (m), the time integral by the trapezoidal rule.
    pub displacement: Vec<[f64; D]>,
}

/// The loads of the entries `regions` at `state`, with the displacement
/// `before` (at t `t_before`, velocities `v_before`) carried forward.
fn edge_loads<const D: usize>(
    state: &State<D>,
    regions: &[Region<D>],
    before: Option<(&EdgeLoads<D>, &[[f64; D]])>,
) -> (EdgeLoads<D>, Vec<[f64; D]>)
where
    Dim<D>: Dimension<D>,
{
    let mut force = Vec::with_capacity(regions.len());
    let mut velocity = Vec::with_capacity(regions.len());
    for r in regions {
        let mut f = [0.0; D];
        let mut v = [0.0; D];
        let length: f64 = r.weights.iter().sum();
        for (&i, &w) in r.particles.iter().zip(&r.weights) {
            let traction = r.traction(state, i);
            for d in 0..D {
                f[d] += w * traction[d];
                v[d] += w * state.velocity[d][i] / length;
            }
        }
        force.push(f);
        velocity.push(v);
    }
    let displacement = match before {
        None => vec![[0.0; D]; regions.len()],
        Some((last, v_before)) => {
            let dt = state.time - last.t;
            (0..regions.len())
                .map(|k| {
                    std::array::from_fn(|d| {
                        last.displacement[k][d] + 0.5 * dt * (v_before[k][d] + velocity[k][d])
                    })
                })
                .collect()
        }
    };
    let loads = EdgeLoads {
        t: state.time,
        force,
        displacement,
    };
    (loads, velocity)
}

/// What a run recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Records<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// Probe histories: for each step from 0, one sample per probe.
    pub probes: Vec<Sample<D>>,
    /// The snapshots reached, in time order.
    pub snapshots: Vec<Snapshot<D>>,
    /// The largest damage reached at a real particle not failed before, with the
    /// first time and place it was reached; `None` where no damage occurred.
    pub peak_damage: Option<Event<D>>,
    /// The first particle to fail (value 1).
    pub first_failure: Option<Event<D>>,
    /// The energy account at the last state.
    pub energy: EnergyAccount,
    /// The loads of the `[[boundary]]` entries of a body at every step (none
    /// for a bar).
    pub edges: Vec<EdgeLoads<D>>,
    /// The keys of those entries (`boundary[k]`).
    pub edge_keys: Vec<String>,
}

impl<const D: usize> Default for Records<D>
where
    Dim<D>: Dimension<D>,
{
    fn default() -> Self {
        Self {
            probes: Vec::new(),
            snapshots: Vec::new(),
            peak_damage: None,
            first_failure: None,
            energy: EnergyAccount::default(),
            edges: Vec::new(),
            edge_keys: Vec::new(),
        }
    }
}

/// Takes the records of a run, state after state.
#[derive(Debug, Clone)]
pub struct Recorder<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    pub(crate) records: Records<D>,
    pub(crate) meter: EnergyMeter<D>,
    material: Material,
    /// The real particles of the probes.
    pub(crate) probes: Vec<usize>,
    /// The snapshots asked for: (time, first step at or after it), by step.
    pub(crate) pending: Vec<(f64, u64)>,
    pub(crate) next_snapshot: usize,
    /// Where the real particles are.
    positions: Vec<[f64; D]>,
    /// The regions whose loads are recorded, and their mean velocities at the
    /// last state recorded.
    pub(crate) edges: (Vec<Region<D>>, Vec<[f64; D]>),
}

impl<const D: usize> Recorder<D>
where
    Dim<D>: Dimension<D>,
{
    /// A recorder of the probes at real particles `probes` and the snapshots
    /// `pending` ((requested time, step)), with the energy account `meter`
    /// started from the initial state.
    pub fn new(
        material: Material,
        meter: EnergyMeter<D>,
        (probes, mut pending): (Vec<usize>, Vec<(f64, u64)>),
        positions: Vec<[f64; D]>,
    ) -> Self {
        pending.sort_by(|a, b| a.1.cmp(&b.1).then(a.0.total_cmp(&b.0)));
        Self {
            records: Records::default(),
            meter,
            material,
            probes,
            pending,
            next_snapshot: 0,
            positions,
            edges: (Vec::new(), Vec::new()),
        }
    }

    /// Records `state`: the probes, the peak damage, the snapshots due (with
    /// `errors` of the state where the exact solution applies), the energy
    /// account.
    pub fn record(&mut self, state: &State<D>, errors: impl Fn(&State<D>) -> Option<Errors>) {
        if matches!(self.material, Material::ViscoplasticDamage(_)) {
            self.note_damage(state);
        }
        let positions = &self.positions;
        self.records.probes.extend(
            self.probes
                .iter()
                .map(|&i| Sample::of(state, i, positions[i])),
        );
        while self
            .pending
            .get(self.next_snapshot)
            .is_some_and(|p| p.1 <= state.step)
        {
            let requested = self.pending[self.next_snapshot].0;
            self.records.snapshots.push(Snapshot {
                requested,
                step: state.step,
                time: state.time,
                samples: (0..state.len())
                    .map(|i| Sample::of(state, i, positions[i]))
                    .collect(),
                errors: errors(state),
            });
            self.next_snapshot += 1;
        }
        if self.meter.is_current() {
            self.records.energy = self.meter.account();
        }
        if !self.edges.0.is_empty() {
            let before = self.records.edges.last().map(|l| (l, &self.edges.1[..]));
            let (loads, velocity) = edge_loads(state, &self.edges.0, before);
            self.records.edges.push(loads);
            self.edges.1 = velocity;
        }
    }

    /// What the step hands each block of its new state to, for the energy
    /// account.
    /// The kinetic and stored energies are measured only if `stored`: a
    /// run needs them of the states it ends at ([`Recorder::refresh`]).
    pub fn observer(&self, stored: bool) -> Measure<'_> {
        self.meter.observer(&self.material).with_stored(stored)
    }

    /// Measures the kinetic and stored energies of `state`, the last state
    /// stepped to, if its step left them unmeasured: the records' account is
    /// then the state's.
    pub fn refresh(&mut self, state: &State<D>) {
        self.meter.refresh(&self.material, state);
        self.records.energy = self.meter.account();
    }

    /// Counts the kinetic energy the hourglass control took out in the step
    /// about to be added.
    pub fn damp(&mut self, taken: f64) {
        self.meter.damp(taken);
    }

    /// Adds the step to `state` (time step dt), in which the particles
    /// `failed` failed, with the totals of the new state if the step took them.
    pub fn step(
        &mut self,
        state: &State<D>,
        dt: f64,
        failed: &[Failed<D>],
        totals: Option<Totals>,
    ) {
        if let (None, Some(f)) = (self.records.first_failure, failed.first()) {
            self.records.first_failure = Some(Event {
                t: state.time,
                position: self.positions[f.index],
                value: 1.0,
            });
        }
        self.meter.step(&self.material, state, dt, failed, totals);
        if self.meter.is_current() {
            self.records.energy = self.meter.account();
        }
    }

    /// The records so far.
    pub fn records(&self) -> &Records<D> {
        &self.records
    }

    /// Records also the loads of `regions` at every step ([`EdgeLoads`]).
    pub fn with_edges(mut self, regions: Vec<Region<D>>) -> Self {
        self.records.edge_keys = regions.iter().map(|r| r.key.clone()).collect();
        self.edges = (regions, Vec::new());
        self
    }

    /// The records, to keep.
    pub fn into_records(self) -> Records<D> {
        self.records
    }

    /// Updates the peak damage with the largest damage of the last state
    /// measured and its particle (failed particles count as reaching D = 1
    /// when they fail).
    fn note_damage(&mut self, state: &State<D>) {
        let Some((i, d)) = self.meter.peak_damage() else {
            return;
        };
        if d > 0.0 && self.records.peak_damage.is_none_or(|p| d > p.value) {
            self.records.peak_damage = Some(Event {
                t: state.time,
                position: self.positions[i],
                value: d,
            });
        }
    }
}
