//! The lattice of a body of D dimensions: real particles at the sites of a
//! box, virtual ones at the centres of its cells, less the cells that
//! cut-outs remove (a hole, a notch).
//!
//! A cut-out removes the cells whose centres lie inside it, and the real
//! particles left without a cell. The body is the union of the cells it
//! keeps, so its faces, outer and inner, run along cell sides: a circle's is
//! a staircase. Every real particle that lacks the cells on one side is a
//! boundary particle of that side: on the box's face there, or on a face of a
//! hole (`../shared/design/2d.md`).

use super::{Face, Shape, Side};
use crate::particles::{Body, ParticleSet};

/// A site the cut-outs leave joined to the body by cells that meet at an
/// edge or a corner only (in 2D: two diagonal cells), where no gradient can
/// be taken: its position (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pinch<const D: usize>(pub [f64; D]);

/// The lattice of a body: which sites and cells it keeps, and the numbering
/// of its particles.
#[derive(Debug, Clone, PartialEq)]
pub struct Lattice<const D: usize> {
    /// Real sites along each axis.
    pub counts: [usize; D],
    /// The spacing along each axis (m).
    pub spacing: [f64; D],
    /// The real particle at each site (flat index: the first axis fastest),
    /// if the body keeps it.
    pub site_particle: Vec<Option<usize>>,
    /// The site of each real particle.
    pub sites: Vec<[usize; D]>,
    /// For each real particle, the cells around it that the body keeps
    /// ([`super::cells_on`]'s bits: `2^D` of them).
    pub around: Vec<u8>,
    /// Whether the body keeps each cell (flat index over the cells).
    kept: Vec<bool>,
}

/// The cells of a lattice, each by the real particles at its `2^D` corners
/// ([`Lattice::cells`]), in one array: a 3D body's cost 64 bytes each, where
/// one array per cell cost about 100.
#[derive(Debug, Clone, PartialEq)]
pub struct Cells {
    corners: Vec<usize>,
    per_cell: usize,
}

impl Cells {
    /// How many cells.
    pub fn len(&self) -> usize {
        self.corners.len() / self.per_cell
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.corners.is_empty()
    }

    /// The corners of each cell, in order.
    pub fn iter(&self) -> std::slice::ChunksExact<'_, usize> {
        self.corners.chunks_exact(self.per_cell)
    }
}

impl<'a> IntoIterator for &'a Cells {
    type Item = &'a [usize];
    type IntoIter = std::slice::ChunksExact<'a, usize>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl std::ops::Index<usize> for Cells {
    type Output = [usize];

    /// The corners of cell `c`.
    fn index(&self, c: usize) -> &[usize] {
        &self.corners[c * self.per_cell..][..self.per_cell]
    }
}

/// The flat index of `index` in a grid of `counts` (the first axis fastest).
fn flat<const D: usize>(index: [usize; D], counts: [usize; D]) -> usize {
    (0..D).rev().fold(0, |f, a| f * counts[a] + index[a])
}

/// The index in a grid of `counts` of the flat index `f`.
fn unflat<const D: usize>(mut f: usize, counts: [usize; D]) -> [usize; D] {
    std::array::from_fn(|a| {
        let i = f % counts[a];
        f /= counts[a];
        i
    })
}

/// Whether the cells `around` (bits over the `2^d` cells of a site) are one
/// piece through shared faces: cells k and k ^ 2^a share a face.
fn face_connected(around: u8, d: usize) -> bool {
    let mut reached = around & around.wrapping_neg();
    loop {
        let grown = (0..8)
            .filter(|k| reached >> k & 1 == 1)
            .fold(reached, |bits, k| {
                (0..d).fold(bits, |bits, a| bits | (1 << (k ^ (1 << a))) & around)
            });
        if grown == reached {
            return reached == around;
        }
        reached = grown;
    }
}

impl<const D: usize> Body<D> {
    /// The box with `counts` sites along each axis and nothing removed
    /// ([`Body::lattice`]).
    pub fn block(size: [f64; D], counts: [usize; D]) -> Self {
        Self::lattice(size, counts, &[])
            .map(|(body, _)| body)
            .expect("a whole box has no pinch")
    }

