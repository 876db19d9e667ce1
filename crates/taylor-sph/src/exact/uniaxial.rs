//! The exact solution of a body in uniaxial strain: a plane P wave along x.
//!
//! A rectangle with rollers on its whole bottom and top edges, each of its
//! left and right edges under one condition that moves it along x only, and
//! initial fields that depend on x alone (vy = σxy = 0), never moves along y:
//! ε_yy = ε_xy = 0 everywhere. Row by row it is the bar of the P-wave modulus
//! M = λ + 2μ (the elastic balance laws with ∂/∂y = 0, design page, case 1),
//! solved exactly by [`ElasticBarExact`] with c_p = sqrt(M/ρ) and Z = ρ c_p.
//! The lateral stresses follow from σ̇yy = σ̇zz = λ ε̇xx = (λ/M) σ̇xx:
//!
//! σyy(x, t) = σyy(x, 0) + λ/M (σxx(x, t) - σxx(x, 0)), and σzz alike.

use super::{ElasticBarExact, Exact};
use crate::boundary::{Boundary, Condition, Edge, EdgeBoundary, EdgeCondition, History};
use crate::dimension::{Dim, Dimension};
use crate::formula::Value;
use crate::initial::{initial_state, InitialRegion, Interval};
use crate::material::Material;
use crate::scenario::PlaneScenario;

/// Relative tolerance (of the body's size) within which a range counts as
/// reaching an edge.
const REACH_TOLERANCE: f64 = 1e-9;

/// [`ElasticBarExact`] along x, with the lateral stresses of uniaxial strain.
#[derive(Debug, Clone, PartialEq)]
pub struct UniaxialStrainExact {
    bar: ElasticBarExact,
    length: f64,
    /// λ / (λ + 2μ).
    lateral: f64,
    /// σxx, σyy and σzz at t = 0 as intervals of x (their `stress`).
    initial_stress: [Vec<Interval>; 3],
}

impl UniaxialStrainExact {
    /// The exact solution of `s`, if it is a body in uniaxial strain of an
    /// elastic material (the conditions of the module's docs; no cut-out, no
    /// formula in the initial fields), else `None`.
    pub fn of(s: &PlaneScenario) -> Option<Self> {
        let Material::Elastic(elastic) = &s.material else {
            return None;
        };
        let [lx, ly] = s.body.size;
        if !s.body.remove.is_empty() {
            return None;
        }
        let on = |edge: Edge| -> Vec<&EdgeBoundary> {
            s.boundary.iter().filter(|b| b.edge == edge).collect()
        };
        let whole = |b: &EdgeBoundary, length: f64| {
            let tol = REACH_TOLERANCE * length;
            b.segment.is_none_or(|[a, z]| a <= tol && z >= length - tol)
        };
        for edge in [Edge::Bottom, Edge::Top] {
            match on(edge)[..] {
                [b] if b.condition == EdgeCondition::Roller {} && whole(b, lx) => {}
                _ => return None,
            }
        }
        let mut ends = [Boundary::Free {}, Boundary::Free {}];
        for (end, edge) in ends.iter_mut().zip([Edge::Left, Edge::Right]) {
            match on(edge)[..] {
                [] => {}
                [b] if whole(b, ly) => *end = along_x(&b.condition)?,
                _ => return None,
            }
        }
        let (bar_initial, stresses) = intervals(&s.initial, [lx, ly])?;
        let stiffness = elastic.stiffness::<2>();
        let m = Dim::<2>::p_wave_modulus(&stiffness);
        let rate = Dim::<2>::stress_rate(&stiffness, &[[1.0, 0.0], [0.0, 0.0]]);
        let c = (m / s.material.density()).sqrt();
        let z = s.material.density() * c;
        let [left, right] = ends;
        Some(Self {
            bar: ElasticBarExact::new(lx, c, z, bar_initial, left, right),
            length: lx,
            lateral: rate[1] / rate[0],
            initial_stress: stresses,
        })
    }
}

impl Exact<2> for UniaxialStrainExact {
    fn fields(&self, p: &[f64; 2], t: f64) -> ([f64; 2], [f64; 4]) {
        let (sxx, v) = self.bar.state(p[0], t);
        let [sxx0, syy0, szz0] = self
            .initial_stress
            .each_ref()
            .map(|iv| initial_state(iv, self.length, p[0]).0);
        let change = self.lateral * (sxx - sxx0);
        ([v, 0.0], [sxx, syy0 + change, 0.0, szz0 + change])
    }
}

