//! The description of a run: the body, kernel, material, time, initial and
//! boundary conditions, and what to record. These types mirror the scenario
//! file key for key (`docs/scenario.md`); they carry no file format of their
//! own. [`Scenario::plan`] checks every value (`validate.rs`) and
//! [`Scenario::memory_needed`] bounds the memory of a run (`memory.rs`); the
//! builder of [`crate::Simulation`] calls both.

mod memory;
mod plane;
mod validate;

pub use memory::{body_bytes_per_particle, MemoryNeed, BAR_BYTES_PER_PARTICLE};
pub use plane::{BodySpec, PlaneOutputSpec, PlaneScenario};
pub(crate) use validate::check_relaxation;
pub use validate::{Stability, MAX_H_OVER_DX, MIN_H_OVER_DX};

use crate::boundary::Boundary;
use crate::initial::Interval;
use crate::material::Material;
use crate::operators::Interpolation;
use crate::scheme::{SchemeKind, SourceIntegration};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Everything that defines a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Optional label.
    #[serde(default)]
    pub name: Option<String>,
    /// The scheme: Taylor-SPH (default) or a classical collocated SPH baseline.
    #[serde(default)]
    pub scheme: SchemeKind,
    /// The bar and its particles.
    pub bar: BarSpec,
    /// The smoothing kernel.
    pub kernel: KernelSpec,
    /// The material.
    pub material: Material,
    /// The time step and the end time.
    pub time: TimeSpec,
    /// Piecewise-constant initial stress and velocity; zero elsewhere.
    #[serde(default)]
    pub initial: Vec<Interval>,
    /// The end at x = 0.
    pub left: Boundary,
    /// The end at x = L.
    pub right: Boundary,
    /// What the run records.
    #[serde(default)]
    pub output: OutputSpec,
}

/// The bar and its real particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarSpec {
    /// Length L (m).
    pub length: f64,
    /// Number of real particles N >= 3; there are N - 1 virtual particles.
    pub particles: usize,
}

/// The smoothing kernel (cubic B-spline, eq. 25).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KernelSpec {
    /// Smoothing length h in units of the real-particle spacing dx; the support is 2h.
    pub h_over_dx: f64,
    /// Correction of the interpolation: Shepard's (eq. 27-28, the paper's) or linear.
    #[serde(default)]
    pub interpolation: Interpolation,
}

/// The time step and the end of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Courant number C = c dt / dx; exactly one of `courant` and `dt`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub courant: Option<f64>,
    /// Time step (s); exactly one of `courant` and `dt`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// End time (s): the run stops at the first step at or after it.
    pub end: f64,
    /// How the Taylor scheme integrates the viscoplastic source: `auto`
    /// (the default), `explicit` or `implicit`.
    #[serde(default, skip_serializing_if = "SourceIntegration::is_auto")]
    pub source: SourceIntegration,
}

/// What the run records.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Positions (m) whose history is recorded at every step, each snapped to the
    /// nearest real particle.
    #[serde(default)]
    pub probes: Vec<f64>,
    /// Times (s) at which all real particles are recorded, at the first step at or
    /// after each.
    #[serde(default)]
    pub snapshots: Vec<f64>,
}

