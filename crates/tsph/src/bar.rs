//! The fields of a bar by their names in the files: a sample's x, σ, v and ε,
//! the exact solution's (σ, v).

use taylor_sph::exact::Exact;
use taylor_sph::Sample;

/// A bar's sample read by the names of its columns.
pub trait BarSample {
    /// Position x (m).
    fn x(&self) -> f64;
    /// Stress σ (Pa).
    fn sigma(&self) -> f64;
    /// Velocity v (m/s).
    fn v(&self) -> f64;
    /// Total strain ε.
    fn eps(&self) -> f64;
}

impl BarSample for Sample<1> {
    fn x(&self) -> f64 {
        self.position[0]
    }
    fn sigma(&self) -> f64 {
        self.stress[0]
    }
    fn v(&self) -> f64 {
        self.velocity[0]
    }
    fn eps(&self) -> f64 {
        self.strain[0]
    }
}

/// The exact (σ, v) of a bar at x and t.
pub fn exact_state(exact: &dyn Exact<1>, x: f64, t: f64) -> (f64, f64) {
    let ([v], [sigma]) = exact.fields(&[x], t);
    (sigma, v)
}
