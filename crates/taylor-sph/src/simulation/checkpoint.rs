//! Checkpoints: the whole state of a run as bytes, and back.
//!
//! A checkpoint holds the physics of the run and what its records read: the
//! fields and internal variables at the real particles, the step count and
//! the time, and the recorder's records, energy account and place among the
//! snapshots. The rest (particles, operators, scheme, material) is rebuilt
//! from the scenario, which the checkpoint names by its fingerprint, and what
//! the scheme keeps from step to step (the material rates) is found again
//! from the fields: nothing in it depends on how a step is blocked. A simulation
//! restored from a checkpoint goes on as the run that wrote it would have,
//! to the bit, on any number of threads (the blocks of a step do not depend
//! on the threads).
//!
//! The bytes are a header and a body, both [postcard](https://docs.rs/postcard):
//! the header names the format, its version and the dimension, and gives the
//! body's length and CRC-32; the body is a [`Saved`]. They are read in that
//! order, so that a file that is not a checkpoint, is of another format
//! version, is truncated or is corrupt is refused, saying which, before any
//! of it is believed; a body that reads is then checked against the
//! simulation it is to restore (dimension, scenario, particles, lengths).

use super::Simulation;
use crate::dimension::{Components, Dim, Dimension, Strain, Tensor};
use crate::energy::{EnergyAccount, Totals};
use crate::records::{EdgeLoads, Errors, Event, Recorder, Records, Sample, Snapshot};
use crate::state::State;
use serde::{Deserialize, Serialize};

/// The name of the format, first in every checkpoint.
pub const FORMAT: &str = "taylor-sph checkpoint";

/// The version of the format that this code writes and reads: 4, the physics
/// of the run (no rates of the scheme's, nothing that depends on the step's
/// blocks) with the scenario's fingerprint in the one form of a body of every
/// dimension, and the energy the hourglass control took in the account.
/// Versions 1 to 3 (1 and 2 kept the material rates, and the bar's and the
/// plane body's separate scenario types; 3 an account without the hourglass
/// term) are refused by number.
pub const VERSION: u32 = 4;

/// Why a checkpoint cannot be read or restored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckpointError {
    /// The bytes do not begin as a checkpoint does.
    #[error("not a taylor-sph checkpoint")]
    NotACheckpoint,
    /// Written in another version of the format.
    #[error("checkpoint format version {found}; this taylor-sph reads version {VERSION} only")]
    Version {
        /// The version found.
        found: u32,
    },
    /// Shorter than its header says, or cut within the header.
    #[error("truncated: {found} bytes{}", .expected.map_or(" and a header cut short".to_string(), |e| format!(" of the {e} its header announces")))]
    Truncated {
        /// The bytes there are.
        found: u64,
        /// The bytes the header announces, if it is whole.
        expected: Option<u64>,
    },
    /// The bytes do not hold what they say (a wrong checksum, a body that
    /// does not read).
    #[error("corrupt: {0}")]
    Corrupt(String),
    /// A good checkpoint, of another run than the simulation's.
    #[error("{0}")]
    Mismatch(String),
}

/// The header of a checkpoint.
#[derive(Serialize, Deserialize)]
struct Header<'a> {
    format: &'a str,
    version: u32,
    dimension: u32,
    length: u64,
    checksum: u32,
}

/// A checkpoint, read and checked: the whole state of a run at one step,
/// with a note of the caller's (the command line keeps its own options
/// there).
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    dimension: u32,
    saved: Saved,
}

/// The body of a checkpoint: every array whole, components one after another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Saved {
    fingerprint: String,
    note: String,
    particles: u64,
    step: u64,
    time: f64,
    velocity: Vec<Vec<f64>>,
    stress: Vec<Vec<f64>>,
    strain: Vec<Vec<f64>>,
    kappa: Vec<f64>,
    damage: Vec<f64>,
    failed: Vec<bool>,
    recorder: Option<SavedRecorder>,
}

/// What a [`Recorder`] has taken and will read: samples flat (t, position,
/// velocity, stress, strain, κ, D), events flat (t, position, value), edge
/// loads flat (t, then each entry's force, then each entry's displacement).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct SavedRecorder {
    probes: Vec<f64>,
    snapshots: Vec<SavedSnapshot>,
    peak_damage: Option<Vec<f64>>,
    first_failure: Option<Vec<f64>>,
    edges: Vec<Vec<f64>>,
    edge_velocity: Vec<f64>,
    next_snapshot: u64,
    account: EnergyAccount,
    power: f64,
    last: (f64, f64, f64, Option<(u64, f64)>),
}

