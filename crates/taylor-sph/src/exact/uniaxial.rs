//! The exact solution of a body in uniaxial strain: a plane P wave along x.
//!
//! A box with rollers on its whole faces across y (and z), each of its left
//! and right faces under one condition that moves it along x only, and
//! initial fields that depend on x alone (no velocity across x, no shear
//! stress), never moves across x: ε_yy = ε_xy = 0 everywhere. A bar (D = 1)
//! is the case with no lateral faces. Row by row it is the bar of the P-wave modulus
//! M = λ + 2μ (the elastic balance laws with ∂/∂y = 0, design page, case 1),
//! solved exactly by [`ElasticBarExact`] with c_p = sqrt(M/ρ) and Z = ρ c_p.
//! The lateral stresses follow from σ̇yy = σ̇zz = λ ε̇xx = (λ/M) σ̇xx:
//!
//! σyy(x, t) = σyy(x, 0) + λ/M (σxx(x, t) - σxx(x, 0)), and σzz alike.

use super::{initial_state, ElasticBarExact, Exact, Interval};
use crate::boundary::{Condition, FaceBoundary, FaceCondition, History};
use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::formula::Value;
use crate::geometry::Face;
use crate::initial::InitialRegion;
use crate::material::Material;
use crate::scenario::Scenario;

/// Relative tolerance (of the body's size) within which a range counts as
/// reaching a face.
const REACH_TOLERANCE: f64 = 1e-9;

/// [`ElasticBarExact`] along x, with the lateral stresses of uniaxial strain.
#[derive(Debug, Clone, PartialEq)]
pub struct UniaxialStrainExact<const D: usize> {
    bar: ElasticBarExact,
    length: f64,
    /// σ̇_c / σ̇xx of each stress component c under a uniaxial strain rate
    /// along x: λ / (λ + 2μ) for the lateral normal stresses (the others'
    /// not read).
    lateral: Vec<f64>,
    /// Each stress component at t = 0 as intervals of x (their `stress`).
    initial_stress: Vec<Vec<Interval>>,
}

impl<const D: usize> UniaxialStrainExact<D>
where
    Dim<D>: Dimension<D>,
{
    /// The exact solution of `s`, if it is a body in uniaxial strain of an
    /// elastic material (the conditions of the module's docs; no cut-out, no
    /// formula in the initial fields), else `None`. A bar (D = 1) always is,
    /// if elastic.
    pub fn of(s: &Scenario<D>) -> Option<Self> {
        let Material::Elastic(elastic) = &s.material else {
            return None;
        };
        if !s.body.remove.is_empty() {
            return None;
        }
        let size = s.body.size;
        let on = |face: Face| -> Vec<&FaceBoundary<D>> {
            s.boundary.iter().filter(|b| b.face == face).collect()
        };
        let whole = |b: &FaceBoundary<D>| {
            b.patch.is_none_or(|p| {
                (0..D).filter(|&a| a != b.face.axis).all(|a| {
                    let tol = REACH_TOLERANCE * size[a];
                    p[a][0] <= tol && p[a][1] >= size[a] - tol
                })
            })
        };
        for face in Face::all(D).filter(|f| f.axis > 0) {
            match on(face)[..] {
                [b] if b.condition == FaceCondition::Roller && whole(b) => {}
                _ => return None,
            }
        }
        let free = || Condition::Stress(History::zero());
        let mut ends = [free(), free()];
        for (end, face) in ends.iter_mut().zip(Face::all(D)) {
            match on(face)[..] {
                [] => {}
                [b] if whole(b) => *end = along_x(&b.condition)?,
                _ => return None,
            }
        }
        let stiffness = elastic.stiffness::<D>();
        let uniaxial: [[f64; D]; D] = std::array::from_fn(|a| {
            std::array::from_fn(|b| if a == 0 && b == 0 { 1.0 } else { 0.0 })
        });
        let rate = Dim::<D>::stress_rate(&stiffness, &uniaxial);
        let (bar_initial, stresses) = intervals::<D>(&s.initial, size)?;
        let m = Dim::<D>::p_wave_modulus(&stiffness);
        let c = (m / s.material.density()).sqrt();
        let z = Dim::<D>::impedance(s.material.density(), m);
        let [left, right] = ends;
        Some(Self {
            bar: ElasticBarExact::new(size[0], c, z, bar_initial, left, right),
            length: size[0],
            lateral: rate.as_ref().iter().map(|r| r / rate[0]).collect(),
            initial_stress: stresses,
        })
    }
}

impl<const D: usize> Exact<D> for UniaxialStrainExact<D>
where
    Dim<D>: Dimension<D>,
{
    fn fields(&self, p: &[f64; D], t: f64) -> ([f64; D], Tensor<D>) {
        let (sxx, v) = self.bar.state(p[0], t);
        let initial = |c: usize| initial_state(&self.initial_stress[c], self.length, p[0]).0;
        let xx = Dim::<D>::component(0, 0);
        let change = sxx - initial(xx);
        let stress = Tensor::<D>::from_fn(|c| {
            if c == xx {
                sxx
            } else if !Dim::<D>::NORMALS.contains(&c) {
                0.0
            } else {
                initial(c) + self.lateral[c] * change
            }
        });
        (
            std::array::from_fn(|a| if a == 0 { v } else { 0.0 }),
            stress,
        )
    }
}

