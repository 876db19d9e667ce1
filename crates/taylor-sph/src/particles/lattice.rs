//! The two interleaved particle sets of a body in plane strain: real
//! particles on the lattice of a rectangle, virtual ones at the centres of its
//! cells (`../shared/design/2d.md`, "Particles and stencils"), with cut-outs
//! (a hole, a notch) removed.
//!
//! A cut-out removes the cells whose centres lie inside it, and the real
//! particles left without a cell. The body is the union of the cells it
//! keeps, so its edges, outer and inner, run along cell sides: a circle's is
//! a staircase. Every real particle that lacks the cells on one side is a
//! boundary particle of that side: on the rectangle's edge there, or on a
//! face of a hole (`../shared/design/2d.md`: "every real particle that lacks
//! a cell on some side is a boundary particle").

use super::{Body, ParticleSet};
use crate::boundary::{Edge, EdgeParticles};
use serde::{Deserialize, Serialize};

/// A shape removed from a body's lattice (the key `[[body.remove]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Cutout {
    /// The rectangle [x0, x1] x [y0, y1] (m).
    Rectangle {
        /// From, to along x (m).
        x: [f64; 2],
        /// From, to along y (m).
        y: [f64; 2],
    },
    /// The disc of `radius` (m) about `centre` (m).
    Circle {
        /// Its centre (m).
        centre: [f64; 2],
        /// Its radius (m).
        radius: f64,
    },
}

impl Cutout {
    /// Whether `p` lies inside the shape (its boundary included).
    pub fn contains(&self, [x, y]: [f64; 2]) -> bool {
        match self {
            Cutout::Rectangle {
                x: [x0, x1],
                y: [y0, y1],
            } => (*x0..=*x1).contains(&x) && (*y0..=*y1).contains(&y),
            Cutout::Circle { centre, radius } => (x - centre[0]).hypot(y - centre[1]) <= *radius,
        }
    }
}

/// The sides of a real particle's site, as bits: which of its four cells
/// (south-west, south-east, north-west, north-east) the body keeps.
const SW: u8 = 1;
const SE: u8 = 2;
const NW: u8 = 4;
const NE: u8 = 8;

/// The cells on the side of a site that `edge` names: the cells a particle
/// on that edge lacks.
fn side(edge: Edge) -> u8 {
    match edge {
        Edge::Left => SW | NW,
        Edge::Right => SE | NE,
        Edge::Bottom => SW | SE,
        Edge::Top => NW | NE,
    }
}

/// The lattice of a body: which sites and cells it keeps, and the numbering
/// of its particles.
#[derive(Debug, Clone, PartialEq)]
pub struct Lattice {
    /// Real sites along x and y, nx and ny.
    pub counts: [usize; 2],
    /// dx, dy (m).
    pub spacing: [f64; 2],
    /// The real particle at each site i + nx j, if the body keeps it.
    pub site_particle: Vec<Option<usize>>,
    /// The site (i, j) of each real particle.
    pub sites: Vec<[usize; 2]>,
    /// For each real particle, the cells around it that the body keeps
    /// (bits SW = 1, SE = 2, NW = 4, NE = 8).
    pub around: Vec<u8>,
    /// For each virtual particle, the real particles at its corners,
    /// counter-clockwise from the lower left.
    pub cells: Vec<[usize; 4]>,
}

/// A site the cut-outs leave joined to the body by two diagonal cells only,
/// where no gradient can be taken: its position (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pinch(pub [f64; 2]);

/// The real particles on the faces of the holes that look one way: those
/// that lack the cells on the side of `like` without being on the
/// rectangle's edge there, with the length of the face each represents (m).
#[derive(Debug, Clone, PartialEq)]
pub struct HoleFaces {
    /// The edge of the rectangle these faces look like (`Edge::Left`: the
    /// body lies at larger x, the outward normal is -x).
    pub like: Edge,
    /// The particles.
    pub particles: Vec<usize>,
    /// The length of the face at each (m): half a spacing per cell of the
    /// body beside it.
    pub lengths: Vec<f64>,
}

impl Body<2> {
    /// The rectangle [0, Lx] x [0, Ly] with `counts` = [nx, ny] >= 2 real
    /// particles along each axis ([`Body::lattice`] with nothing removed).
    pub fn rectangle(size: [f64; 2], counts: [usize; 2]) -> Self {
        Self::lattice(size, counts, &[])
            .map(|(body, _)| body)
            .expect("a whole rectangle has no pinch")
    }

