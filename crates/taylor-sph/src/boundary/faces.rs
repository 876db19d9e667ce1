//! The boundary conditions of a body, face by face or on patches of a face
//! (scenario tables `[[boundary]]`; a bar's `[left]` and `[right]`), and how
//! they combine at the particles where two of them meet.
//!
//! Each boundary particle needs one condition per direction d: its velocity
//! component v_d, or the stress component σ_ad on its face (a the axis of the
//! face's normal). A face with no entry is free, and so are the faces of
//! holes. Where two entries meet (an edge or a corner of the box, patches
//! that touch), a particle takes both; in one direction a prescribed velocity
//! beats a prescribed stress, and among conditions on the same field the
//! entry given later wins.

use super::{Condition, Field, History, Prescribed, Region};
use crate::dimension::{Dim, Dimension};
use crate::geometry::{Face, FaceParticles, Opening, AXES};
use std::collections::BTreeMap;

/// What a face, or a patch of it, prescribes.
#[derive(Debug, Clone, PartialEq)]
pub enum FaceCondition<const D: usize> {
    /// No traction: the normal and the shear stresses are 0.
    Free,
    /// No velocity.
    Fixed,
    /// A symmetry plane: no normal velocity, no shear stress.
    Roller,
    /// Prescribed velocity components (m/s); a component left out is free of
    /// traction.
    Velocity([Option<History>; D]),
    /// Prescribed traction components σ_ad on the face (Pa, tension
    /// positive), a the normal's axis: d = a the normal stress, the others
    /// the shear stresses. A component left out is 0.
    Traction([Option<History>; D]),
}

impl<const D: usize> FaceCondition<D> {
    /// What it prescribes in each direction on a face whose normal is along
    /// `axis`.
    pub fn conditions(&self, axis: usize) -> [Condition; D] {
        let zero = || Condition::Stress(History::zero());
        std::array::from_fn(|d| match self {
            FaceCondition::Free => zero(),
            FaceCondition::Fixed => Condition::Velocity(History::zero()),
            FaceCondition::Roller if d == axis => Condition::Velocity(History::zero()),
            FaceCondition::Roller => zero(),
            FaceCondition::Velocity(v) => v[d].clone().map_or_else(zero, Condition::Velocity),
            FaceCondition::Traction(t) => t[d].clone().map_or_else(zero, Condition::Stress),
        })
    }

    /// The histories it holds, by direction.
    pub fn histories(&self) -> impl Iterator<Item = (usize, &History)> {
        let given: &[Option<History>] = match self {
            FaceCondition::Velocity(v) | FaceCondition::Traction(v) => v,
            _ => &[],
        };
        given
            .iter()
            .enumerate()
            .filter_map(|(d, h)| h.as_ref().map(|h| (d, h)))
    }

    /// Whether it prescribes any velocity component.
    pub fn prescribes_velocity(&self) -> bool {
        self.conditions(0)
            .iter()
            .any(|c| matches!(c, Condition::Velocity(_)))
    }
}

/// The name of the traction component along direction `d` of a face whose
/// normal is along `axis`: `normal`, the 2D `shear`, or `shear_x`.
pub fn traction_key(d: usize, axis: usize, dimensions: usize) -> String {
    match d {
        _ if d == axis => "normal".into(),
        _ if dimensions == 2 => "shear".into(),
        _ => format!("shear_{}", AXES[d]),
    }
}

/// One `[[boundary]]` entry: a condition on a face or a patch of it.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceBoundary<const D: usize> {
    /// The face.
    pub face: Face,
    /// From, to along each axis of the face's plane (m; the normal's entry
    /// is not read); the whole face if left out.
    pub patch: Option<[[f64; 2]; D]>,
    /// What it prescribes.
    pub condition: FaceCondition<D>,
}

impl<const D: usize> FaceBoundary<D> {
    /// `condition` on the whole of `face`.
    pub fn whole(face: Face, condition: FaceCondition<D>) -> Self {
        Self {
            face,
            patch: None,
            condition,
        }
    }

    /// The patch, or the whole face of a box of `size`.
    pub fn extent(&self, size: [f64; D]) -> [[f64; 2]; D] {
        self.patch.unwrap_or(size.map(|l| [0.0, l]))
    }
}

/// Relative tolerance (of the body's size along an axis) within which two
/// patches count as meeting at their ends only.
const OVERLAP_TOLERANCE: f64 = 1e-9;

