//! The boundary particles of a body: those on each face of the box, with the
//! part of the face each represents, and those on the faces of its holes.

use super::{cells_on, Face, Lattice, Side, AXES};
use crate::particles::Body;

/// Relative tolerance (of the body's size along an axis) within which a
/// particle counts as on the end of a patch.
const ON_END_TOLERANCE: f64 = 1e-9;

/// The real particles on one face of the box, in the order of their indices,
/// with the part of the face each represents.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceParticles<const D: usize> {
    /// The face.
    pub face: Face,
    /// The size of the box (m).
    pub size: [f64; D],
    /// The particles.
    pub particles: Vec<usize>,
    /// Their positions (m).
    pub positions: Vec<[f64; D]>,
    /// For each particle and axis in the face's plane, the span of the face
    /// it represents: from the midpoint to its neighbour on the low side to
    /// the midpoint to its neighbour on the high side, its own coordinate on
    /// a side where the body does not go on (an end of the face, a notch).
    pub spans: Vec<[[f64; 2]; D]>,
    /// For each particle, the cells that carry the face at it: the cells it
    /// keeps on the inward side of the face.
    pub inward: Vec<u8>,
}

/// The particles on the faces of the holes that look one way: those that
/// lack every cell on the side of `like` without being on the box's face
/// there, with the measure of the face each represents.
#[derive(Debug, Clone, PartialEq)]
pub struct Opening {
    /// The face of the box these faces look like (`left`: the body lies at
    /// larger x, the outward normal is -x).
    pub like: Face,
    /// The particles.
    pub particles: Vec<usize>,
    /// The measure of the face at each (m^(D-1)): 1/2^(D-1) of a cell's side
    /// per cell of the body beside it.
    pub measures: Vec<f64>,
}

impl Opening {
    /// Its name in messages: `holes (normal -x)`.
    pub fn key(&self) -> String {
        let sign = if self.like.outward() < 0.0 { "-" } else { "+" };
        format!("holes (normal {sign}{})", AXES[self.like.axis])
    }
}

impl<const D: usize> FaceParticles<D> {
    /// The particles within `patch` (from, to along each axis of the face's
    /// plane; the normal's not read), with the measure of the face each
    /// represents there: the part of its spans inside the patch (a particle
    /// on a patch's end has half of its own there, so that patches meeting at
    /// a particle share it). Where the cells that carry the face at a particle
    /// are not a product of sides (an L in 3D), the measure is summed cell by
    /// cell.
    pub fn within(&self, patch: &[[f64; 2]; D]) -> (Vec<usize>, Vec<f64>) {
        let axis = self.face.axis;
        let plane = || (0..D).filter(move |&b| b != axis);
        let tol = |b: usize| ON_END_TOLERANCE * self.size[b];
        let mut chosen = (Vec::new(), Vec::new());
        for (k, &i) in self.particles.iter().enumerate() {
            let x = self.positions[k];
            if !plane().all(|b| x[b] >= patch[b][0] - tol(b) && x[b] <= patch[b][1] + tol(b)) {
                continue;
            }
            let span = self.spans[k];
            let inside = |b: usize, [lo, hi]: [f64; 2]| hi.min(patch[b][1]) - lo.max(patch[b][0]);
            let measure = if self.is_product(self.inward[k]) {
                plane().fold(1.0, |m, b| m * inside(b, span[b]).max(0.0))
            } else {
                (0..1usize << D)
                    .filter(|c| self.inward[k] >> c & 1 == 1)
                    .map(|c| {
                        plane().fold(1.0, |m, b| {
                            let half = if c >> b & 1 == 0 {
                                [span[b][0], x[b]]
                            } else {
                                [x[b], span[b][1]]
                            };
                            m * inside(b, half).max(0.0)
                        })
                    })
                    .sum()
            };
            chosen.0.push(i);
            chosen.1.push(measure);
        }
        chosen
    }

