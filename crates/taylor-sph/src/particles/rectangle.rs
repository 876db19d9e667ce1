//! The two interleaved particle sets of a rectangle in plane strain: real
//! particles on a lattice, virtual ones at the centres of its cells
//! (`../shared/design/2d.md`, "Particles and stencils").

use super::{Body, ParticleSet};
use crate::boundary::{Edge, EdgeParticles};

impl Body<2> {
    /// The rectangle [0, Lx] x [0, Ly] with `counts` = [nx, ny] >= 2 real
    /// particles along each axis:
    ///
    /// - real particles at (i dx, j dy), dx = Lx / (nx - 1), dy = Ly / (ny - 1),
    ///   numbered i + nx j, each of volume dx dy (the edges carry full volumes,
    ///   as the ends of the bar do: [`Body::bar`]);
    /// - virtual particles at the cell centres ((i + 1/2) dx, (j + 1/2) dy),
    ///   numbered i + (nx - 1) j, each of volume dx dy;
    /// - quadrature weights of the product trapezoidal rule: dx dy inside, half
    ///   on an edge, a quarter at a corner.
    ///
    /// `spacing` is min(dx, dy).
    pub fn rectangle([lx, ly]: [f64; 2], [nx, ny]: [usize; 2]) -> Self {
        assert!(
            nx >= 2 && ny >= 2,
            "a rectangle needs two particles along each axis"
        );
        let (dx, dy) = (lx / (nx - 1) as f64, ly / (ny - 1) as f64);
        let at = |k: usize, n: usize, d: f64, l: f64| if k == n - 1 { l } else { k as f64 * d };
        let mut real = Vec::with_capacity(nx * ny);
        let mut weights = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                real.push([at(i, nx, dx, lx), at(j, ny, dy, ly)]);
                let half = |k: usize, n: usize| if k == 0 || k == n - 1 { 0.5 } else { 1.0 };
                weights.push(half(i, nx) * half(j, ny) * dx * dy);
            }
        }
        let mut virtual_ = Vec::with_capacity((nx - 1) * (ny - 1));
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                virtual_.push([(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy]);
            }
        }
        let (nr, nv) = (real.len(), virtual_.len());
        Self {
            real: ParticleSet {
                positions: real,
                volumes: vec![dx * dy; nr],
            },
            virtual_: ParticleSet {
                positions: virtual_,
                volumes: vec![dx * dy; nv],
            },
            spacing: dx.min(dy),
            weights,
        }
    }
}

/// The real particles along each edge of a rectangle of `counts` particles
/// and `size`, in increasing order along the edge.
pub fn rectangle_edges(
    [lx, ly]: [f64; 2],
    [nx, ny]: [usize; 2],
    body: &Body<2>,
) -> Vec<EdgeParticles> {
    let along = |edge: Edge, indices: Vec<usize>| {
        let axis = 1 - edge.axis();
        EdgeParticles {
            edge,
            length: if axis == 0 { lx } else { ly },
            particles: indices
                .into_iter()
                .map(|i| (i, body.real.positions[i][axis]))
                .collect(),
        }
    };
    Edge::ALL
        .into_iter()
        .map(|edge| {
            let indices = match edge {
                Edge::Left => (0..ny).map(|j| j * nx).collect(),
                Edge::Right => (0..ny).map(|j| j * nx + nx - 1).collect(),
                Edge::Bottom => (0..nx).collect(),
                Edge::Top => (0..nx).map(|i| (ny - 1) * nx + i).collect(),
            };
            along(edge, indices)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_puts_virtual_particles_at_the_cell_centres() {
        let body = Body::rectangle([1.0, 0.5], [11, 6]);
        assert_eq!((body.real.len(), body.virtual_.len()), (66, 50));
        assert_eq!(body.real.positions[65], [1.0, 0.5]);
        assert!((body.spacing - 0.1).abs() < 1e-16);
        let centre = body.virtual_.positions[10 + 3];
        assert!((centre[0] - 0.35).abs() < 1e-15 && (centre[1] - 0.15).abs() < 1e-15);
        // The cells tile the rectangle; the weights integrate it.
        assert!((body.virtual_.volumes.iter().sum::<f64>() - 0.5).abs() < 1e-14);
        assert!((body.weights.iter().sum::<f64>() - 0.5).abs() < 1e-14);
    }

    #[test]
    fn each_edge_lists_its_particles_in_order() {
        let body = Body::rectangle([1.0, 0.5], [11, 6]);
        let edges = rectangle_edges([1.0, 0.5], [11, 6], &body);
        let top = edges.iter().find(|e| e.edge == Edge::Top).expect("top");
        assert_eq!(top.particles.len(), 11);
        assert_eq!(top.particles[0], (55, 0.0));
        assert_eq!(top.particles[10], (65, 1.0));
        let right = edges.iter().find(|e| e.edge == Edge::Right).expect("right");
        assert_eq!(right.particles[5], (65, 0.5));
    }
}
