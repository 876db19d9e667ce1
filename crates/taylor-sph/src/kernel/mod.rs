//! Smoothing kernels W(r, h) for the SPH approximations (eq. 24-26).
//!
//! A kernel is a small `Copy` type behind the [`Kernel`] trait, dispatched
//! statically, so that other kernels (quintic spline, Wendland C2) can be added
//! beside the cubic B-spline without touching the operators.

mod cubic_bspline;

pub use cubic_bspline::CubicBSpline;

/// A radially symmetric smoothing kernel in `D` dimensions.
pub trait Kernel<const D: usize>: Copy + Send + Sync {
    /// Radius of the compact support in units of h (2 for the cubic B-spline).
    fn support(&self) -> f64;

    /// Kernel value W(r, h) for a distance r >= 0 and smoothing length h.
    fn value(&self, r: f64, h: f64) -> f64;

    /// Radial derivative dW/dr at distance r >= 0 (zero at r = 0).
    fn derivative(&self, r: f64, h: f64) -> f64;

    /// Gradient of W with respect to the evaluation point x_I, for the separation
    /// `x_ij = x_I - x_J`: grad W_IJ = x_IJ / r * dW/dr (eq. 30).
    fn gradient(&self, x_ij: [f64; D], h: f64) -> [f64; D] {
        let r = norm(x_ij);
        if r == 0.0 {
            return [0.0; D];
        }
        let scale = self.derivative(r, h) / r;
        x_ij.map(|c| c * scale)
    }
}

/// Euclidean length of a D-vector.
pub(crate) fn norm<const D: usize>(x: [f64; D]) -> f64 {
    x.iter().map(|c| c * c).sum::<f64>().sqrt()
}
