//! The description of a run: the body, kernel, material, time, initial and
//! boundary conditions, and what to record, for a body of D dimensions (a
//! bar is D = 1). [`Scenario`] is the typed form; a scenario file's keys read
//! into it through [`ScenarioDoc`] (`file.rs`), which accepts the bar's
//! spellings (`[bar]`, `[left]`, `[right]`, intervals) and the body's, and
//! finds the dimension once ([`AnyScenario`]). [`Scenario::plan`] checks every
//! value (`validate.rs`) and [`Scenario::memory_needed`] bounds the memory of
//! a run (`memory.rs`); the builder of [`crate::simulation::Simulation`] calls both.

mod file;
mod memory;
mod spelling;
mod validate;

pub use file::{BarEnd, ScenarioDoc};
pub use memory::{bytes_per_particle, MemoryNeed};
pub use spelling::Spelling;
pub(crate) use validate::check_relaxation;
pub use validate::{Stability, MAX_H_OVER_DX, MIN_H_OVER_DX};

use crate::boundary::FaceBoundary;
use crate::dimension::ByDimension;
use crate::geometry::Shape;
use crate::initial::InitialRegion;
use crate::material::{Material, SourceIntegration, ZoneSpec};
use crate::operators::Interpolation;
use crate::scheme::SchemeKind;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Everything that defines a run of a body of D dimensions.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario<const D: usize> {
    /// Optional label.
    pub name: Option<String>,
    /// The scheme: Taylor-SPH (default) or a classical collocated SPH baseline
    /// on the real particles.
    pub scheme: SchemeKind,
    /// The box and its particles.
    pub body: BodySpec<D>,
    /// The smoothing kernel; h = `h_over_dx` times the smallest spacing.
    pub kernel: KernelSpec,
    /// The material (with `poisson_ratio` for D >= 2).
    pub material: Material,
    /// Zones of the body with other inelastic keys of the material (a weak
    /// zone); a later zone overrides an earlier one where they overlap.
    pub zone: Vec<ZoneSpec<D>>,
    /// The time step (C = c_p dt / min spacing) and the end time.
    pub time: TimeSpec,
    /// Initial fields; zero where no entry holds.
    pub initial: Vec<InitialRegion<D>>,
    /// Conditions on faces and patches of faces; a face without one is free.
    pub boundary: Vec<FaceBoundary<D>>,
    /// What the run records.
    pub output: OutputSpec<D>,
    /// How the file it was read from spells its keys, for messages (the
    /// canonical keys for a scenario built in code).
    pub spelling: Spelling,
}

/// A scenario of one of the dimensions a body can have: the dimension of a
/// scenario file, found once where it is read.
pub type AnyScenario = ByDimension<Scenario<1>, Scenario<2>, Scenario<3>>;

impl AnyScenario {
    /// The number of dimensions.
    pub fn dimension(&self) -> usize {
        crate::with_dimension!(self, s => s.body.size.len())
    }

    /// Its label, if any.
    pub fn name(&self) -> Option<&str> {
        crate::with_dimension!(self, s => s.name.as_deref())
    }

    /// Its snapshot times (s).
    pub fn snapshot_times(&self) -> &[f64] {
        crate::with_dimension!(self, s => &s.output.snapshots)
    }
}

impl<const D: usize> Scenario<D> {
    /// The same scenario under `scheme`.
    pub fn with_scheme(&self, scheme: SchemeKind) -> Self {
        Self {
            scheme,
            ..self.clone()
        }
    }

    /// The same scenario recording one probe at `at` and no snapshot, run to
    /// `until` at least.
    pub fn probing(&self, at: [f64; D], until: f64) -> Self {
        let mut s = self.clone();
        s.output.probes = vec![at];
        s.output.snapshots.clear();
        s.time.end = s.time.end.max(until);
        s
    }
}

/// A box [0, L_1] x ... x [0, L_D], its real particles, and the shapes
/// removed from it.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec<const D: usize> {
    /// The size L along each axis (m).
    pub size: [f64; D],
    /// Real particles along each axis, at least 2 (3 in all): the spacing
    /// along axis a is L_a / (n_a - 1).
    pub particles: [usize; D],
    /// Holes and notches: the cells whose centres they hold are removed
    /// ([`crate::particles::Body::lattice`]).
    pub remove: Vec<Shape<D>>,
}

impl<const D: usize> BodySpec<D> {
    /// The spacing along each axis (m).
    pub fn spacing(&self) -> [f64; D] {
        std::array::from_fn(|a| self.size[a] / (self.particles[a] - 1) as f64)
    }

    /// The real particles along the body's shortest side, on which the limit
    /// of a body with free corners depends
    /// ([`crate::stability::free_corner_limit`]).
    pub fn shorter_side(&self) -> usize {
        self.particles.iter().copied().min().unwrap_or(0)
    }
}

/// What a run records.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OutputSpec<const D: usize> {
    /// Points (m) whose history is recorded at every step, each snapped to the
    /// nearest real particle.
    pub probes: Vec<[f64; D]>,
    /// Times (s) at which all real particles are recorded, at the first step
    /// at or after each.
    pub snapshots: Vec<f64>,
}

/// The smoothing kernel (cubic B-spline, eq. 25).
#[derive(Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KernelSpec {
    /// Smoothing length h in units of the real-particle spacing dx; the support is 2h.
    pub h_over_dx: f64,
    /// Correction of the interpolation: Shepard's (eq. 27-28, the paper's) or linear.
    #[serde(default)]
    pub interpolation: Interpolation,
    /// The damping of the hourglass velocities, ε in [0, 1]: the fraction
    /// of them taken out per time a P wave takes to cross a cell
    /// ([`crate::scheme::HourglassControl`]); 0 (the default) takes none.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub hourglass: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// As derived, with `hourglass` left out where it is 0: a scenario's
/// `{:?}` is the fingerprint its checkpoints carry, and a scenario without
/// the key keeps the fingerprint it had before the key existed.
impl std::fmt::Debug for KernelSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut s = f.debug_struct("KernelSpec");
        s.field("h_over_dx", &self.h_over_dx)
            .field("interpolation", &self.interpolation);
        if self.hourglass != 0.0 {
            s.field("hourglass", &self.hourglass);
        }
        s.finish()
    }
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
