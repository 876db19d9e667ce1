//! The two interleaved particle sets of a 1D bar (paper, section 3.3, Fig. 1).

use super::{Body, ParticleSet};

impl Body<1> {
    /// The bar of `length` with `real_count >= 2` real particles:
    ///
    /// - N real particles at x_i = i dx, dx = L / (N - 1), each of volume dx.
    ///   The end particles carry the full dx too: with half a volume there, the
    ///   Shepard interpolation at the first virtual particle would lean towards
    ///   the interior and the scheme would lose its exactness at C = 1
    ///   (docs/theory.md). Integrals over the bar use the trapezoidal weights
    ///   instead: dx/2 at both ends, dx elsewhere.
    /// - N - 1 virtual particles at the midpoints x_{i+1/2}, each of volume dx.
    pub fn bar(length: f64, real_count: usize) -> Self {
        assert!(real_count >= 2, "a bar needs at least two real particles");
        let dx = length / (real_count - 1) as f64;
        let last = real_count - 1;
        let real = ParticleSet {
            positions: (0..real_count)
                .map(|i| [if i == last { length } else { i as f64 * dx }])
                .collect(),
            volumes: vec![dx; real_count],
        };
        let virtual_ = ParticleSet {
            positions: (0..last).map(|i| [(i as f64 + 0.5) * dx]).collect(),
            volumes: vec![dx; last],
        };
        let weights = (0..real_count)
            .map(|i| if i == 0 || i == last { 0.5 * dx } else { dx })
            .collect();
        Self {
            real,
            virtual_,
            spacing: dx,
            weights,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bar_interleaves_virtual_particles_at_midpoints() {
        let bar = Body::bar(2.0, 201);
        assert_eq!(bar.real.len(), 201);
        assert_eq!(bar.virtual_.len(), 200);
        assert_eq!(bar.real.positions[200][0], 2.0);
        assert!((bar.spacing - 0.01).abs() < 1e-17);
        for (i, p) in bar.virtual_.positions.iter().enumerate() {
            let mid = 0.5 * (bar.real.positions[i][0] + bar.real.positions[i + 1][0]);
            assert!((p[0] - mid).abs() < 1e-15);
        }
        // The virtual particles tile the bar; the quadrature weights integrate it.
        assert!((bar.virtual_.volumes.iter().sum::<f64>() - 2.0).abs() < 1e-13);
        assert!((bar.weights.iter().sum::<f64>() - 2.0).abs() < 1e-13);
    }
}