/// A [`Snapshot`], its samples flat.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct SavedSnapshot {
    requested: f64,
    step: u64,
    time: f64,
    samples: Vec<f64>,
    errors: Option<(Option<f64>, Option<f64>)>,
}

impl Checkpoint {
    /// The step it was taken at.
    pub fn step(&self) -> u64 {
        self.saved.step
    }

    /// The time of its state (s).
    pub fn time(&self) -> f64 {
        self.saved.time
    }

    /// The note it was written with.
    pub fn note(&self) -> &str {
        &self.saved.note
    }

    /// The dimension of its run.
    pub fn dimension(&self) -> usize {
        self.dimension as usize
    }

    /// The bytes of the checkpoint: header, then body.
    pub fn to_bytes(&self) -> Result<Vec<u8>, CheckpointError> {
        let encode = |e: postcard::Error| CheckpointError::Corrupt(e.to_string());
        let body = postcard::to_allocvec(&self.saved).map_err(encode)?;
        let header = Header {
            format: FORMAT,
            version: VERSION,
            dimension: self.dimension,
            length: body.len() as u64,
            checksum: crc32fast::hash(&body),
        };
        let mut bytes = postcard::to_allocvec(&header).map_err(encode)?;
        bytes.extend_from_slice(&body);
        Ok(bytes)
    }

    /// Reads a checkpoint from `bytes`: refused if they are not a
    /// checkpoint, of another format version, truncated, or corrupt.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, CheckpointError> {
        let magic =
            postcard::to_allocvec(FORMAT).map_err(|e| CheckpointError::Corrupt(e.to_string()))?;
        if !bytes.starts_with(&magic) {
            return Err(if magic.starts_with(bytes) && !bytes.is_empty() {
                CheckpointError::Truncated {
                    found: bytes.len() as u64,
                    expected: None,
                }
            } else {
                CheckpointError::NotACheckpoint
            });
        }
        let (header, body) = postcard::take_from_bytes::<Header>(bytes).map_err(|e| match e {
            postcard::Error::DeserializeUnexpectedEnd => CheckpointError::Truncated {
                found: bytes.len() as u64,
                expected: None,
            },
            e => CheckpointError::Corrupt(format!("the header does not read: {e}")),
        })?;
        if header.version != VERSION {
            return Err(CheckpointError::Version {
                found: header.version,
            });
        }
        let found = body.len() as u64;
        if found < header.length {
            return Err(CheckpointError::Truncated {
                found: bytes.len() as u64,
                expected: Some(bytes.len() as u64 - found + header.length),
            });
        }
        if found > header.length {
            return Err(CheckpointError::Corrupt(format!(
                "{} bytes after the end of the checkpoint",
                found - header.length
            )));
        }
        if crc32fast::hash(body) != header.checksum {
            return Err(CheckpointError::Corrupt(
                "the checksum does not match the contents".to_string(),
            ));
        }
        let saved = match postcard::take_from_bytes::<Saved>(body) {
            Ok((saved, [])) => saved,
            Ok((_, rest)) => {
                return Err(CheckpointError::Corrupt(format!(
                    "{} bytes left over after the contents",
                    rest.len()
                )))
            }
            Err(e) => {
                return Err(CheckpointError::Corrupt(format!(
                    "the contents do not read: {e}"
                )))
            }
        };
        Ok(Self {
            dimension: header.dimension,
            saved,
        })
    }
}

/// The values of a sample, flat: t, position, velocity, stress, strain, κ, D.
fn sample_width<const D: usize>() -> usize
where
    Dim<D>: Dimension<D>,
{
    3 + 2 * D + <Tensor<D> as Components<f64>>::LEN + <Strain<D> as Components<f64>>::LEN
}

fn push_sample<const D: usize>(out: &mut Vec<f64>, s: &Sample<D>)
where
    Dim<D>: Dimension<D>,
{
    out.push(s.t);
    out.extend_from_slice(&s.position);
    out.extend_from_slice(&s.velocity);
    out.extend_from_slice(s.stress.as_ref());
    out.extend_from_slice(s.strain.as_ref());
    out.extend([s.kappa, s.damage]);
}