    /// The rectangle [0, Lx] x [0, Ly] with `counts` = [nx, ny] >= 2 real
    /// sites along each axis, less the cells whose centres lie in a cut-out
    /// and the sites left without a cell:
    ///
    /// - real particles at (i dx, j dy), dx = Lx / (nx - 1), dy = Ly / (ny - 1),
    ///   numbered in the order of i + nx j over the sites kept, each of volume
    ///   dx dy (the edges carry full volumes, as the ends of the bar do:
    ///   [`Body::bar`]);
    /// - virtual particles at the centres ((i + 1/2) dx, (j + 1/2) dy) of the
    ///   cells kept, numbered in the order of i + (nx - 1) j, each of volume
    ///   dx dy;
    /// - quadrature weights: a quarter of dx dy per cell kept around the
    ///   particle (the product trapezoidal rule on a rectangle: dx dy inside,
    ///   half on an edge, a quarter at a corner).
    ///
    /// `spacing` is min(dx, dy). Refused: cut-outs that leave a site joined by
    /// two diagonal cells only.
    pub fn lattice(
        [lx, ly]: [f64; 2],
        [nx, ny]: [usize; 2],
        cutouts: &[Cutout],
    ) -> Result<(Self, Lattice), Pinch> {
        assert!(
            nx >= 2 && ny >= 2,
            "a rectangle needs two particles along each axis"
        );
        let (dx, dy) = (lx / (nx - 1) as f64, ly / (ny - 1) as f64);
        let centre = |i: usize, j: usize| [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy];
        let kept_cell: Vec<bool> = (0..(nx - 1) * (ny - 1))
            .map(|c| {
                let p = centre(c % (nx - 1), c / (nx - 1));
                !cutouts.iter().any(|cut| cut.contains(p))
            })
            .collect();
        let cell = |i: isize, j: isize| {
            (0..(nx - 1) as isize).contains(&i)
                && (0..(ny - 1) as isize).contains(&j)
                && kept_cell[i as usize + (nx - 1) * j as usize]
        };
        let at = |k: usize, n: usize, d: f64, l: f64| if k == n - 1 { l } else { k as f64 * d };
        let mut lattice = Lattice {
            counts: [nx, ny],
            spacing: [dx, dy],
            site_particle: vec![None; nx * ny],
            sites: Vec::new(),
            around: Vec::new(),
            cells: Vec::new(),
        };
        let mut real = Vec::with_capacity(nx * ny);
        let mut weights = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let (si, sj) = (i as isize, j as isize);
                let around = [
                    (SW, cell(si - 1, sj - 1)),
                    (SE, cell(si, sj - 1)),
                    (NW, cell(si - 1, sj)),
                    (NE, cell(si, sj)),
                ]
                .iter()
                .fold(
                    0u8,
                    |bits, &(bit, kept)| if kept { bits | bit } else { bits },
                );
                if around == 0 {
                    continue;
                }
                let position = [at(i, nx, dx, lx), at(j, ny, dy, ly)];
                if around == SW | NE || around == SE | NW {
                    return Err(Pinch(position));
                }
                lattice.site_particle[i + nx * j] = Some(real.len());
                lattice.sites.push([i, j]);
                lattice.around.push(around);
                real.push(position);
                weights.push(f64::from(around.count_ones()) / 4.0 * dx * dy);
            }
        }
        let mut virtual_ = Vec::with_capacity((nx - 1) * (ny - 1));
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                if !kept_cell[i + (nx - 1) * j] {
                    continue;
                }
                let corner = |a: usize, b: usize| {
                    lattice.site_particle[a + nx * b].expect("a kept cell keeps its corners")
                };
                lattice.cells.push([
                    corner(i, j),
                    corner(i + 1, j),
                    corner(i + 1, j + 1),
                    corner(i, j + 1),
                ]);
                virtual_.push(centre(i, j));
            }
        }
        let (nr, nv) = (real.len(), virtual_.len());
        let body = Self {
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
        };
        Ok((body, lattice))
    }
}

impl Lattice {
    /// Whether site (i, j) lies on the rectangle's edge `edge`.
    fn on_edge(&self, [i, j]: [usize; 2], edge: Edge) -> bool {
        let [nx, ny] = self.counts;
        match edge {
            Edge::Left => i == 0,
            Edge::Right => i == nx - 1,
            Edge::Bottom => j == 0,
            Edge::Top => j == ny - 1,
        }
    }

    /// The real particles along each edge of the rectangle, in increasing
    /// order along it, with whether the body goes on before and after each
    /// (a notch interrupts an edge).
    pub fn edges(&self, size: [f64; 2], body: &Body<2>) -> Vec<EdgeParticles> {
        Edge::ALL
            .into_iter()
            .map(|edge| {
                let axis = 1 - edge.axis();
                // The cells that carry the edge on either side of a particle
                // along it: the inward cells before and after.
                let inward = !side(edge) & 0xF;
                let (before, after) = if axis == 0 {
                    (inward & (SW | NW), inward & (SE | NE))
                } else {
                    (inward & (SW | SE), inward & (NW | NE))
                };
                let mut particles = Vec::new();
                let mut reaches = Vec::new();
                for (k, &site) in self.sites.iter().enumerate() {
                    if self.on_edge(site, edge) {
                        particles.push((k, body.real.positions[k][axis]));
                        let around = self.around[k];
                        reaches.push([around & before != 0, around & after != 0]);
                    }
                }
                EdgeParticles {
                    edge,
                    length: size[axis],
                    particles,
                    reaches,
                }
            })
            .collect()
    }