    /// Whether the cells `inward` are every combination of the sides they
    /// take along each axis of the face's plane.
    fn is_product(&self, inward: u8) -> bool {
        let sides = |b: usize| {
            let low = (0..8).any(|c| inward >> c & 1 == 1 && c >> b & 1 == 0);
            let high = (0..8).any(|c| inward >> c & 1 == 1 && c >> b & 1 == 1);
            u32::from(low) + u32::from(high)
        };
        let product: u32 = (0..D).filter(|&b| b != self.face.axis).map(sides).product();
        product == inward.count_ones()
    }
}

impl<const D: usize> Lattice<D> {
    /// The particles on each face of the box, face by face in the order of
    /// [`Face::all`].
    pub fn faces(&self, size: [f64; D], body: &Body<D>) -> Vec<FaceParticles<D>> {
        let positions = &body.real.positions;
        Face::all(D)
            .map(|face| {
                let inward_cells = cells_on(D, face.axis, opposite(face.side));
                let mut on = FaceParticles {
                    face,
                    size,
                    particles: Vec::new(),
                    positions: Vec::new(),
                    spans: Vec::new(),
                    inward: Vec::new(),
                };
                for (i, &site) in self.sites.iter().enumerate() {
                    if !self.on_face(site, face) {
                        continue;
                    }
                    let inward = self.around[i] & inward_cells;
                    let x = positions[i];
                    let spans = std::array::from_fn(|b| {
                        let reaches = |side| inward & cells_on(D, b, side) != 0;
                        let neighbour = |step: isize| {
                            let mut s = site;
                            s[b] = site[b].wrapping_add_signed(step);
                            let j = self.particle_at(s).expect("a kept cell keeps its corners");
                            0.5 * (positions[j][b] + x[b])
                        };
                        if b == face.axis {
                            return [x[b]; 2];
                        }
                        let lo = if reaches(Side::Low) {
                            neighbour(-1)
                        } else {
                            x[b]
                        };
                        let hi = if reaches(Side::High) {
                            neighbour(1)
                        } else {
                            x[b]
                        };
                        [lo, hi]
                    });
                    on.particles.push(i);
                    on.positions.push(x);
                    on.spans.push(spans);
                    on.inward.push(inward);
                }
                on
            })
            .collect()
    }

    /// The faces of the holes, one set per way they look (those that have
    /// particles), in the order of [`Face::all`]: the particles with a cell
    /// whose neighbour on the side of `like` is a cell of the box the body
    /// lacks, each with the measure of the face its cells show there (1/2^(D-1)
    /// of a cell's side for each such cell). Concave corners of a staircase,
    /// which lack one cell, are on the faces of every side it shows them.
    pub fn openings(&self) -> Vec<Opening> {
        Face::all(D)
            .filter_map(|like| {
                let across = (0..D)
                    .filter(|&b| b != like.axis)
                    .fold(1.0, |m, b| m * self.spacing[b]);
                let cells = f64::from(1u32 << (D - 1));
                let lacking = cells_on(D, like.axis, like.side);
                let (particles, measures): (Vec<usize>, Vec<f64>) = (0..self.sites.len())
                    .filter_map(|i| {
                        let missing = self.in_box(self.sites[i]) & lacking & !self.around[i];
                        let showing = (0..1usize << D)
                            .filter(|&k| {
                                self.around[i] >> k & 1 == 1
                                    && missing >> (k ^ 1 << like.axis) & 1 == 1
                            })
                            .count();
                        (showing != 0).then(|| (i, showing as f64 * across / cells))
                    })
                    .unzip();
                (!particles.is_empty()).then_some(Opening {
                    like,
                    particles,
                    measures,
                })
            })
            .collect()
    }

    /// The cells about `site` that lie in the box (bits as [`cells_on`]): on
    /// a face of the box, those on its inward side.
    fn in_box(&self, site: [usize; D]) -> u8 {
        Face::all(D)
            .filter(|&face| self.on_face(site, face))
            .fold(u8::MAX >> (8 - (1 << D)), |cells, face| {
                cells & cells_on(D, face.axis, opposite(face.side))
            })
    }
}