/// The samples of `values`, [`sample_width`] values each (a whole number of them).
fn samples_of<const D: usize>(values: &[f64]) -> Vec<Sample<D>>
where
    Dim<D>: Dimension<D>,
{
    let stresses = <Tensor<D> as Components<f64>>::LEN;
    values
        .chunks_exact(sample_width::<D>())
        .map(|v| {
            let at = |k: usize| -> [f64; D] { std::array::from_fn(|a| v[k + a]) };
            let (stress, strain) = (1 + 2 * D, 1 + 2 * D + stresses);
            Sample {
                t: v[0],
                position: at(1),
                velocity: at(1 + D),
                stress: Tensor::<D>::from_fn(|c| v[stress + c]),
                strain: Strain::<D>::from_fn(|c| v[strain + c]),
                kappa: v[v.len() - 2],
                damage: v[v.len() - 1],
            }
        })
        .collect()
}

fn flat_event<const D: usize>(e: &Event<D>) -> Vec<f64> {
    let mut v = vec![e.t];
    v.extend_from_slice(&e.position);
    v.push(e.value);
    v
}

/// The event of `v` (D + 2 values).
fn event_of<const D: usize>(v: &[f64]) -> Event<D> {
    Event {
        t: v[0],
        position: std::array::from_fn(|a| v[1 + a]),
        value: v[1 + D],
    }
}

/// A refusal of the checkpoint: `what` does not fit this simulation.
fn mismatch(what: impl std::fmt::Display) -> CheckpointError {
    CheckpointError::Mismatch(format!(
        "the checkpoint does not fit this simulation: {what}"
    ))
}

/// Whether `arrays` are `count` arrays of `n` values.
fn shaped<T>(arrays: &[Vec<T>], count: usize, n: usize) -> bool {
    arrays.len() == count && arrays.iter().all(|a| a.len() == n)
}

