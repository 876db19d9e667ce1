//! Time integration of the balance laws ([`crate::balance`]) on the particle
//! sets: the two-step Taylor scheme of the paper, its plain reference step, and
//! the classical collocated SPH baselines with Runge-Kutta integrators.

mod collocated;
mod gather;
mod hourglass;
mod observe;
mod reference;
mod step;
mod taylor;

pub use collocated::{CollocatedScheme, RungeKutta};
pub use hourglass::HourglassControl;
pub use observe::{BlockView, Observer, Unobserved};
pub use reference::reference_step;
pub(crate) use step::PARALLEL_MIN;
pub use step::{Failed, Problem, SchemeError, StepInfo};
pub use taylor::{block_len, TaylorScheme};

use crate::dimension::{Dim, Dimension};
use crate::operators::Stencils;
use crate::state::State;
use serde::{Deserialize, Serialize};

/// Which scheme a scenario runs (scenario key `scheme`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SchemeKind {
    /// Taylor-SPH: two particle sets, two-step Taylor expansion (the paper).
    #[default]
    Taylor,
    /// Collocated corrected SPH on the real particles, classical RK4.
    SphRk4,
    /// Collocated corrected SPH on the real particles, Heun's RK2.
    SphRk2,
}

impl SchemeKind {
    /// Every scheme, Taylor-SPH first.
    pub const ALL: [SchemeKind; 3] = [SchemeKind::Taylor, SchemeKind::SphRk4, SchemeKind::SphRk2];

    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            SchemeKind::Taylor => "taylor",
            SchemeKind::SphRk4 => "sph-rk4",
            SchemeKind::SphRk2 => "sph-rk2",
        }
    }
}

/// A scheme ready to step a body.
#[derive(Debug, Clone)]
pub enum Scheme<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// Taylor-SPH.
    Taylor(Box<TaylorScheme<D>>),
    /// A collocated baseline.
    Collocated(Box<CollocatedScheme<D>>),
}

impl<const D: usize> Scheme<D>
where
    Dim<D>: Dimension<D>,
{
    /// Advances `state` by one step, or leaves it untouched and says why not.
    pub fn step(&mut self, state: &mut State<D>) -> Result<StepInfo<D>, SchemeError> {
        match self {
            Scheme::Taylor(s) => s.step(state),
            Scheme::Collocated(s) => s.step(state),
        }
    }

    /// As [`Scheme::step`], with `observer` watching each block of the new
    /// state where the scheme writes it block by block (Taylor-SPH); its
    /// summary then, else `None`, and the observer must make its own pass.
    pub fn step_observed<O: Observer<D>>(
        &mut self,
        state: &mut State<D>,
        observer: &O,
    ) -> Result<(StepInfo<D>, Option<O::Summary>), SchemeError> {
        match self {
            Scheme::Taylor(s) => s.step_observed(state, Some(observer)),
            Scheme::Collocated(s) => s.step(state).map(|info| (info, None)),
        }
    }

    /// How idle workers wait for the last tasks of a parallel step (the
    /// collocated baselines' steps are not parallel).
    pub fn set_waiting(&mut self, waiting: crate::parallel::Waiting) {
        if let Scheme::Taylor(s) = self {
            s.set_waiting(waiting);
        }
    }

    /// What the scheme solves.
    pub fn problem(&self) -> &Problem<D> {
        match self {
            Scheme::Taylor(s) => s.problem(),
            Scheme::Collocated(s) => s.problem(),
        }
    }

    /// Bytes of the scheme's work arrays (the state it is given not included).
    pub fn work_bytes(&self) -> usize {
        match self {
            Scheme::Taylor(s) => s.work_bytes(),
            Scheme::Collocated(s) => s.work_bytes(),
        }
    }

    /// The stencils the scheme uses, with a name for each.
    pub fn stencils(&self) -> Vec<(&'static str, &Stencils<D>)> {
        match self {
            Scheme::Taylor(s) => vec![
                ("real -> virtual", s.real_to_virtual()),
                ("virtual -> real", s.virtual_to_real()),
            ],
            Scheme::Collocated(s) => vec![("real -> real", s.real_to_real())],
        }
    }
}
