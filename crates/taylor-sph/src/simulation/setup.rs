//! What every kind of scenario offers the commands that run many of them
//! (sweeps, fits, comparisons of schemes): the simulation it builds, its
//! scheme, its probes and snapshots, whatever its dimension.

use super::{Checks, Simulation};
use crate::dimension::{Dim, Dimension};
use crate::scenario::{InputError, PlaneScenario, Scenario};
use crate::scheme::SchemeKind;

/// A scenario of `D` dimensions: a bar ([`Scenario`], D = 1) or a body in
/// plane strain ([`PlaneScenario`], D = 2).
pub trait Setup<const D: usize>: Clone + Send + Sync
where
    Dim<D>: Dimension<D>,
{
    /// Validates the scenario against `checks` and builds its simulation.
    fn build(&self, checks: &Checks) -> Result<Simulation<D>, InputError>;

    /// The scheme it runs.
    fn scheme(&self) -> SchemeKind;

    /// The same scenario under `scheme`.
    fn with_scheme(&self, scheme: SchemeKind) -> Self;

    /// Its probes (m), before they are snapped to particles.
    fn probes(&self) -> Vec<[f64; D]>;

    /// Its snapshot times (s).
    fn snapshot_times(&self) -> &[f64];

    /// The same scenario recording one probe at `at` and no snapshot, run to
    /// `until` at least.
    fn probing(&self, at: [f64; D], until: f64) -> Self;

    /// The P-wave speed (m/s): the bar's c, or c_p of the body.
    fn wave_speed(&self) -> f64;

    /// Its label, if any.
    fn name(&self) -> Option<&str>;
}

/// The methods whose keys a bar and a body share: `scheme`, `name`,
/// `output.snapshots`.
macro_rules! same_keys {
    () => {
        fn scheme(&self) -> SchemeKind {
            self.scheme
        }

        fn with_scheme(&self, scheme: SchemeKind) -> Self {
            Self {
                scheme,
                ..self.clone()
            }
        }

        fn snapshot_times(&self) -> &[f64] {
            &self.output.snapshots
        }

        fn name(&self) -> Option<&str> {
            self.name.as_deref()
        }
    };
}

impl Setup<1> for Scenario {
    fn build(&self, checks: &Checks) -> Result<Simulation<1>, InputError> {
        Simulation::build(self, checks)
    }

    same_keys!();

    fn probes(&self) -> Vec<[f64; 1]> {
        self.output.probes.iter().map(|&x| [x]).collect()
    }

    fn probing(&self, [x]: [f64; 1], until: f64) -> Self {
        let mut s = self.clone();
        s.output.probes = vec![x];
        s.output.snapshots.clear();
        s.time.end = s.time.end.max(until);
        s
    }

    fn wave_speed(&self) -> f64 {
        self.material.wave_speed()
    }
}

impl Setup<2> for PlaneScenario {
    fn build(&self, checks: &Checks) -> Result<Simulation<2>, InputError> {
        Simulation::build_plane(self, checks)
    }

    same_keys!();

    fn probes(&self) -> Vec<[f64; 2]> {
        self.output.probes.clone()
    }

    fn probing(&self, at: [f64; 2], until: f64) -> Self {
        let mut s = self.clone();
        s.output.probes = vec![at];
        s.output.snapshots.clear();
        s.time.end = s.time.end.max(until);
        s
    }

    fn wave_speed(&self) -> f64 {
        self.p_wave_speed()
    }
}
