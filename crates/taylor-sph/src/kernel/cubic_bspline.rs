//! The cubic B-spline of Monaghan and Lattanzio (paper, eq. 25).

use super::Kernel;
use std::f64::consts::PI;

/// Cubic B-spline kernel, eq. 25, with support 2h:
///
/// W(xi) = C (2/3 - xi^2 + xi^3/2)   for 0 <= xi <= 1,
/// W(xi) = C (2 - xi)^3 / 6          for 1 <= xi <= 2,
/// W(xi) = 0                         for xi >= 2,
///
/// with xi = r / h and C = 1/h, 15/(7 pi h^2), 3/(2 pi h^3) in 1D, 2D and 3D.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CubicBSpline;

impl CubicBSpline {
    /// The normalisation constant C of eq. 25 in `D` dimensions.
    fn normalisation<const D: usize>(h: f64) -> f64 {
        const { assert!(D >= 1 && D <= 3, "kernels are defined for D = 1, 2, 3") };
        match D {
            1 => 1.0 / h,
            2 => 15.0 / (7.0 * PI * h * h),
            _ => 3.0 / (2.0 * PI * h * h * h),
        }
    }
}

impl<const D: usize> Kernel<D> for CubicBSpline {
    fn support(&self) -> f64 {
        2.0
    }

    fn value(&self, r: f64, h: f64) -> f64 {
        let xi = r / h;
        let shape = if xi < 1.0 {
            2.0 / 3.0 - xi * xi + 0.5 * xi * xi * xi
        } else if xi < 2.0 {
            (2.0 - xi).powi(3) / 6.0
        } else {
            0.0
        };
        Self::normalisation::<D>(h) * shape
    }

    fn derivative(&self, r: f64, h: f64) -> f64 {
        let xi = r / h;
        let shape = if xi < 1.0 {
            -2.0 * xi + 1.5 * xi * xi
        } else if xi < 2.0 {
            -0.5 * (2.0 - xi).powi(2)
        } else {
            0.0
        };
        Self::normalisation::<D>(h) * shape / h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integral of W over R^D by the midpoint rule in the radius, using the
    /// surface measure of the D-sphere (2, 2 pi r, 4 pi r^2).
    fn moment<const D: usize>(power: i32) -> f64 {
        let h = 0.37;
        let n = 200_000;
        let dr = 2.0 * h / n as f64;
        let surface = |r: f64| match D {
            1 => 2.0,
            2 => 2.0 * PI * r,
            _ => 4.0 * PI * r * r,
        };
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                <CubicBSpline as Kernel<D>>::value(&CubicBSpline, r, h)
                    * r.powi(power)
                    * surface(r)
                    * dr
            })
            .sum()
    }

    #[test]
    fn kernel_integrates_to_one_in_every_dimension() {
        // Midpoint rule on a C2 piecewise cubic: error O(dr^2) ~ 1e-10.
        assert!((moment::<1>(0) - 1.0).abs() < 1e-9);
        assert!((moment::<2>(0) - 1.0).abs() < 1e-9);
        assert!((moment::<3>(0) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn derivative_matches_finite_difference_of_value() {
        let h = 0.8;
        for k in 1..40 {
            let r = k as f64 * 0.041;
            let e = 1e-6;
            let fd = (<CubicBSpline as Kernel<1>>::value(&CubicBSpline, r + e, h)
                - <CubicBSpline as Kernel<1>>::value(&CubicBSpline, r - e, h))
                / (2.0 * e);
            let exact = <CubicBSpline as Kernel<1>>::derivative(&CubicBSpline, r, h);
            // Central difference error e^2 |W'''| / 6 with |W'''| <= 3 C / h^3.
            assert!((fd - exact).abs() < 1e-9, "r = {r}: {fd} vs {exact}");
        }
    }

    #[test]
    fn kernel_vanishes_at_and_beyond_its_support() {
        let h = 1.3;
        for r in [2.0 * h, 2.0 * h + 1e-9, 5.0 * h] {
            assert_eq!(<CubicBSpline as Kernel<3>>::value(&CubicBSpline, r, h), 0.0);
            assert_eq!(
                <CubicBSpline as Kernel<3>>::derivative(&CubicBSpline, r, h),
                0.0
            );
        }
    }

    #[test]
    fn gradient_points_from_neighbour_to_evaluation_point_scaled_by_slope() {
        let h = 1.0;
        let g = <CubicBSpline as Kernel<2>>::gradient(&CubicBSpline, [0.3, -0.4], h);
        let slope = <CubicBSpline as Kernel<2>>::derivative(&CubicBSpline, 0.5, h);
        assert!((g[0] - slope * 0.6).abs() < 1e-15);
        assert!((g[1] + slope * 0.8).abs() < 1e-15);
    }
}
