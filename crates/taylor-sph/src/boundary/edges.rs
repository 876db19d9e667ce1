//! The boundary conditions of a rectangular body in plane strain, edge by edge
//! or on segments of an edge (scenario tables `[[boundary]]`), and how they
//! combine at the particles where two of them meet.
//!
//! Each boundary particle needs one condition per direction d: its velocity
//! component v_d, or the stress component σ_ad on its edge (a the axis of the
//! edge's normal). An edge with no entry is free. Where two entries meet (a
//! corner, or segments that touch), a particle takes both; in one direction
//! a prescribed velocity beats a prescribed stress, and among conditions on
//! the same field the entry given later wins.

use super::{Condition, History, Prescribed, Region};
use crate::particles::HoleFaces;
use serde::{Deserialize, Serialize};

/// An edge of the rectangle [0, Lx] x [0, Ly].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Edge {
    /// x = 0.
    Left,
    /// x = Lx.
    Right,
    /// y = 0.
    Bottom,
    /// y = Ly.
    Top,
}

impl Edge {
    /// Every edge, in the order of the scenario reference.
    pub const ALL: [Edge; 4] = [Edge::Left, Edge::Right, Edge::Bottom, Edge::Top];

    /// The axis of its outward normal (0 = x, 1 = y).
    pub fn axis(self) -> usize {
        match self {
            Edge::Left | Edge::Right => 0,
            Edge::Bottom | Edge::Top => 1,
        }
    }

    /// The sign of its outward normal along [`Edge::axis`].
    pub fn outward(self) -> f64 {
        match self {
            Edge::Left | Edge::Bottom => -1.0,
            Edge::Right | Edge::Top => 1.0,
        }
    }

    /// The scenario name (`left`).
    pub fn name(self) -> &'static str {
        match self {
            Edge::Left => "left",
            Edge::Right => "right",
            Edge::Bottom => "bottom",
            Edge::Top => "top",
        }
    }
}

/// What an edge, or a segment of it, prescribes (the key `type`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum EdgeCondition {
    // Empty struct variants, not unit ones: serde then refuses a key they do
    // not take (`vx` under a free edge).
    /// No traction: the normal and the shear stress are 0.
    Free {},
    /// No velocity.
    Fixed {},
    /// A symmetry plane: no normal velocity, no shear stress.
    Roller {},
    /// Prescribed velocity components (m/s); a component left out is free of
    /// traction.
    Velocity {
        /// v_x as a function of time.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        vx: Option<History>,
        /// v_y as a function of time.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        vy: Option<History>,
    },
    /// Prescribed stresses on the edge (Pa, tension positive): `normal` is
    /// σxx on the left and right edges, σyy on the bottom and top; `shear` is
    /// σxy. A component left out is 0.
    Traction {
        /// The normal stress as a function of time.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        normal: Option<History>,
        /// The shear stress as a function of time.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        shear: Option<History>,
    },
}

impl EdgeCondition {
    /// What it prescribes in each direction x, y on an edge whose normal is
    /// along `axis`.
    pub fn conditions(&self, axis: usize) -> [Condition; 2] {
        let zero = || Condition::Stress(History::zero());
        let given = |h: &Option<History>| h.clone().map_or_else(zero, Condition::Stress);
        std::array::from_fn(|d| match self {
            EdgeCondition::Free {} => zero(),
            EdgeCondition::Fixed {} => Condition::Velocity(History::zero()),
            EdgeCondition::Roller {} if d == axis => Condition::Velocity(History::zero()),
            EdgeCondition::Roller {} => zero(),
            EdgeCondition::Velocity { vx, vy } => {
                let h = if d == 0 { vx } else { vy };
                h.clone().map_or_else(zero, Condition::Velocity)
            }
            EdgeCondition::Traction { normal, shear } => {
                given(if d == axis { normal } else { shear })
            }
        })
    }

    /// The histories it holds, with their keys (`vx`, `normal`).
    pub fn histories(&self) -> Vec<(&'static str, &History)> {
        match self {
            EdgeCondition::Free {} | EdgeCondition::Fixed {} | EdgeCondition::Roller {} => {
                Vec::new()
            }
            EdgeCondition::Velocity { vx, vy } => [("vx", vx), ("vy", vy)]
                .into_iter()
                .filter_map(|(k, h)| h.as_ref().map(|h| (k, h)))
                .collect(),
            EdgeCondition::Traction { normal, shear } => [("normal", normal), ("shear", shear)]
                .into_iter()
                .filter_map(|(k, h)| h.as_ref().map(|h| (k, h)))
                .collect(),
        }
    }

    /// Whether it prescribes any velocity component.
    pub fn prescribes_velocity(&self) -> bool {
        (0..2).any(|d| matches!(self.conditions(0)[d], Condition::Velocity(_)))
    }
}

