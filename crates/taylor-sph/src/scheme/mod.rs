//! Time integration of U_t + A(U) U_x = S(U) on the particle sets: the
//! two-step Taylor scheme of the paper, and the classical collocated SPH
//! baselines with Runge-Kutta integrators.

mod collocated;
mod gather;
mod taylor;

pub use collocated::{CollocatedScheme, RungeKutta};
pub use taylor::{Failed, SchemeError, StepInfo, TaylorScheme};
pub(crate) use taylor::{BLOCK, PARALLEL_MIN};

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

/// A scheme ready to step a bar.
#[derive(Debug, Clone)]
pub enum Scheme {
    Taylor(Box<TaylorScheme>),
    Collocated(Box<CollocatedScheme>),
}

impl Scheme {
    /// Advances `state` by one step, or leaves it untouched and says why not.
    pub fn step(&mut self, state: &mut crate::state::BarState) -> Result<StepInfo, SchemeError> {
        match self {
            Scheme::Taylor(s) => s.step(state),
            Scheme::Collocated(s) => s.step(state),
        }
    }

    /// As [`Scheme::step`], and the energy account's totals of the new state
    /// with the quadrature `weights` where the scheme takes them as it writes
    /// the state (Taylor-SPH); else `None`, and the meter makes its own pass.
    pub(crate) fn step_measured(
        &mut self,
        state: &mut crate::state::BarState,
        weights: crate::energy::Weights<'_>,
    ) -> Result<(StepInfo, Option<crate::energy::Totals>), SchemeError> {
        match self {
            Scheme::Taylor(s) => s
                .step_measured(state, weights)
                .map(|(info, totals)| (info, Some(totals))),
            Scheme::Collocated(s) => s.step(state).map(|info| (info, None)),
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
    pub fn stencils(&self) -> Vec<(&'static str, &crate::operators::Stencils<1>)> {
        match self {
            Scheme::Taylor(s) => vec![
                ("real -> virtual", s.real_to_virtual()),
                ("virtual -> real", s.virtual_to_real()),
            ],
            Scheme::Collocated(s) => vec![("real -> real", s.real_to_real())],
        }
    }
}
