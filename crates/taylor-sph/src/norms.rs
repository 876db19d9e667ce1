//! Relative error norms of the paper, eq. 35 and 36, over the real particles.
//!
//! Integrals over the body use the quadrature weights of its real particles
//! ([`crate::particles::Body::weights`]).

/// Relative L2 error of a field of one or more components, eq. 35:
/// ||u_exact - u_h||_L2 / ||u_exact||_L2 with ||u||_L2 = sqrt(int |u|^2 dx),
/// `exact[c]` and `approx[c]` the values of component c at every point.
///
/// `None` where the exact field vanishes, so the relative error is undefined.
pub fn relative_l2<E: AsRef<[f64]>, A: AsRef<[f64]>>(
    exact: &[E],
    approx: &[A],
    weights: &[f64],
) -> Option<f64> {
    let (mut err, mut norm) = (0.0, 0.0);
    for (i, w) in weights.iter().enumerate() {
        for (e, a) in exact.iter().zip(approx) {
            let (e, a) = (e.as_ref()[i], a.as_ref()[i]);
            err += w * (e - a) * (e - a);
            norm += w * e * e;
        }
    }
    (norm > 0.0).then(|| (err / norm).sqrt())
}

/// Relative energy-norm error of the stress, eq. 36:
/// ||σ_exact - σ_h||_E / ||σ_exact||_E with ||σ||_E = sqrt(int σ ε dx) and
/// ε = σ / E for the elastic bar.
///
/// For a uniform modulus E cancels and this is the relative L2 error of the
/// stress. On a body it is the relative L2 error of the stress components
/// together, unweighted by the compliance. `None` where the exact stress
/// vanishes.
pub fn relative_energy<E: AsRef<[f64]>, A: AsRef<[f64]>>(
    exact: &[E],
    approx: &[A],
    weights: &[f64],
) -> Option<f64> {
    relative_l2(exact, approx, weights)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_l2_of_a_uniform_offset_is_its_ratio() {
        let w = [0.5, 1.0, 1.0, 0.5];
        let exact = [[2.0; 4]];
        let approx = [[2.2; 4]];
        assert!((relative_l2(&exact, &approx, &w).unwrap() - 0.1).abs() < 1e-14);
        assert_eq!(relative_l2(&exact, &exact, &w), Some(0.0));
        assert_eq!(relative_l2(&[[0.0; 4]], &approx, &w), None);
        // Two components: the norm of the vector field.
        let (e2, a2) = ([[3.0; 4], [4.0; 4]], [[3.0; 4], [4.5; 4]]);
        assert!((relative_l2(&e2, &a2, &w).unwrap() - 0.1).abs() < 1e-14);
    }
}
