//! Particle sets: positions and volumes (the m_J / rho_J of eq. 26).

/// A set of particles in `D` dimensions: positions and the volumes
/// Omega_J = m_J / rho_J that weight each particle in the SPH sums (eq. 26).
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleSet<const D: usize> {
    /// Particle positions (m).
    pub positions: Vec<[f64; D]>,
    /// Particle volumes Omega_J (m^D).
    pub volumes: Vec<f64>,
}

impl<const D: usize> ParticleSet<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the set holds no particle.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// A regular lattice of `counts[a]` particles along each axis a, spaced by
    /// `spacing`, starting at `origin`; each particle has the volume spacing^D.
    pub fn lattice(origin: [f64; D], spacing: f64, counts: [usize; D]) -> Self {
        let total: usize = counts.iter().product();
        let mut positions = Vec::with_capacity(total);
        for flat in 0..total {
            let mut rest = flat;
            let mut x = origin;
            for (a, &count) in counts.iter().enumerate() {
                x[a] += (rest % count) as f64 * spacing;
                rest /= count;
            }
            positions.push(x);
        }
        let volumes = vec![spacing.powi(D as i32); total];
        Self { positions, volumes }
    }
}

/// The two interleaved particle sets of a 1D bar (paper, section 3.3, Fig. 1).
#[derive(Debug, Clone, PartialEq)]
pub struct BarParticles {
    /// Real-particle spacing dx = L / (N - 1) (m).
    pub dx: f64,
    /// N real particles at x_i = i dx, each of volume dx. The end particles carry
    /// the full dx too: with half a volume there, the Shepard interpolation at the
    /// first virtual particle would lean towards the interior and the scheme would
    /// lose its exactness at C = 1 (see docs/theory.md). Integrals over the bar use
    /// the trapezoidal weights of [`BarParticles::quadrature_weights`] instead.
    pub real: ParticleSet<1>,
    /// N - 1 virtual particles at the midpoints x_{i+1/2}, each of volume dx.
    pub virtual_: ParticleSet<1>,
}

impl BarParticles {
    /// Real and virtual particles of a bar of `length` with `real_count >= 2` real particles.
    pub fn new(length: f64, real_count: usize) -> Self {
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
        Self { dx, real, virtual_ }
    }

    /// Trapezoidal quadrature weights over the real particles: dx/2 at both ends,
    /// dx elsewhere; they add up to the length of the bar.
    pub fn quadrature_weights(&self) -> Vec<f64> {
        let n = self.real.len();
        (0..n)
            .map(|i| {
                if i == 0 || i + 1 == n {
                    0.5 * self.dx
                } else {
                    self.dx
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bar_interleaves_virtual_particles_at_midpoints() {
        let bar = BarParticles::new(2.0, 201);
        assert_eq!(bar.real.len(), 201);
        assert_eq!(bar.virtual_.len(), 200);
        assert_eq!(bar.real.positions[200][0], 2.0);
        assert!((bar.dx - 0.01).abs() < 1e-17);
        for (i, p) in bar.virtual_.positions.iter().enumerate() {
            let mid = 0.5 * (bar.real.positions[i][0] + bar.real.positions[i + 1][0]);
            assert!((p[0] - mid).abs() < 1e-15);
        }
        // The virtual particles tile the bar; the quadrature weights integrate it.
        assert!((bar.virtual_.volumes.iter().sum::<f64>() - 2.0).abs() < 1e-13);
        assert!((bar.quadrature_weights().iter().sum::<f64>() - 2.0).abs() < 1e-13);
    }

    #[test]
    fn lattice_enumerates_every_site_once() {
        let set = ParticleSet::<3>::lattice([1.0, 2.0, 3.0], 0.5, [2, 3, 4]);
        assert_eq!(set.len(), 24);
        assert_eq!(set.positions[0], [1.0, 2.0, 3.0]);
        assert_eq!(set.positions[23], [1.5, 3.0, 4.5]);
        assert!(set.volumes.iter().all(|&v| v == 0.125));
    }
}