    /// The faces of the holes, one set per way they look (those that have
    /// particles).
    pub fn hole_faces(&self) -> Vec<HoleFaces> {
        Edge::ALL
            .into_iter()
            .filter_map(|like| {
                let along = self.spacing[1 - like.axis()];
                let (particles, lengths): (Vec<usize>, Vec<f64>) = (0..self.sites.len())
                    .filter(|&k| {
                        self.around[k] & side(like) == 0 && !self.on_edge(self.sites[k], like)
                    })
                    .map(|k| (k, f64::from(self.around[k].count_ones()) * along / 2.0))
                    .unzip();
                (!particles.is_empty()).then_some(HoleFaces {
                    like,
                    particles,
                    lengths,
                })
            })
            .collect()
    }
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
        let (body, lattice) = Body::lattice([1.0, 0.5], [11, 6], &[]).unwrap();
        let edges = lattice.edges([1.0, 0.5], &body);
        let top = edges.iter().find(|e| e.edge == Edge::Top).expect("top");
        assert_eq!(top.particles.len(), 11);
        assert_eq!(top.particles[0], (55, 0.0));
        assert_eq!(top.particles[10], (65, 1.0));
        assert_eq!(top.reaches[0], [false, true]);
        assert_eq!(top.reaches[5], [true, true]);
        let right = edges.iter().find(|e| e.edge == Edge::Right).expect("right");
        assert_eq!(right.particles[5], (65, 0.5));
        assert!(lattice.hole_faces().is_empty());
        assert_eq!(lattice.cells[0], [0, 1, 12, 11]);
    }

    /// A square of 9 by 9 sites, spacing 1, with the 2 by 2 cells about its
    /// centre removed, and a notch of two cells at the middle of its bottom.
    #[test]
    fn a_hole_and_a_notch_leave_faces_of_boundary_particles() {
        let cutouts = [
            Cutout::Rectangle {
                x: [3.0, 5.0],
                y: [3.0, 5.0],
            },
            Cutout::Circle {
                centre: [4.0, 0.0],
                radius: 0.75,
            },
        ];
        let (body, lattice) = Body::lattice([8.0, 8.0], [9, 9], &cutouts).unwrap();
        // Cells: 64 less 4 about the centre, less the 2 whose centres the
        // circle holds (at 0.707). The sites (4, 4) and (4, 0) lose every cell.
        assert_eq!(body.virtual_.len(), 64 - 4 - 2);
        assert_eq!(body.real.len(), 81 - 2);
        assert_eq!(lattice.site_particle[4 + 9 * 4], None);
        assert_eq!(lattice.site_particle[4], None);
        // The weights integrate the body: 58 cells of area 1.
        assert!((body.weights.iter().sum::<f64>() - 58.0).abs() < 1e-12);
        let faces = lattice.hole_faces();
        let find = |like: Edge| faces.iter().find(|f| f.like == like).expect("faces");
        let at = |k: usize| body.real.positions[k];
        let positions = |f: &HoleFaces| f.particles.iter().map(|&k| at(k)).collect::<Vec<_>>();
        // Faces that look left (the body at larger x): the notch's at (5, 0),
        // with one cell, and the hole's at (5, 4), with two. The hole's
        // corners keep three cells and lack no side: they take no condition.
        let left = find(Edge::Left);
        assert_eq!(positions(left), [[5.0, 0.0], [5.0, 4.0]]);
        assert_eq!(left.lengths, [0.5, 1.0]);
        assert_eq!(
            lattice.around[lattice.site_particle[5 + 9 * 3].unwrap()],
            SW | SE | NE
        );
        // Faces that look down: the notch's top and the hole's top.
        assert_eq!(positions(find(Edge::Bottom)), [[4.0, 1.0], [4.0, 5.0]]);
        // The bottom edge stops at (3, 0) and goes on at (5, 0).
        let edges = lattice.edges([8.0, 8.0], &body);
        let bottom = edges.iter().find(|e| e.edge == Edge::Bottom).unwrap();
        assert_eq!(bottom.particles.len(), 8);
        assert_eq!(bottom.reaches[3], [true, false]);
        assert_eq!(bottom.reaches[4], [false, true]);
        // The notch's corner (3, 0) is on the bottom edge and on a face that
        // looks right, with one cell.
        let corner = lattice.site_particle[3].unwrap();
        assert!(find(Edge::Right).particles.contains(&corner));
        assert_eq!(lattice.around[corner], NW);
    }

    #[test]
    fn a_site_joined_by_two_diagonal_cells_is_refused() {
        // Two squares of cells meeting at the corner (2, 2) only.
        let cutouts = [
            Cutout::Rectangle {
                x: [0.0, 2.0],
                y: [2.0, 4.0],
            },
            Cutout::Rectangle {
                x: [2.0, 4.0],
                y: [0.0, 2.0],
            },
        ];
        assert_eq!(
            Body::lattice([4.0, 4.0], [5, 5], &cutouts).unwrap_err(),
            Pinch([2.0, 2.0])
        );
    }
}