    /// The box [0, L_1] x ... x [0, L_D] with `counts` >= 2 real sites along
    /// each axis, less the cells whose centres lie in a cut-out and the sites
    /// left without a cell:
    ///
    /// - real particles at (i dx, j dy, ...), dx = L_x / (n_x - 1) (the last
    ///   at L exactly), numbered with the first axis fastest over the sites
    ///   kept, each of volume dx dy ... (faces carry full volumes, as the ends
    ///   of the bar do);
    /// - virtual particles at the centres of the cells kept, numbered alike,
    ///   each of the same volume;
    /// - quadrature weights: 1/2^D of the volume per cell kept around the
    ///   particle (the product trapezoidal rule on a box).
    ///
    /// `spacing` is the smallest of the spacings. Refused: cut-outs that leave
    /// a site joined by cells that meet at an edge or a corner only.
    pub fn lattice(
        size: [f64; D],
        counts: [usize; D],
        cutouts: &[Shape<D>],
    ) -> Result<(Self, Lattice<D>), Pinch<D>> {
        assert!(
            counts.iter().all(|&n| n >= 2),
            "a box needs two particles along each axis"
        );
        let spacing: [f64; D] = std::array::from_fn(|a| size[a] / (counts[a] - 1) as f64);
        let cell_counts = counts.map(|n| n - 1);
        let centre = |c: [usize; D]| std::array::from_fn(|a| (c[a] as f64 + 0.5) * spacing[a]);
        let cells: usize = cell_counts.iter().product();
        let kept: Vec<bool> = (0..cells)
            .map(|c| {
                let p = centre(unflat(c, cell_counts));
                !cutouts.iter().any(|cut| cut.contains(p))
            })
            .collect();
        let sites: usize = counts.iter().product();
        let at = |k: usize, a: usize| {
            if k == counts[a] - 1 {
                size[a]
            } else {
                k as f64 * spacing[a]
            }
        };
        let mut lattice = Lattice {
            counts,
            spacing,
            site_particle: vec![None; sites],
            sites: Vec::with_capacity(sites),
            around: Vec::with_capacity(sites),
            kept,
        };
        let mut real = Vec::with_capacity(sites);
        let mut weights = Vec::with_capacity(sites);
        for s in 0..sites {
            let site = unflat(s, counts);
            let around = lattice.cells_around(site);
            if around == 0 {
                continue;
            }
            let position: [f64; D] = std::array::from_fn(|a| at(site[a], a));
            if !face_connected(around, D) {
                return Err(Pinch(position));
            }
            lattice.site_particle[s] = Some(real.len());
            lattice.sites.push(site);
            lattice.around.push(around);
            real.push(position);
            let share = f64::from(around.count_ones()) / f64::from(1u32 << D);
            weights.push(spacing.iter().fold(share, |w, d| w * d));
        }
        let virtual_: Vec<[f64; D]> = (0..cells)
            .filter(|&c| lattice.kept[c])
            .map(|c| centre(unflat(c, cell_counts)))
            .collect();
        let volume: f64 = spacing.iter().product();
        let (nr, nv) = (real.len(), virtual_.len());
        let body = Self {
            real: ParticleSet {
                positions: real,
                volumes: vec![volume; nr],
            },
            virtual_: ParticleSet {
                positions: virtual_,
                volumes: vec![volume; nv],
            },
            spacing: spacing.iter().fold(f64::INFINITY, |m, &d| m.min(d)),
            weights,
        };
        Ok((body, lattice))
    }
}

impl Body<1> {
    /// The bar of `length` with `real_count >= 2` real particles: the box of
    /// one dimension, N real particles at x_i = i dx and N - 1 virtual ones at
    /// the midpoints (paper, section 3.3, Fig. 1). The end particles carry the
    /// full dx: with half a volume there, the Shepard interpolation at the
    /// first virtual particle would lean towards the interior and the scheme
    /// would lose its exactness at C = 1 (docs/theory.md); integrals over the
    /// bar use the trapezoidal weights instead.
    pub fn bar(length: f64, real_count: usize) -> Self {
        Self::block([length], [real_count])
    }
}

impl<const D: usize> Lattice<D> {
    /// The cells a real site has around it that the body keeps, as bits.
    fn cells_around(&self, site: [usize; D]) -> u8 {
        let cell_counts = self.counts.map(|n| n - 1);
        (0..1usize << D).fold(0u8, |bits, k| {
            let mut cell = [0; D];
            for a in 0..D {
                let index = site[a] + (k >> a & 1);
                if index == 0 || index > cell_counts[a] {
                    return bits;
                }
                cell[a] = index - 1;
            }
            if self.kept[flat(cell, cell_counts)] {
                bits | 1 << k
            } else {
                bits
            }
        })
    }

    /// The real particle at `site`, if the body keeps it.
    pub fn particle_at(&self, site: [usize; D]) -> Option<usize> {
        self.site_particle[flat(site, self.counts)]
    }

    /// Whether `site` lies on the box's face `face`.
    pub fn on_face(&self, site: [usize; D], face: Face) -> bool {
        match face.side {
            Side::Low => site[face.axis] == 0,
            Side::High => site[face.axis] == self.counts[face.axis] - 1,
        }
    }

    /// The cells the body keeps, each by the real particles at its `2^D`
    /// corners, corner k at the offset of k's bits (bit a: +1 along axis a),
    /// in the order of the virtual particles.
    pub fn cells(&self) -> Cells {
        let cell_counts = self.counts.map(|n| n - 1);
        let per_cell = 1usize << D;
        let mut corners = Vec::with_capacity(self.kept.iter().filter(|&&k| k).count() * per_cell);
        for c in (0..self.kept.len()).filter(|&c| self.kept[c]) {
            let cell = unflat(c, cell_counts);
            corners.extend((0..per_cell).map(|k| {
                let site = std::array::from_fn(|a| cell[a] + (k >> a & 1));
                self.particle_at(site)
                    .expect("a kept cell keeps its corners")
            }));
        }
        Cells { corners, per_cell }
    }