/// One `[[boundary]]` entry: a condition on an edge or a segment of it.
/// (Unknown keys are refused by the condition, which takes every key but
/// `edge` and `segment`: serde's `flatten` cannot deny them here.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EdgeBoundary {
    /// The edge.
    pub edge: Edge,
    /// From, to along the edge (m): x on the bottom and top, y on the left and
    /// right; the whole edge if left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segment: Option<[f64; 2]>,
    /// What it prescribes.
    #[serde(flatten)]
    pub condition: EdgeCondition,
}

/// Relative tolerance (of the edge's length) within which a particle counts
/// as on the end of a segment.
const ON_END_TOLERANCE: f64 = 1e-9;

/// The particles along one edge: their indices and their coordinate along
/// it, in increasing order.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeParticles {
    /// The edge.
    pub edge: Edge,
    /// Its length (m).
    pub length: f64,
    /// The particles, with their coordinate along the edge (m).
    pub particles: Vec<(usize, f64)>,
    /// Whether the body goes on along the edge before and after each
    /// particle: false at the edge's ends and where a notch interrupts it.
    pub reaches: Vec<[bool; 2]>,
}

impl EdgeParticles {
    /// The particles of `[from, to]` with the length of the edge each
    /// represents there (m): the part of [s - ds/2, s + ds/2] inside the
    /// segment and the edge, ds the spacing to the neighbours, where the body
    /// goes on to them. A particle on a segment's end has half its length
    /// there, so that segments meeting at a particle share it.
    fn on(&self, [from, to]: [f64; 2]) -> (Vec<usize>, Vec<f64>) {
        let s = |k: usize| self.particles[k].1;
        let tol = ON_END_TOLERANCE * self.length;
        let mut chosen = (Vec::new(), Vec::new());
        for (k, &(i, x)) in self.particles.iter().enumerate() {
            let [before, after] = self.reaches[k];
            let lo = if before { 0.5 * (s(k - 1) + x) } else { x };
            let hi = if after { 0.5 * (x + s(k + 1)) } else { x };
            let inside = hi.min(to) - lo.max(from);
            if x >= from - tol && x <= to + tol {
                chosen.0.push(i);
                chosen.1.push(inside.max(0.0));
            }
        }
        chosen
    }
}

/// The boundary regions of a body, with which of their conditions hold where
/// they meet.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeRegions {
    /// The regions: first the free rest of each edge (the particles no entry
    /// of that edge covers), then the free faces of the holes, then one per
    /// entry, in the entries' order.
    pub regions: Vec<Region<2>>,
    /// For each region and direction, the particles of the region where its
    /// condition in that direction holds.
    pub holds: Vec<[Vec<usize>; 2]>,
}

/// Two entries on one edge whose segments overlap, by their indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Overlap(pub usize, pub usize);

impl EdgeRegions {
    /// The regions of `entries` on the edges `edges`, with the holes' faces
    /// `faces` free, or the first pair of entries whose segments of one edge
    /// overlap over more than a point.
    pub fn new(
        entries: &[EdgeBoundary],
        edges: &[EdgeParticles],
        faces: &[HoleFaces],
    ) -> Result<Self, Overlap> {
        let mut regions = Vec::new();
        for e in edges {
            let mine: Vec<(usize, [f64; 2])> = entries
                .iter()
                .enumerate()
                .filter(|(_, b)| b.edge == e.edge)
                .map(|(k, b)| (k, b.segment.unwrap_or([0.0, e.length])))
                .collect();
            for (a, &(ka, sa)) in mine.iter().enumerate() {
                if let Some(&(kb, _)) = mine[a + 1..].iter().find(|(_, sb)| {
                    sa[1].min(sb[1]) - sa[0].max(sb[0]) > ON_END_TOLERANCE * e.length
                }) {
                    return Err(Overlap(ka, kb));
                }
            }
            // The free rest: the particles, and the length of each, outside
            // every entry.
            let (particles, mut weights) = e.on([0.0, e.length]);
            for &(_, segment) in &mine {
                let (covered, lengths) = e.on(segment);
                for (i, l) in covered.into_iter().zip(lengths) {
                    let k = particles.iter().position(|&p| p == i).expect("on the edge");
                    weights[k] -= l;
                }
            }
            let tiny = ON_END_TOLERANCE * e.length;
            let (particles, weights): (Vec<usize>, Vec<f64>) = particles
                .into_iter()
                .zip(weights)
                .filter(|&(_, w)| w > tiny)
                .unzip();
            regions.push(region(
                e.edge,
                &EdgeCondition::Free {},
                e.edge.name(),
                particles,
                weights,
            ));
        }
        for f in faces {
            let key = format!(
                "holes (normal {}{})",
                sign(f.like.outward()),
                ["x", "y"][f.like.axis()]
            );
            regions.push(region(
                f.like,
                &EdgeCondition::Free {},
                &key,
                f.particles.clone(),
                f.lengths.clone(),
            ));
        }
        for (k, b) in entries.iter().enumerate() {
            let e = edges.iter().find(|e| e.edge == b.edge).expect("every edge");
            let (particles, weights) = e.on(b.segment.unwrap_or([0.0, e.length]));
            let key = format!("boundary[{k}]");
            regions.push(region(b.edge, &b.condition, &key, particles, weights));
        }
        let holds = resolve(&regions);
        Ok(Self { regions, holds })
    }