impl<const D: usize> Simulation<D>
where
    Dim<D>: Dimension<D>,
{
    /// A checkpoint of the run as it stands, with the caller's `note`: the
    /// state and the records so far.
    pub fn checkpoint(&self, note: &str) -> Checkpoint {
        let s = &self.state;
        let saved = Saved {
            fingerprint: self.fingerprint.to_string(),
            note: note.to_string(),
            particles: s.len() as u64,
            step: s.step,
            time: s.time,
            velocity: s.velocity.to_vec(),
            stress: s.stress.clone(),
            strain: s.strain.clone(),
            kappa: s.kappa.clone(),
            damage: s.damage.clone(),
            failed: s.failed.clone(),
            recorder: self.recorder.as_deref().map(saved_recorder),
        };
        Checkpoint {
            dimension: D as u32,
            saved,
        }
    }

    /// Restores the run of `checkpoint`: the next run goes on from its step as
    /// the run that wrote it would have. Refused, and the simulation left as it
    /// was, if the checkpoint is of another dimension, scenario or body.
    pub fn restore(&mut self, checkpoint: &Checkpoint) -> Result<(), CheckpointError> {
        if checkpoint.dimension() != D {
            return Err(CheckpointError::Mismatch(format!(
                "a checkpoint of a run in {} dimensions cannot restore one in {D}",
                checkpoint.dimension
            )));
        }
        let c = &checkpoint.saved;
        if *c.fingerprint != *self.fingerprint {
            return Err(CheckpointError::Mismatch(
                "the checkpoint is of a run of another scenario".to_string(),
            ));
        }
        let state = self.restored_state(c)?;
        let recorder = match &c.recorder {
            None => None,
            Some(saved) => Some(Box::new(self.restored_recorder(&state, saved)?)),
        };
        self.state = state;
        self.recorder = recorder;
        Ok(())
    }

    /// The state of `c`, checked against this body.
    fn restored_state(&self, c: &Saved) -> Result<State<D>, CheckpointError> {
        let n = self.state.len();
        if c.particles != n as u64 {
            return Err(mismatch(format!(
                "{} particles, the body has {n}",
                c.particles
            )));
        }
        if c.step > self.plan.steps || !c.time.is_finite() {
            return Err(mismatch(format!(
                "step {} at t = {:e}, past the run's {} steps",
                c.step, c.time, self.plan.steps
            )));
        }
        let (stresses, strains) = (Dim::<D>::STRESS.len(), Dim::<D>::STRAIN.len());
        let fields = shaped(&c.velocity, D, n)
            && shaped(&c.stress, stresses, n)
            && shaped(&c.strain, strains, n)
            && [c.kappa.len(), c.damage.len(), c.failed.len()] == [n; 3];
        if !fields {
            return Err(mismatch("fields of other sizes than the body's"));
        }
        let mut velocity = c.velocity.iter().cloned();
        Ok(State {
            step: c.step,
            time: c.time,
            velocity: std::array::from_fn(|_| velocity.next().unwrap_or_default()),
            stress: c.stress.clone(),
            strain: c.strain.clone(),
            kappa: c.kappa.clone(),
            damage: c.damage.clone(),
            failed: c.failed.clone(),
            revision: crate::state::new_revision(),
        })
    }

    /// The recorder of `saved`, over a new one of this simulation at `state`.
    fn restored_recorder(
        &self,
        state: &State<D>,
        saved: &SavedRecorder,
    ) -> Result<Recorder<D>, CheckpointError> {
        let n = state.len();
        let width = sample_width::<D>();
        let mut recorder = self.new_recorder_at(state);
        let probes = recorder.probes.len() * width;
        let entries = recorder.edges.0.len();
        let edge_row = 1 + 2 * entries * D;
        let event = |e: &Option<Vec<f64>>| e.as_ref().is_none_or(|v| v.len() == D + 2);
        // (A multiple of 0 is 0: no probes, no probe records.)
        let fits = saved.probes.len().is_multiple_of(probes)
            && saved.snapshots.len() as u64 == saved.next_snapshot
            && saved.snapshots.len() <= recorder.pending.len()
            && saved.snapshots.iter().all(|s| s.samples.len() == n * width)
            && event(&saved.peak_damage)
            && event(&saved.first_failure)
            && (entries > 0 || saved.edges.is_empty())
            && saved.edges.iter().all(|row| row.len() == edge_row)
            && (saved.edge_velocity.is_empty() || saved.edge_velocity.len() == entries * D)
            && saved.last.3.is_none_or(|(i, _)| i < n as u64);
        if !fits {
            return Err(mismatch("records of other sizes than this run's"));
        }
        let records = &mut recorder.records;
        records.probes = samples_of(&saved.probes);
        records.snapshots = saved
            .snapshots
            .iter()
            .map(|s| Snapshot {
                requested: s.requested,
                step: s.step,
                time: s.time,
                samples: samples_of(&s.samples),
                errors: s.errors.map(|(l2_velocity, energy)| Errors {
                    l2_velocity,
                    energy,
                }),
            })
            .collect();
        records.peak_damage = saved.peak_damage.as_deref().map(event_of);
        records.first_failure = saved.first_failure.as_deref().map(event_of);
        // The records' account is the meter's, as every step and record leave it.
        records.energy = saved.account;
        records.edges = saved
            .edges
            .iter()
            .map(|row| {
                let vector = |k: usize| -> [f64; D] { std::array::from_fn(|a| row[1 + k * D + a]) };
                EdgeLoads {
                    t: row[0],
                    force: (0..entries).map(vector).collect(),
                    displacement: (entries..2 * entries).map(vector).collect(),
                }
            })
            .collect();
        recorder.edges.1 = saved
            .edge_velocity
            .chunks_exact(D)
            .map(|v| std::array::from_fn(|a| v[a]))
            .collect();
        recorder.next_snapshot = saved.next_snapshot as usize;
        let meter = &mut recorder.meter;
        meter.account = saved.account;
        meter.power = saved.power;
        let (kinetic, elastic, dissipation, peak) = saved.last;
        meter.last = Totals {
            kinetic,
            elastic,
            dissipation,
            peak_damage: peak.map(|(i, d)| (i as usize, d)),
            stored: true,
        };
        Ok(recorder)
    }
}

/// What `recorder` has taken and will read.
fn saved_recorder<const D: usize>(recorder: &Recorder<D>) -> SavedRecorder
where
    Dim<D>: Dimension<D>,
{
    let flat = |samples: &[Sample<D>]| {
        let mut v = Vec::with_capacity(samples.len() * sample_width::<D>());
        for s in samples {
            push_sample(&mut v, s);
        }
        v
    };
    let records: &Records<D> = &recorder.records;
    let meter = &recorder.meter;
    let last = meter.last;
    SavedRecorder {
        probes: flat(&records.probes),
        snapshots: records
            .snapshots
            .iter()
            .map(|s| SavedSnapshot {
                requested: s.requested,
                step: s.step,
                time: s.time,
                samples: flat(&s.samples),
                errors: s.errors.map(|e| (e.l2_velocity, e.energy)),
            })
            .collect(),
        peak_damage: records.peak_damage.as_ref().map(flat_event),
        first_failure: records.first_failure.as_ref().map(flat_event),
        edges: records
            .edges
            .iter()
            .map(|loads| {
                let mut row = vec![loads.t];
                row.extend(loads.force.iter().flatten());
                row.extend(loads.displacement.iter().flatten());
                row
            })
            .collect(),
        edge_velocity: recorder.edges.1.iter().flatten().copied().collect(),
        next_snapshot: recorder.next_snapshot as u64,
        account: meter.account,
        power: meter.power,
        last: (
            last.kinetic,
            last.elastic,
            last.dissipation,
            last.peak_damage.map(|(i, d)| (i as u64, d)),
        ),
    }
}