/// The bar's end of an edge condition that moves the edge along x only, or
/// `None` if it prescribes v_y other than 0 or a shear traction.
fn along_x(condition: &EdgeCondition) -> Option<Boundary> {
    let zero = History::zero();
    let [x, y] = condition.conditions(0);
    match y {
        Condition::Velocity(h) | Condition::Stress(h) if h == zero => {}
        _ => return None,
    }
    Some(match x {
        Condition::Velocity(h) if h == zero => Boundary::Fixed {},
        Condition::Stress(h) if h == zero => Boundary::Free {},
        Condition::Velocity(history) => Boundary::Velocity { history },
        Condition::Stress(history) => Boundary::Stress { history },
    })
}

/// The initial fields as intervals of x: those of the bar (vx and σxx), and
/// σxx, σyy, σzz each as the `stress` of its own; `None` unless every
/// entry spans the body's height, gives numbers only, and leaves vy and σxy 0.
///
/// Later entries override earlier ones: each piece between two ends of
/// entries takes the last entry that holds it.
fn intervals(
    entries: &[InitialRegion],
    [lx, ly]: [f64; 2],
) -> Option<(Vec<Interval>, [Vec<Interval>; 3])> {
    let tol = REACH_TOLERANCE * lx.max(ly);
    let number = |v: &Value| match v {
        Value::Number(x) => Some(*x),
        Value::Formula(_) => None,
    };
    let mut spans = Vec::new();
    for e in entries {
        let [x0, x1] = match e.region {
            None => [0.0, lx],
            Some(r) if r.y[0] <= tol && r.y[1] >= ly - tol => [r.x[0].max(0.0), r.x[1].min(lx)],
            Some(_) => return None,
        };
        if number(&e.vy)? != 0.0 || number(&e.sxy)? != 0.0 {
            return None;
        }
        let [vx, sxx, syy, szz] = [&e.vx, &e.sxx, &e.syy, &e.szz].map(number);
        spans.push(([x0, x1], [vx?, sxx?, syy?, szz?]));
    }
    let mut ends: Vec<f64> = spans.iter().flat_map(|(x, _)| *x).collect();
    ends.extend([0.0, lx]);
    ends.sort_by(f64::total_cmp);
    ends.dedup_by(|a, b| (*a - *b).abs() <= tol);
    let (mut bar, mut stresses) = (Vec::new(), [Vec::new(), Vec::new(), Vec::new()]);
    for w in ends.windows(2) {
        let (from, to) = (w[0], w[1]);
        let mid = 0.5 * (from + to);
        let Some((_, [vx, sxx, syy, szz])) = spans
            .iter()
            .rev()
            .find(|([a, b], _)| mid >= *a && mid <= *b)
        else {
            continue;
        };
        let piece = |velocity, stress| Interval {
            from,
            to,
            velocity,
            stress,
        };
        bar.push(piece(*vx, *sxx));
        for (list, value) in stresses.iter_mut().zip([sxx, syy, szz]) {
            list.push(piece(0.0, *value));
        }
    }
    Some((bar, stresses))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::initial::Rectangle;

    #[test]
    fn later_entries_override_earlier_ones_piece_by_piece() {
        let entries = [
            InitialRegion {
                vx: Value::Number(1.0),
                ..Default::default()
            },
            InitialRegion {
                region: Some(Rectangle {
                    x: [0.25, 0.5],
                    y: [0.0, 0.1],
                }),
                sxx: Value::Number(-3.0),
                syy: Value::Number(2.0),
                ..Default::default()
            },
        ];
        let (bar, [sxx, syy, szz]) = intervals(&entries, [1.0, 0.1]).unwrap();
        let at = |iv: &[Interval], x| initial_state(iv, 1.0, x);
        assert_eq!(at(&bar, 0.1), (0.0, 1.0));
        assert_eq!(at(&bar, 0.3), (-3.0, 0.0));
        assert_eq!(at(&bar, 0.7), (0.0, 1.0));
        assert_eq!(at(&sxx, 0.3).0, -3.0);
        assert_eq!(at(&syy, 0.3).0, 2.0);
        assert_eq!(at(&szz, 0.3).0, 0.0);
        assert_eq!(at(&sxx, 0.7).0, 0.0);
    }

    #[test]
    fn entries_that_vary_along_y_or_move_it_have_no_exact_solution() {
        let part = InitialRegion {
            region: Some(Rectangle {
                x: [0.0, 1.0],
                y: [0.0, 0.05],
            }),
            vx: Value::Number(1.0),
            ..Default::default()
        };
        assert!(intervals(&[part], [1.0, 0.1]).is_none());
        let lateral = InitialRegion {
            vy: Value::Number(1.0),
            ..Default::default()
        };
        assert!(intervals(&[lateral], [1.0, 0.1]).is_none());
    }
}