/// The bar's end of a face condition that moves the face along x only, or
/// `None` if it prescribes a velocity across x other than 0 or a shear
/// traction.
fn along_x<const D: usize>(condition: &FaceCondition<D>) -> Option<Condition> {
    let zero = History::zero();
    let conditions = condition.conditions(0);
    for c in &conditions[1..] {
        match c {
            Condition::Velocity(h) | Condition::Stress(h) if *h == zero => {}
            _ => return None,
        }
    }
    Some(conditions[0].clone())
}

/// The initial fields as intervals of x: those of the bar (vx and σxx), and
/// each stress component as the `stress` of its own; `None` unless every
/// entry spans the body across x, gives numbers only, and leaves the
/// velocity across x and the shear stresses 0.
///
/// Later entries override earlier ones: each piece between two ends of
/// entries takes the last entry that holds it.
fn intervals<const D: usize>(
    entries: &[InitialRegion<D>],
    size: [f64; D],
) -> Option<(Vec<Interval>, Vec<Vec<Interval>>)>
where
    Dim<D>: Dimension<D>,
{
    let tol = REACH_TOLERANCE * size.iter().fold(0.0f64, |m, &l| m.max(l));
    let lx = size[0];
    let number = |v: &Value| match v {
        Value::Number(x) => Some(*x),
        Value::Formula(_) => None,
    };
    let xx = Dim::<D>::component(0, 0);
    let mut spans = Vec::new();
    for e in entries {
        let [x0, x1] = match &e.region {
            None => [0.0, lx],
            Some(r) if (1..D).all(|a| r[a][0] <= tol && r[a][1] >= size[a] - tol) => {
                [r[0][0].max(0.0), r[0][1].min(lx)]
            }
            Some(_) => return None,
        };
        for v in &e.velocity[1..] {
            if number(v)? != 0.0 {
                return None;
            }
        }
        let stress: Vec<f64> = e.stress.iter().map(number).collect::<Option<_>>()?;
        let shear = |c: usize| !Dim::<D>::NORMALS.contains(&c);
        if (0..stress.len()).any(|c| shear(c) && stress[c] != 0.0) {
            return None;
        }
        spans.push(([x0, x1], number(&e.velocity[0])?, stress));
    }
    let mut ends: Vec<f64> = spans.iter().flat_map(|(x, _, _)| *x).collect();
    ends.extend([0.0, lx]);
    ends.sort_by(f64::total_cmp);
    ends.dedup_by(|a, b| (*a - *b).abs() <= tol);
    let components = Dim::<D>::STRESS.len();
    let (mut bar, mut stresses) = (Vec::new(), vec![Vec::new(); components]);
    for w in ends.windows(2) {
        let (from, to) = (w[0], w[1]);
        let mid = 0.5 * (from + to);
        let Some((_, vx, stress)) = spans
            .iter()
            .rev()
            .find(|([a, b], _, _)| mid >= *a && mid <= *b)
        else {
            continue;
        };
        let piece = |velocity, stress| Interval {
            from,
            to,
            velocity,
            stress,
        };
        bar.push(piece(*vx, stress[xx]));
        for (list, value) in stresses.iter_mut().zip(stress) {
            list.push(piece(0.0, *value));
        }
    }
    Some((bar, stresses))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(region: Option<[[f64; 2]; 2]>, vx: f64, stress: [f64; 4]) -> InitialRegion<2> {
        let mut e = InitialRegion::zero(4);
        e.region = region;
        e.velocity[0] = Value::Number(vx);
        e.stress = stress.map(Value::Number).to_vec();
        e
    }

    #[test]
    fn later_entries_override_earlier_ones_piece_by_piece() {
        let entries = [
            entry(None, 1.0, [0.0; 4]),
            entry(Some([[0.25, 0.5], [0.0, 0.1]]), 0.0, [-3.0, 2.0, 0.0, 0.0]),
        ];
        let (bar, stresses) = intervals(&entries, [1.0, 0.1]).unwrap();
        let at = |iv: &[Interval], x| initial_state(iv, 1.0, x);
        assert_eq!(at(&bar, 0.1), (0.0, 1.0));
        assert_eq!(at(&bar, 0.3), (-3.0, 0.0));
        assert_eq!(at(&bar, 0.7), (0.0, 1.0));
        assert_eq!(at(&stresses[0], 0.3).0, -3.0);
        assert_eq!(at(&stresses[1], 0.3).0, 2.0);
        assert_eq!(at(&stresses[3], 0.3).0, 0.0);
        assert_eq!(at(&stresses[0], 0.7).0, 0.0);
    }

    #[test]
    fn entries_that_vary_along_y_or_move_it_have_no_exact_solution() {
        let part = entry(Some([[0.0, 1.0], [0.0, 0.05]]), 1.0, [0.0; 4]);
        assert!(intervals(&[part], [1.0, 0.1]).is_none());
        let mut lateral = entry(None, 0.0, [0.0; 4]);
        lateral.velocity[1] = Value::Number(1.0);
        assert!(intervals(&[lateral], [1.0, 0.1]).is_none());
        let sheared = entry(None, 0.0, [0.0, 0.0, 1.0, 0.0]);
        assert!(intervals(&[sheared], [1.0, 0.1]).is_none());
    }
}