/// The boundary regions of a body, with which of their conditions hold where
/// they meet.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceRegions<const D: usize> {
    /// The regions: first the free rest of each face (the particles no entry
    /// of that face covers), then the free faces of the holes, then one per
    /// entry, in the entries' order.
    pub regions: Vec<Region<D>>,
    /// For each region and direction, the particles of the region where its
    /// condition in that direction holds.
    pub holds: Vec<[Vec<usize>; D]>,
    /// For each region and direction, the factor on its prescribed value at
    /// each particle of `holds`: for a velocity, the part of the face the
    /// particle represents that the region covers. 1 inside a patch and on
    /// a whole face; 1/2 on a patch's edge inside the face, 1/4 at its
    /// corners: the particle moves with the mean, over its share of the
    /// face, of the patch's velocity and of 0 beyond the patch
    /// (`docs/theory.md`, section 6, Velocity patches). 1 for a stress, and
    /// where two velocity regions meet.
    pub scales: Vec<[Vec<f64>; D]>,
}

/// Two entries on one face whose patches overlap, by their indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Overlap(pub usize, pub usize);

impl<const D: usize> FaceRegions<D>
where
    Dim<D>: Dimension<D>,
{
    /// The regions of `entries` (each with its key, `boundary[k]`) on the
    /// faces `faces`, with the holes' faces `openings` free, or the first pair
    /// of entries whose patches of one face overlap over more than their ends.
    pub fn new(
        entries: &[(String, &FaceBoundary<D>)],
        faces: &[FaceParticles<D>],
        openings: &[Opening],
    ) -> Result<Self, Overlap> {
        let mut regions = Vec::new();
        // Each face's particles and the measure of the face each represents.
        let mut wholes = Vec::with_capacity(faces.len());
        for f in faces {
            let size = f.size;
            let mine: Vec<(usize, [[f64; 2]; D])> = entries
                .iter()
                .enumerate()
                .filter(|(_, (_, b))| b.face == f.face)
                .map(|(k, (_, b))| (k, b.extent(size)))
                .collect();
            let plane = || (0..D).filter(|&b| b != f.face.axis);
            for (a, &(ka, pa)) in mine.iter().enumerate() {
                if let Some(&(kb, _)) = mine[a + 1..].iter().find(|(_, pb)| {
                    plane().all(|b| {
                        pa[b][1].min(pb[b][1]) - pa[b][0].max(pb[b][0])
                            > OVERLAP_TOLERANCE * size[b]
                    })
                }) {
                    return Err(Overlap(ka, kb));
                }
            }
            // The free rest: the particles, and the measure of each, outside
            // every entry.
            let (particles, mut weights) = f.within(&size.map(|l| [0.0, l]));
            wholes.push((particles.clone(), weights.clone()));
            for (_, patch) in &mine {
                let (covered, measures) = f.within(patch);
                for (i, m) in covered.into_iter().zip(measures) {
                    let k = particles.iter().position(|&p| p == i).expect("on the face");
                    weights[k] -= m;
                }
            }
            let tiny = OVERLAP_TOLERANCE * plane().fold(1.0, |m, b| m * size[b]);
            let (particles, weights): (Vec<usize>, Vec<f64>) = particles
                .into_iter()
                .zip(weights)
                .filter(|&(_, w)| w > tiny)
                .unzip();
            let name = f.face.name();
            regions.push(region(
                f.face,
                &FaceCondition::Free,
                name,
                particles,
                weights,
            ));
        }
        for o in openings {
            let key = o.key();
            let (particles, measures) = (o.particles.clone(), o.measures.clone());
            regions.push(region(
                o.like,
                &FaceCondition::Free,
                &key,
                particles,
                measures,
            ));
        }
        // The part of each particle's share of the face its region covers.
        let mut fractions: Vec<Vec<f64>> = regions
            .iter()
            .map(|r| vec![1.0; r.particles.len()])
            .collect();
        for (key, b) in entries {
            let at = faces
                .iter()
                .position(|f| f.face == b.face)
                .expect("every face");
            let f = &faces[at];
            let (particles, weights) = f.within(&b.extent(f.size));
            let (all, whole) = &wholes[at];
            fractions.push(
                particles
                    .iter()
                    .zip(&weights)
                    .map(|(i, w)| {
                        let k = all.binary_search(i).expect("on the face");
                        if b.patch.is_some() && whole[k] > 0.0 {
                            (w / whole[k]).min(1.0)
                        } else {
                            1.0
                        }
                    })
                    .collect(),
            );
            regions.push(region(b.face, &b.condition, key, particles, weights));
        }
        let holds = resolve(&regions);
        // Where two velocity regions meet at a particle, the one that holds
        // there prescribes its whole velocity.
        let mut movers = BTreeMap::new();
        for region in &regions {
            for d in (0..D).filter(|&d| matches!(region.field(d), Field::Velocity(_))) {
                for &i in &region.particles {
                    *movers.entry((i, d)).or_insert(0u32) += 1;
                }
            }
        }
        let scales = regions
            .iter()
            .zip(&holds)
            .zip(&fractions)
            .map(|((region, holds), fractions)| {
                std::array::from_fn(|d| {
                    let scale = |i: usize| match region.field(d) {
                        Field::Velocity(_) if movers[&(i, d)] == 1 => {
                            let k = region.particles.binary_search(&i).expect("its own");
                            fractions[k]
                        }
                        _ => 1.0,
                    };
                    holds[d].iter().map(|&i| scale(i)).collect()
                })
            })
            .collect();
        Ok(Self {
            regions,
            holds,
            scales,
        })
    }

    /// The fields the regions prescribe, each at the particles where it
    /// holds, with the axes of every region through the particle that
    /// prescribes the same field (whether its condition holds there or not).
    pub fn prescribed(&self) -> Vec<Prescribed> {
        let mut claims = BTreeMap::new();
        for region in &self.regions {
            for d in 0..D {
                for &i in &region.particles {
                    *claims.entry((i, region.field(d))).or_insert(0u8) |= 1 << region.axis;
                }
            }
        }
        let mut all = Vec::new();
        for ((region, holds), scales) in self.regions.iter().zip(&self.holds).zip(&self.scales) {
            for (d, particles) in holds.iter().enumerate() {
                if !particles.is_empty() {
                    let field = region.field(d);
                    all.push(Prescribed {
                        field,
                        particles: particles.clone(),
                        axes: particles.iter().map(|&i| claims[&(i, field)]).collect(),
                        scale: scales[d].clone(),
                        history: region.conditions[d].history().clone(),
                    });
                }
            }
        }
        all
    }
}