    /// The real particles with one cell of the `2^D` around them: the convex
    /// corners of the box and of the cut-outs' staircases (none in 1D, where a
    /// bar's ends are faces).
    pub fn corners(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.around.len()).filter(|&i| D > 1 && self.around[i].count_ones() == 1)
    }

    /// Whether real particle `i` lacks a cell on some side (a boundary
    /// particle).
    pub fn on_boundary(&self, i: usize) -> bool {
        self.around[i].count_ones() < 1 << D
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{cells_on, Face};

    #[test]
    fn a_box_puts_virtual_particles_at_the_cell_centres() {
        let body = Body::block([1.0, 0.5], [11, 6]);
        assert_eq!((body.real.len(), body.virtual_.len()), (66, 50));
        assert_eq!(body.real.positions[65], [1.0, 0.5]);
        assert!((body.spacing - 0.1).abs() < 1e-16);
        let centre = body.virtual_.positions[10 + 3];
        assert!((centre[0] - 0.35).abs() < 1e-15 && (centre[1] - 0.15).abs() < 1e-15);
        // The cells tile the box; the weights integrate it.
        assert!((body.virtual_.volumes.iter().sum::<f64>() - 0.5).abs() < 1e-14);
        assert!((body.weights.iter().sum::<f64>() - 0.5).abs() < 1e-14);
        let (_, lattice) = Body::lattice([1.0, 0.5], [11, 6], &[]).unwrap();
        assert_eq!(lattice.cells()[0], [0, 1, 11, 12]);
        assert_eq!(lattice.corners().collect::<Vec<_>>(), [0, 10, 55, 65]);
    }

    #[test]
    fn a_bar_interleaves_virtual_particles_at_midpoints() {
        let bar = Body::bar(2.0, 201);
        assert_eq!((bar.real.len(), bar.virtual_.len()), (201, 200));
        assert_eq!(bar.real.positions[200][0], 2.0);
        assert!((bar.spacing - 0.01).abs() < 1e-17);
        for (i, p) in bar.virtual_.positions.iter().enumerate() {
            let mid = 0.5 * (bar.real.positions[i][0] + bar.real.positions[i + 1][0]);
            assert!((p[0] - mid).abs() < 1e-15);
        }
        assert_eq!((bar.weights[0], bar.weights[1]), (0.005, 0.01));
        assert!((bar.weights.iter().sum::<f64>() - 2.0).abs() < 1e-13);
    }

    /// A square of 9 by 9 sites, spacing 1, with the 2 by 2 cells about its
    /// centre removed, and a notch of two cells at the middle of its bottom.
    #[test]
    fn a_hole_and_a_notch_remove_cells_and_the_sites_left_without_one() {
        let cutouts = [
            Shape::Box([[3.0, 5.0], [3.0, 5.0]]),
            Shape::Ball {
                centre: [4.0, 0.0],
                radius: 0.75,
            },
        ];
        let (body, lattice) = Body::lattice([8.0, 8.0], [9, 9], &cutouts).unwrap();
        assert_eq!(body.virtual_.len(), 64 - 4 - 2);
        assert_eq!(body.real.len(), 81 - 2);
        assert_eq!(lattice.particle_at([4, 4]), None);
        assert_eq!(lattice.particle_at([4, 0]), None);
        assert!((body.weights.iter().sum::<f64>() - 58.0).abs() < 1e-12);
        // The hole's corner (5, 3) keeps three cells: SW, SE and NE.
        let corner = lattice.particle_at([5, 3]).unwrap();
        assert_eq!(lattice.around[corner], 1 | 2 | 8);
        // The notch's corner (3, 0) keeps one: north-west.
        let notch = lattice.particle_at([3, 0]).unwrap();
        assert_eq!(lattice.around[notch], 4);
        assert!(lattice.on_face([3, 0], Face::named("bottom", 2).unwrap()));
        assert_eq!(lattice.around[notch] & cells_on(2, 0, Side::High), 0);
    }

    #[test]
    fn a_site_joined_by_cells_that_meet_at_a_corner_only_is_refused() {
        let cutouts = [
            Shape::Box([[0.0, 2.0], [2.0, 4.0]]),
            Shape::Box([[2.0, 4.0], [0.0, 2.0]]),
        ];
        assert_eq!(
            Body::lattice([4.0, 4.0], [5, 5], &cutouts).unwrap_err(),
            Pinch([2.0, 2.0])
        );
        // In 3D, two cells that share an edge only.
        let cutouts = [
            Shape::Box([[0.0, 1.0], [0.0, 1.0], [0.0, 2.0]]),
            Shape::Box([[1.0, 2.0], [1.0, 2.0], [0.0, 2.0]]),
            Shape::Box([[0.0, 2.0], [0.0, 2.0], [0.0, 1.0]]),
        ];
        assert!(Body::lattice([2.0; 3], [3; 3], &cutouts).is_err());
        assert!(face_connected(0b1011, 2) && !face_connected(0b1001, 2));
    }
}
