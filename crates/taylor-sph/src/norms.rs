//! Relative error norms of the paper, eq. 35 and 36, over the real particles.
//!
//! Integrals over the bar use the trapezoidal weights of the real particles
//! ([`crate::particles::BarParticles::quadrature_weights`]).

/// Relative L2 error of the velocity, eq. 35:
/// ||v_exact - v_h||_L2 / ||v_exact||_L2 with ||v||_L2 = sqrt(int v^2 dx).
///
/// `None` where the exact field vanishes, so the relative error is undefined.
pub fn relative_l2(exact: &[f64], approx: &[f64], weights: &[f64]) -> Option<f64> {
    let (mut err, mut norm) = (0.0, 0.0);
    for ((e, a), w) in exact.iter().zip(approx).zip(weights) {
        err += w * (e - a) * (e - a);
        norm += w * e * e;
    }
    (norm > 0.0).then(|| (err / norm).sqrt())
}

/// Relative energy-norm error of the stress, eq. 36:
/// ||sigma_exact - sigma_h||_E / ||sigma_exact||_E with
/// ||sigma||_E = sqrt(int sigma eps dx) and eps = sigma / E for the elastic bar.
///
/// For a uniform modulus E cancels and this is the relative L2 error of the
/// stress. `None` where the exact stress vanishes.
pub fn relative_energy(exact: &[f64], approx: &[f64], weights: &[f64]) -> Option<f64> {
    relative_l2(exact, approx, weights)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_l2_of_a_uniform_offset_is_its_ratio() {
        let w = [0.5, 1.0, 1.0, 0.5];
        let exact = [2.0; 4];
        let approx = [2.2; 4];
        assert!((relative_l2(&exact, &approx, &w).unwrap() - 0.1).abs() < 1e-14);
        assert_eq!(relative_l2(&exact, &exact, &w), Some(0.0));
        assert_eq!(relative_l2(&[0.0; 4], &approx, &w), None);
    }
}