/// The other end of an axis.
fn opposite(side: Side) -> Side {
    match side {
        Side::Low => Side::High,
        Side::High => Side::Low,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;

    #[test]
    fn each_face_lists_its_particles_with_their_spans() {
        let (body, lattice) = Body::lattice([1.0, 0.5], [11, 6], &[]).unwrap();
        let faces = lattice.faces([1.0, 0.5], &body);
        let top = &faces[3];
        assert_eq!(top.face, Face::named("top", 2).unwrap());
        assert_eq!(top.particles.len(), 11);
        assert_eq!((top.particles[0], top.particles[10]), (55, 65));
        assert_eq!(top.spans[0][0], [0.0, 0.05]);
        let (particles, measures) = top.within(&[[0.0, 0.2], [0.0, 0.0]]);
        assert_eq!(particles, [55, 56, 57]);
        assert!((measures[1] - 0.1).abs() < 1e-15 && (measures[2] - 0.05).abs() < 1e-15);
        assert_eq!(faces[1].particles[5], 65);
        assert!(lattice.openings().is_empty());
    }

    /// The notch and the hole of the lattice test, seen as faces.
    #[test]
    fn a_hole_and_a_notch_leave_faces_of_boundary_particles() {
        let cutouts = [
            Shape::Box([[3.0, 5.0], [3.0, 5.0]]),
            Shape::Ball {
                centre: [4.0, 0.0],
                radius: 0.75,
            },
        ];
        let (body, lattice) = Body::lattice([8.0, 8.0], [9, 9], &cutouts).unwrap();
        let openings = lattice.openings();
        let find = |name: &str| {
            let like = Face::named(name, 2).unwrap();
            openings.iter().find(|f| f.like == like).expect("faces")
        };
        let at = |f: &Opening| -> Vec<[f64; 2]> {
            f.particles
                .iter()
                .map(|&k| body.real.positions[k])
                .collect()
        };
        // Faces that look left: the notch's at (5, 0), with one cell, and its
        // concave corner (5, 1), which keeps three; the hole's at (5, 4),
        // with two, and its concave corners (5, 3) and (5, 5). Each shows
        // half a side per cell whose left neighbour is missing.
        let left = find("left");
        assert_eq!(
            at(left),
            [[5.0, 0.0], [5.0, 1.0], [5.0, 3.0], [5.0, 4.0], [5.0, 5.0]]
        );
        assert_eq!(left.measures, [0.5, 0.5, 0.5, 1.0, 0.5]);
        assert_eq!(left.key(), "holes (normal -x)");
        // The notch's top and the hole's, each with its two concave corners.
        assert_eq!(
            at(find("bottom")),
            [
                [3.0, 1.0],
                [4.0, 1.0],
                [5.0, 1.0],
                [3.0, 5.0],
                [4.0, 5.0],
                [5.0, 5.0]
            ]
        );
        // A concave corner is on the faces of both sides it lacks a cell on.
        assert!(at(find("right")).contains(&[3.0, 1.0]));
        // The bottom edge stops at (3, 0) and goes on at (5, 0).
        let bottom = &lattice.faces([8.0, 8.0], &body)[2];
        assert_eq!(bottom.particles.len(), 8);
        assert_eq!(bottom.spans[3][0], [2.5, 3.0]);
        assert_eq!(bottom.spans[4][0], [5.0, 5.5]);
    }

    #[test]
    fn a_face_particle_beside_an_l_of_cells_takes_the_cells_it_has() {
        // A 3 by 3 by 3 box less the cell at the top (z) of the corner x, y > 1.
        let cutouts = [Shape::Box([[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]])];
        let (body, lattice) = Body::lattice([2.0; 3], [3; 3], &cutouts).unwrap();
        let front = &lattice.faces([2.0; 3], &body)[5];
        let k = front
            .particles
            .iter()
            .position(|&i| body.real.positions[i] == [1.0, 1.0, 2.0])
            .unwrap();
        let (_, measures) = front.within(&[[0.0, 2.0], [0.0, 2.0], [0.0, 0.0]]);
        // Three quarters of the square about it: three cells of 1/4 each.
        assert_eq!(measures[k], 0.75);
        let total: f64 = measures.iter().sum();
        assert!((total - 3.0).abs() < 1e-15, "{total}");
    }
}
