//! Taylor-SPH: a meshless method for stress waves, yielding and damage in solids.
//!
//! The 1D bar of Idder & Mabssout (2015): stress and velocity on two interleaved
//! particle sets, a two-step Taylor expansion in time and corrected SPH
//! interpolation and gradients in space. The kernel, particle and operator layer
//! is written once for 1, 2 and 3 dimensions.
//!
//! This crate does no I/O: the `tsph` binary reads scenario files and writes results.

pub mod boundary;
pub mod energy;
pub mod exact;
pub mod initial;
pub mod kernel;
pub mod material;
pub mod norms;
pub mod operators;
pub mod parallel;
pub mod particles;
pub mod problems;
pub mod scenario;
pub mod scheme;
pub mod simulation;
pub mod stability;
pub mod state;

pub use scenario::{InputError, MemoryNeed, Plan, Scenario};
pub use simulation::{Errors, Event, Records, RunError, RunFailure, Sample, Simulation, Snapshot};

/// The README's library example, compiled and run by `cargo test`.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeExample;