    /// The fields the regions prescribe, each at the particles where it
    /// holds, with the axes of every region through the particle that
    /// prescribes the same field (whether its condition holds there or not).
    pub fn prescribed(&self) -> Vec<Prescribed> {
        let mut claims = std::collections::BTreeMap::new();
        for region in &self.regions {
            for d in 0..2 {
                for &i in &region.particles {
                    *claims.entry((i, region.field(d))).or_insert(0u8) |= 1 << region.axis;
                }
            }
        }
        let mut all = Vec::new();
        for (region, holds) in self.regions.iter().zip(&self.holds) {
            for (d, particles) in holds.iter().enumerate() {
                if !particles.is_empty() {
                    let field = region.field(d);
                    all.push(Prescribed {
                        field,
                        particles: particles.clone(),
                        axes: particles.iter().map(|&i| claims[&(i, field)]).collect(),
                        history: region.conditions[d].history().clone(),
                    });
                }
            }
        }
        all
    }
}

/// "-" or "+": the sign of `v`.
fn sign(v: f64) -> &'static str {
    if v < 0.0 {
        "-"
    } else {
        "+"
    }
}

fn region(
    edge: Edge,
    condition: &EdgeCondition,
    key: &str,
    particles: Vec<usize>,
    weights: Vec<f64>,
) -> Region<2> {
    Region {
        key: key.to_string(),
        particles,
        weights,
        axis: edge.axis(),
        outward: edge.outward(),
        conditions: condition.conditions(edge.axis()),
    }
}

/// Which condition holds at each particle where regions meet: in each
/// direction a velocity beats a stress, and on one field the later region
/// wins.
fn resolve(regions: &[Region<2>]) -> Vec<[Vec<usize>; 2]> {
    use super::Field;
    use std::collections::BTreeMap;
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
    let mut holds = vec![[Vec::new(), Vec::new()]; regions.len()];
    for (&(i, _), &(r, d)) in &winner {
        holds[r][d].push(i);
    }
    holds
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Field;

    /// The edges of a 3 by 3 lattice of spacing 1 (particles i + 3 j).
    fn edges() -> Vec<EdgeParticles> {
        let along = |edge, ids: [usize; 3]| EdgeParticles {
            edge,
            length: 2.0,
            particles: ids
                .iter()
                .enumerate()
                .map(|(k, &i)| (i, k as f64))
                .collect(),
            reaches: vec![[false, true], [true, true], [true, false]],
        };
        vec![
            along(Edge::Left, [0, 3, 6]),
            along(Edge::Right, [2, 5, 8]),
            along(Edge::Bottom, [0, 1, 2]),
            along(Edge::Top, [6, 7, 8]),
        ]
    }

    fn entry(edge: Edge, segment: Option<[f64; 2]>, condition: EdgeCondition) -> EdgeBoundary {
        EdgeBoundary {
            edge,
            segment,
            condition,
        }
    }

    /// (field, axes) prescribed at particle i.
    fn at(regions: &EdgeRegions, i: usize) -> Vec<(Field, u8)> {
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
        let pushed = EdgeCondition::Velocity {
            vx: Some(History::Constant { value: 1.0 }),
            vy: None,
        };
        let entries = [
            entry(Edge::Left, None, pushed),
            entry(Edge::Bottom, None, EdgeCondition::Roller {}),
        ];
        let r = EdgeRegions::new(&entries, &edges(), &[]).unwrap();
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

    #[test]
    fn segments_share_the_particle_where_they_meet_and_may_not_overlap() {
        let load = |segment| entry(Edge::Top, Some(segment), EdgeCondition::Fixed {});
        let r = EdgeRegions::new(&[load([0.0, 1.0])], &edges(), &[]).unwrap();
        let top_rest = &r.regions[3];
        assert_eq!(top_rest.particles, [7, 8]);
        assert_eq!(top_rest.weights, [0.5, 0.5]);
        let segment = &r.regions[4];
        assert_eq!(
            (segment.particles.clone(), segment.weights.clone()),
            (vec![6, 7], vec![0.5, 0.5])
        );
        assert_eq!(
            EdgeRegions::new(&[load([0.0, 1.5]), load([1.0, 2.0])], &edges(), &[]),
            Err(Overlap(0, 1))
        );
    }
}
