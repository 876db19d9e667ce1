//! How the Taylor scheme integrates the viscoplastic source (scenario key
//! `time.source`, `docs/theory.md`, stiff sources).

use serde::{Deserialize, Serialize};

/// Where the Taylor scheme integrates a point's source explicitly, in both
/// steps of the Taylor expansion (eq. 19, 23: second order), and where by
/// backward Euler on the point's equations at each stage (eq. I1: first
/// order in the source, stable for any relaxation time).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SourceIntegration {
    /// Per point and step: backward Euler where the point's relaxation time
    /// (eq. I2) is shorter than dt, explicit elsewhere.
    #[default]
    Auto,
    /// Explicit everywhere, the paper's scheme; a time step longer than the
    /// shortest relaxation time at the loads of the run is refused.
    Explicit,
    /// Backward Euler at every point that flows.
    Implicit,
}

impl SourceIntegration {
    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            SourceIntegration::Auto => "auto",
            SourceIntegration::Explicit => "explicit",
            SourceIntegration::Implicit => "implicit",
        }
    }

    /// The horizon of [`crate::material::Model::stiff`] for time step `dt`: a
    /// point whose relaxation time is shorter is integrated by backward
    /// Euler; 0 (none) when explicit, infinite (all) when implicit.
    pub fn horizon(self, dt: f64) -> f64 {
        match self {
            SourceIntegration::Auto => dt,
            SourceIntegration::Explicit => 0.0,
            SourceIntegration::Implicit => f64::INFINITY,
        }
    }

    /// Whether this is the default, `auto` (left out of a written scenario).
    pub fn is_auto(&self) -> bool {
        *self == SourceIntegration::Auto
    }
}