fn region<const D: usize>(
    face: Face,
    condition: &FaceCondition<D>,
    key: &str,
    particles: Vec<usize>,
    weights: Vec<f64>,
) -> Region<D> {
    Region {
        key: key.to_string(),
        particles,
        weights,
        axis: face.axis,
        outward: face.outward(),
        conditions: condition.conditions(face.axis),
    }
}

/// Which condition holds at each particle where regions meet: in each
/// direction a velocity beats a stress, and on one field the later region
/// wins.
fn resolve<const D: usize>(regions: &[Region<D>]) -> Vec<[Vec<usize>; D]>
where
    Dim<D>: Dimension<D>,
{
    // (particle, field) -> (region, direction) that holds it.
    let mut winner: BTreeMap<(usize, Field), (usize, usize)> = BTreeMap::new();
    for (r, region) in regions.iter().enumerate() {
        for (d, c) in region.conditions.iter().enumerate() {
            if let Condition::Velocity(_) = c {
                for &i in &region.particles {
                    winner.insert((i, Field::Velocity(d)), (r, d));
                }
            }
        }
    }
    for (r, region) in regions.iter().enumerate() {
        for (d, c) in region.conditions.iter().enumerate() {
            if let Condition::Stress(_) = c {
                let field = region.field(d);
                for &i in &region.particles {
                    if !winner.contains_key(&(i, Field::Velocity(d))) {
                        winner.insert((i, field), (r, d));
                    }
                }
            }
        }
    }
    let mut holds: Vec<[Vec<usize>; D]> = (0..regions.len())
        .map(|_| std::array::from_fn(|_| Vec::new()))
        .collect();
    for (&(i, _), &(r, d)) in &winner {
        holds[r][d].push(i);
    }
    holds
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Body;

    /// The faces of a 3 by 3 lattice of spacing 1 (particles i + 3 j).
    fn faces() -> Vec<FaceParticles<2>> {
        let (body, lattice) = Body::lattice([2.0, 2.0], [3, 3], &[]).unwrap();
        lattice.faces([2.0, 2.0], &body)
    }

    fn entry(face: &str, patch: Option<[f64; 2]>, condition: FaceCondition<2>) -> FaceBoundary<2> {
        let face = Face::named(face, 2).unwrap();
        let along = 1 - face.axis;
        FaceBoundary {
            face,
            patch: patch.map(|p| std::array::from_fn(|b| if b == along { p } else { [0.0; 2] })),
            condition,
        }
    }

    fn regions(entries: &[FaceBoundary<2>]) -> Result<FaceRegions<2>, Overlap> {
        let keyed: Vec<(String, &FaceBoundary<2>)> = entries
            .iter()
            .enumerate()
            .map(|(k, b)| (format!("boundary[{k}]"), b))
            .collect();
        FaceRegions::new(&keyed, &faces(), &[])
    }

    /// (field, axes) prescribed at particle i.
    fn at(regions: &FaceRegions<2>, i: usize) -> Vec<(Field, u8)> {
        let mut found: Vec<(Field, u8)> = regions
            .prescribed()
            .iter()
            .flat_map(|p| {
                p.particles
                    .iter()
                    .zip(&p.axes)
                    .filter(move |(&j, _)| j == i)
                    .map(move |(_, &axes)| (p.field, axes))
            })
            .collect();
        found.sort();
        found
    }

    #[test]
    fn at_a_corner_velocity_beats_stress_direction_by_direction() {
        let pushed = FaceCondition::Velocity([Some(History::Constant { value: 1.0 }), None]);
        let r = regions(&[
            entry("left", None, pushed),
            entry("bottom", None, FaceCondition::Roller),
        ])
        .unwrap();
        // The corner (0, 0): vx from the left, vy from the roller; the shear
        // stress both claim loses to the velocities in both directions.
        assert_eq!(
            at(&r, 0),
            [(Field::Velocity(0), 1), (Field::Velocity(1), 2)]
        );
        // Up the left edge: vx, and the shear stress free.
        assert_eq!(at(&r, 3), [(Field::Velocity(0), 1), (Field::Stress(2), 1)]);
        // The corner (2, 0) of the free right edge and the roller: the normal
        // stress sxx of the right, the shear stress of both, vy of the roller.
        assert_eq!(
            at(&r, 2),
            [
                (Field::Velocity(1), 2),
                (Field::Stress(0), 1),
                (Field::Stress(2), 3)
            ]
        );
    }

    /// The factor on the velocity of `field` prescribed at particle i.
    fn scale_at(regions: &FaceRegions<2>, field: Field, i: usize) -> Option<f64> {
        regions.prescribed().iter().rev().find_map(|p| {
            let k = p.particles.iter().position(|&j| j == i)?;
            (p.field == field).then(|| p.scale[k])
        })
    }

    #[test]
    fn a_velocity_patch_moves_its_ends_inside_the_face_with_half_its_velocity() {
        let moved = || FaceCondition::Velocity([None, Some(History::Constant { value: 1.0 })]);
        let vy = Field::Velocity(1);
        // The top edge (particles 6, 7, 8 at x = 0, 1, 2): a patch from its
        // corner to its middle moves the corner whole and the middle by half.
        let r = regions(&[entry("top", Some([0.0, 1.0]), moved())]).unwrap();
        assert_eq!(scale_at(&r, vy, 6), Some(1.0));
        assert_eq!(scale_at(&r, vy, 7), Some(0.5));
        // Two patches meeting at the middle: it is held whole, by the later.
        let r = regions(&[
            entry("top", Some([0.0, 1.0]), moved()),
            entry("top", Some([1.0, 2.0]), moved()),
        ])
        .unwrap();
        assert_eq!(scale_at(&r, vy, 7), Some(1.0));
        // A whole edge, and a traction patch, take the factor 1.
        let r = regions(&[entry("top", None, moved())]).unwrap();
        assert_eq!([6, 7, 8].map(|i| scale_at(&r, vy, i)), [Some(1.0); 3]);
        let pressed = FaceCondition::Traction([None, Some(History::Constant { value: 1.0 })]);
        let r = regions(&[entry("top", Some([0.0, 1.0]), pressed)]).unwrap();
        assert_eq!(scale_at(&r, Field::Stress(1), 7), Some(1.0));
    }

    #[test]
    fn patches_share_the_particle_where_they_meet_and_may_not_overlap() {
        let load = |p| entry("top", Some(p), FaceCondition::Fixed);
        let r = regions(&[load([0.0, 1.0])]).unwrap();
        let top_rest = &r.regions[3];
        assert_eq!(top_rest.particles, [7, 8]);
        assert_eq!(top_rest.weights, [0.5, 0.5]);
        let patch = &r.regions[4];
        assert_eq!(
            (patch.particles.clone(), patch.weights.clone()),
            (vec![6, 7], vec![0.5, 0.5])
        );
        assert_eq!(
            regions(&[load([0.0, 1.5]), load([1.0, 2.0])]),
            Err(Overlap(0, 1))
        );
    }
}