/// A scenario value that cannot be run, with the key it belongs to.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    /// A number outside the range the physics accepts.
    #[error("`{key}` = {value}: {accepted}")]
    OutOfRange {
        /// The dotted key.
        key: String,
        /// Its value.
        value: f64,
        /// What is accepted.
        accepted: String,
    },
    /// Anything else wrong with a key.
    #[error("`{key}`: {message}")]
    Invalid {
        /// The dotted key.
        key: String,
        /// What is wrong, and what is accepted.
        message: String,
    },
    /// A Courant number above 1: the scheme diverges (paper, section 4.2).
    #[error(
        "`{key}` gives a Courant number C = {courant:.4} > 1: Taylor-SPH diverges for C > 1 \
         (paper, section 4.2); use `time.courant` <= 1 or `time.dt` <= {dt_max:.6e} s"
    )]
    Unstable {
        /// The key that sets the time step.
        key: String,
        /// The Courant number it gives.
        courant: f64,
        /// The largest stable time step (s).
        dt_max: f64,
    },
    /// The viscoplastic source relaxes faster than the time step resolves: the
    /// explicit source term would go unstable.
    #[error(
        "`{key}` gives dt = {dt:.6e} s, longer than the shortest viscoplastic relaxation time \
         {relaxation:.6e} s (fluidity, yield stress and damage of the material): the explicit source \
         would go unstable; use dt <= {dt_max:.6e} s (more particles, a smaller `time.courant`), \
         a smaller `material.fluidity`, or, with the Taylor scheme, `time.source` = \"auto\" \
         (backward Euler where the source is stiff)"
    )]
    StiffSource {
        /// The key that sets the time step.
        key: String,
        /// The time step (s).
        dt: f64,
        /// The shortest relaxation time of the source (s).
        relaxation: f64,
        /// The largest time step the source allows (s).
        dt_max: f64,
    },
    /// The kernel cannot build corrected operators on these particles.
    #[error("`kernel.h_over_dx` = {h_over_dx}: {reason}; use h/dx > 0.25 so that every support reaches a particle of the other set")]
    Operators {
        /// The smoothing length over the spacing.
        h_over_dx: f64,
        /// Why the operators cannot be built.
        reason: String,
    },
}

impl InputError {
    /// The dotted key of the scenario the error belongs to (`initial[1].to`).
    pub fn key(&self) -> &str {
        match self {
            InputError::OutOfRange { key, .. }
            | InputError::Invalid { key, .. }
            | InputError::Unstable { key, .. }
            | InputError::StiffSource { key, .. } => key,
            InputError::Operators { .. } => "kernel.h_over_dx",
        }
    }
}

/// The numbers derived from a valid scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Plan {
    /// Real-particle spacing (m).
    pub dx: f64,
    /// Time step (s).
    pub dt: f64,
    /// Courant number c dt / dx.
    pub courant: f64,
    /// Elastic wave speed sqrt(E / rho) (m/s).
    pub wave_speed: f64,
    /// Number of steps.
    pub steps: u64,
    /// Time of the last step (s).
    pub t_end: f64,
    /// The largest Courant number the scheme is stable at here: 1, the
    /// interior's limit with nearest-neighbour stencils, or the lower limit of
    /// a body with free corners ([`crate::stability::free_corner_limit`]).
    #[serde(skip)]
    pub courant_limit: f64,
    /// A boundary mode that grows at every Courant number, where the body has
    /// one ([`crate::stability::SlowGrowth`]; never on a bar).
    #[serde(skip)]
    pub slow_growth: Option<crate::stability::SlowGrowth>,
    /// The fastest relaxation rate of the viscoplastic source at the loads of
    /// the run, 1/s ([`crate::material::Material::relaxation_rate`]; 0 where
    /// elastic): dt times it may not exceed 1.
    #[serde(skip)]
    pub relaxation_rate: f64,
    /// The same at the residual yield stress, where a softening material
    /// has one ([`crate::material::Material::at_residual`]; 0 elsewhere): what
    /// a band that softens to it reaches. Reported, not checked.
    #[serde(skip)]
    pub residual_relaxation_rate: f64,
}

/// Relative tolerance within which a requested time counts as a step time.
const STEP_TOLERANCE: f64 = 1e-9;

/// The first step whose time n dt is at or after t (within round-off).
pub fn first_step_at_or_after(t: f64, dt: f64) -> u64 {
    let r = t / dt;
    let nearest = r.round();
    if (r - nearest).abs() <= STEP_TOLERANCE * nearest.max(1.0) {
        nearest as u64
    } else {
        r.ceil() as u64
    }
}

/// The largest stress the loads can produce, Z |v| or |sigma|, at least 1 Pa.
pub fn load_scale(s: &Scenario, impedance: f64) -> f64 {
    let mut scale: f64 = 1.0;
    for iv in &s.initial {
        scale = scale
            .max(iv.stress.abs())
            .max(impedance * iv.velocity.abs());
    }
    for end in [&s.left, &s.right] {
        if let Some(h) = end.history() {
            let factor = if end.prescribes_velocity() {
                impedance
            } else {
                1.0
            };
            scale = scale.max(factor * h.max_abs(s.time.end));
        }
    }
    scale
}
