//! Particle sets and the bodies made of them: positions and volumes (the
//! m_J / ρ_J of eq. 26), two interleaved sets per body, laid out by
//! [`crate::geometry::Lattice`].

/// A set of particles in `D` dimensions: positions and the volumes
/// Ω_J = m_J / ρ_J that weight each particle in the SPH sums (eq. 26).
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleSet<const D: usize> {
    /// Particle positions (m).
    pub positions: Vec<[f64; D]>,
    /// Particle volumes Ω_J (m^D).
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

    /// The index of the particle nearest to `p` (the lowest on a tie; 0 for
    /// an empty set).
    pub fn nearest(&self, p: [f64; D]) -> usize {
        let distance = |q: &[f64; D]| (0..D).map(|a| (q[a] - p[a]).powi(2)).sum::<f64>();
        let mut best = 0;
        for (i, q) in self.positions.iter().enumerate() {
            if distance(q) < distance(&self.positions[best]) {
                best = i;
            }
        }
        best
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

/// A body: the real particles, which carry the state, and the virtual ones,
/// interleaved with them, where the first step of the Taylor scheme is taken
/// (paper, section 3.3, Fig. 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Body<const D: usize> {
    /// The real particles.
    pub real: ParticleSet<D>,
    /// The virtual particles.
    pub virtual_: ParticleSet<D>,
    /// The spacing of the real particles (m): dx, the smallest along any axis.
    pub spacing: f64,
    /// Quadrature weights of the real particles: integrals over the body are
    /// sum_i w_i f_i (m^D, per unit of the dimensions left out).
    pub weights: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_enumerates_every_site_once() {
        let set = ParticleSet::<3>::lattice([1.0, 2.0, 3.0], 0.5, [2, 3, 4]);
        assert_eq!(set.len(), 24);
        assert_eq!(set.positions[0], [1.0, 2.0, 3.0]);
        assert_eq!(set.positions[23], [1.5, 3.0, 4.5]);
        assert!(set.volumes.iter().all(|&v| v == 0.125));
    }
}
