//! Taylor-SPH: a meshless method for stress waves, yielding and damage in solids.
//!
//! Stress and velocity on two interleaved particle sets, a two-step Taylor
//! expansion in time and corrected SPH interpolation and gradients in space
//! (Idder & Mabssout, 2015). Everything is written once for D dimensions
//! ([`dimension`]): the balance laws ([`balance`]), the materials, the state,
//! the boundary regions, the scheme and the records; the paper's 1D bar is
//! the case D = 1, a bar in uniaxial stress.
//!
//! This crate does no I/O: the `tsph` binary reads scenario files and writes results.

#![warn(missing_docs)]

pub mod balance;
pub mod boundary;
pub mod dimension;
pub mod energy;
pub mod exact;
pub mod formula;
pub mod geometry;
pub mod initial;
pub mod kernel;
pub mod material;
pub mod norms;
pub mod operators;
pub mod parallel;
pub mod particles;
pub mod problems;
pub mod records;
pub mod scenario;
pub mod scheme;
pub mod simulation;
pub mod stability;
pub mod state;

pub use records::{EdgeLoads, Errors, Event, Records, Sample, Snapshot};
pub use scenario::{AnyScenario, InputError, MemoryNeed, Plan, Scenario};
pub use simulation::{
    AnySimulation, Checkpoint, CheckpointError, Checks, MemoryLimit, RunError, RunFailure,
    Simulation,
};

/// The README's library example, compiled and run by `cargo test`.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeExample;