#[cfg(test)]
mod tests {
    //! The reader under bodies that pass the checksum: random bytes, and a good
    //! body with bytes changed or cut, the checksum made to match. Nothing panics and
    //! nothing allocates beyond what the bytes hold (serde's preallocation is
    //! bounded; a length past the end fails to read).
    use super::*;
    use crate::problems::damage_bar;
    use proptest::prelude::*;
    use std::ops::ControlFlow;

    /// The bytes of a checkpoint with `body`, its header made to match.
    fn sealed(body: &[u8]) -> Vec<u8> {
        sealed_as(VERSION, body)
    }

    /// `body` behind the header of format version `version`.
    fn sealed_as(version: u32, body: &[u8]) -> Vec<u8> {
        let header = Header {
            format: FORMAT,
            version,
            dimension: 1,
            length: body.len() as u64,
            checksum: crc32fast::hash(body),
        };
        let mut bytes = postcard::to_allocvec(&header).unwrap();
        bytes.extend_from_slice(body);
        bytes
    }

    fn simulation() -> Simulation<1> {
        Simulation::try_from(&damage_bar()).unwrap()
    }

    /// A good body, of the damage bar stopped after 40 steps.
    fn good_body() -> Vec<u8> {
        let mut sim = simulation();
        let _ = sim.run_until(|step, _| {
            if step >= 40 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        postcard::to_allocvec(&sim.checkpoint("").saved).unwrap()
    }

    thread_local! {
        static GOOD: (Simulation<1>, Vec<u8>) = (simulation(), good_body());
    }

    /// The cases of each property: `TSPH_FUZZ_CASES`, or 300 (a longer run by
    /// hand, docs/reliability.md).
    fn cases() -> u32 {
        std::env::var("TSPH_FUZZ_CASES")
            .ok()
            .and_then(|c| c.parse().ok())
            .unwrap_or(300)
    }

    #[test]
    fn a_sealed_good_body_restores() {
        GOOD.with(|(sim, body)| {
            let c = Checkpoint::from_bytes(&sealed(body)).unwrap();
            assert_eq!(c.step(), 40);
            sim.clone().restore(&c).unwrap();
        });
    }

    /// The checkpoints of versions 1 to 3 (1 and 2 kept the material rates
    /// of the step's blocks, 3 an account without the hourglass term) are
    /// refused by their number, before their body is read.
    #[test]
    fn checkpoints_of_earlier_versions_are_refused_naming_their_version() {
        GOOD.with(|(_, body)| {
            for version in [1, 2, 3] {
                let err = Checkpoint::from_bytes(&sealed_as(version, body)).unwrap_err();
                assert_eq!(err, CheckpointError::Version { found: version });
                let text = err.to_string();
                assert!(text.contains(&format!("version {version}")), "{text}");
                assert!(text.contains("reads version 4 only"), "{text}");
            }
        });
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases()))]

        #[test]
        fn random_bodies_do_not_panic(body in proptest::collection::vec(any::<u8>(), 0..4096)) {
            GOOD.with(|(sim, _)| {
                if let Ok(c) = Checkpoint::from_bytes(&sealed(&body)) {
                    let _ = sim.clone().restore(&c);
                }
            });
        }

        #[test]
        fn changed_bodies_do_not_panic(
            changes in proptest::collection::vec((0.0..1.0f64, any::<u8>()), 1..8),
            cut in 0.5..1.0f64,
        ) {
            GOOD.with(|(sim, good)| {
                let mut body = good.clone();
                for &(at, value) in &changes {
                    let i = ((body.len() - 1) as f64 * at) as usize;
                    body[i] = value;
                }
                for body in [&body[..], &body[..(body.len() as f64 * cut) as usize]] {
                    if let Ok(c) = Checkpoint::from_bytes(&sealed(body)) {
                        let _ = sim.clone().restore(&c);
                    }
                }
            });
        }
    }
}
