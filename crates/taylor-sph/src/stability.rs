//! Von Neumann analysis of the schemes on the interior of a uniform bar, for
//! the elastic system sigma_t = E v_x, v_t = sigma_x / rho.
//!
//! Every interior stencil of a uniform bar is the same, so a Fourier mode
//! U_j = U exp(i j theta) is mapped onto itself by one step, multiplied by a
//! 2 x 2 amplification matrix G(theta). The scheme is stable for a Courant
//! number C when the eigenvalues of G stay within the unit circle for every
//! theta. Units: dx = 1, c = 1 (rho = E = 1), dt = C.
//!
//! Taylor-SPH: the first step maps the real mode to the virtual one by
//! M = [[W, C/2 G], [C/2 G, W]] with W(theta) and G(theta) the Fourier symbols of
//! the real-to-virtual interpolation and gradient (its self term taking the
//! interpolated value); the second step adds C [[0, G'], [G', 0]] M, with G' the
//! symbol of the virtual-to-real gradient. The collocated schemes: the symbol of
//! the real-to-real gradient gives the semi-discrete eigenvalues +- i s(theta);
//! RK4 and Heun then give their stability polynomials of z = C lambda.

use crate::kernel::CubicBSpline;
use crate::operators::{Interpolation, Stencils};
use crate::particles::BarParticles;
use nalgebra::Complex;

type C64 = Complex<f64>;

/// The Fourier symbols (value, gradient) of the stencil of target `i` whose
/// neighbour j sits at offset `offset(j)` (in dx) from the target's own index.
fn symbols(st: &Stencils<1>, i: usize, offset: impl Fn(usize) -> f64, theta: f64) -> (C64, C64) {
    let mut w = C64::new(0.0, 0.0);
    let mut g = C64::new(0.0, 0.0);
    let probe_value = |j: usize| C64::from_polar(1.0, offset(j) * theta);
    let (stencil, self_weight) = st.stencil(i);
    for (j, wv, gv) in stencil {
        w += probe_value(j) * wv;
        g += probe_value(j) * gv[0];
    }
    // The self term of the gradient takes the interpolated value.
    g += w * self_weight[0];
    (w, g)
}

/// Eigenvalues of a 2 x 2 complex matrix [[a, b], [c, d]].
fn eigenvalues(a: C64, b: C64, c: C64, d: C64) -> [C64; 2] {
    let half_trace = (a + d) * 0.5;
    let root = (half_trace * half_trace - (a * d - b * c)).sqrt();
    [half_trace + root, half_trace - root]
}

const MODES: usize = 256;

/// The largest amplification factor max_theta |eig G(theta)| of Taylor-SPH on the
/// interior of a uniform bar, for `h_over_dx` and Courant number `courant`.
pub fn taylor_amplification(h_over_dx: f64, courant: f64) -> f64 {
    let bar = BarParticles::new(64.0, 65);
    let h = h_over_dx * bar.dx;
    let rv = Stencils::build(
        &bar.virtual_,
        &bar.real,
        CubicBSpline,
        h,
        Interpolation::Shepard,
    )
    .expect("interior stencils");
    let vr = Stencils::build(
        &bar.real,
        &bar.virtual_,
        CubicBSpline,
        h,
        Interpolation::Shepard,
    )
    .expect("interior stencils");
    let (k, i) = (32usize, 32usize);
    let mut worst: f64 = 0.0;
    for m in 0..=MODES {
        let theta = std::f64::consts::PI * m as f64 / MODES as f64;
        // Real j -> virtual k = k + 1/2: offset j - k - 1/2; the virtual mode is
        // taken at the virtual positions, so the offset is j - k relative to the
        // mode's phase at k (both sets share exp(i k theta) up to a constant).
        let (w, g) = symbols(&rv, k, |j| j as f64 - k as f64, theta);
        let (_, gp) = symbols(&vr, i, |j| j as f64 - i as f64, theta);
        let c = courant;
        let one = C64::new(1.0, 0.0);
        // M = [[w, c/2 g], [c/2 g, w]]; G = I + c [[0, gp], [gp, 0]] M.
        let (m11, m12, m21, m22) = (w, g * (0.5 * c), g * (0.5 * c), w);
        let a = one + gp * m21 * c;
        let b = gp * m22 * c;
        let cc = gp * m11 * c;
        let d = one + gp * m12 * c;
        for e in eigenvalues(a, b, cc, d) {
            worst = worst.max(e.norm());
        }
    }
    worst
}

/// The largest |R(z)| of a collocated Runge-Kutta scheme over the semi-discrete
/// eigenvalues z = +- i C s(theta) of the real-to-real corrected gradient.
pub fn collocated_amplification(h_over_dx: f64, courant: f64, order: u32) -> f64 {
    let bar = BarParticles::new(64.0, 65);
    let h = h_over_dx * bar.dx;
    let rr = Stencils::build(
        &bar.real,
        &bar.real,
        CubicBSpline,
        h,
        Interpolation::Shepard,
    )
    .expect("interior stencils");
    let i = 32usize;
    let mut worst: f64 = 0.0;
    for m in 0..=MODES {
        let theta = std::f64::consts::PI * m as f64 / MODES as f64;
        let (_, g) = symbols(&rr, i, |j| j as f64 - i as f64, theta);
        // The wave system's eigenvalues are +- the gradient symbol g (imaginary
        // for a symmetric stencil).
        for lambda in [g, -g] {
            let z = lambda * courant;
            let r = match order {
                2 => C64::new(1.0, 0.0) + z + z * z * 0.5,
                _ => C64::new(1.0, 0.0) + z + z * z * 0.5 + z * z * z / 6.0 + z * z * z * z / 24.0,
            };
            worst = worst.max(r.norm());
        }
    }
    worst
}

/// The largest Courant number for which `amplification(C) <= 1 + 1e-12`, by
/// bisection on [0, `upper`]; `upper` itself if stable there.
pub fn stability_limit(amplification: impl Fn(f64) -> f64, upper: f64) -> f64 {
    let stable = |c: f64| amplification(c) <= 1.0 + 1e-12;
    if stable(upper) {
        return upper;
    }
    let (mut lo, mut hi) = (0.0, upper);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_neighbour_taylor_sph_is_lax_wendroff_stable_up_to_courant_one() {
        assert!((taylor_amplification(0.6, 1.0) - 1.0).abs() < 1e-12);
        assert!(taylor_amplification(0.6, 0.5) <= 1.0 + 1e-12);
        assert!(taylor_amplification(0.6, 1.05) > 1.0);
        let limit = stability_limit(|c| taylor_amplification(0.6, c), 4.0);
        assert!((limit - 1.0).abs() < 1e-6, "{limit}");
    }

    #[test]
    fn central_differences_with_rk4_are_stable_to_two_root_two_and_heun_never() {
        let limit = stability_limit(|c| collocated_amplification(0.8, c, 4), 4.0);
        assert!((limit - 2.0 * 2f64.sqrt()).abs() < 1e-3, "{limit}");
        assert!(collocated_amplification(0.8, 0.1, 2) > 1.0);
    }
}

#[cfg(test)]
mod limits {
    use super::*;

    #[test]
    #[ignore = "prints the table of docs/schemes.md"]
    fn print_limits() {
        for h in [0.6, 0.75, 0.8, 1.0, 1.5, 2.0, 2.5] {
            println!(
                "h/dx {h}: taylor {:.4}, rk4 {:.4}",
                stability_limit(|c| taylor_amplification(h, c), 6.0),
                stability_limit(|c| collocated_amplification(h, c, 4), 6.0)
            );
        }
    }
}
