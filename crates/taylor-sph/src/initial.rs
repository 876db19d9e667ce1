//! Initial fields of a body: entries over boxes of it (or all of it), each
//! field a number or a formula of the position; a later entry overrides an
//! earlier one where they overlap. A particle on a face of an entry's box
//! inside the body takes the entry's values, or, for an entry whose faces are
//! [`Faces::Mean`] (a bar's intervals), the mean of the fields on the cells
//! around it (`NOTES.md`, point 6).

use crate::dimension::{Dim, Dimension};
use crate::formula::Value;
use crate::geometry::AXES;

/// Relative tolerance (of the body's largest size) within which a point
/// counts as on the face of an entry's box.
const ON_FACE_TOLERANCE: f64 = 1e-9;

/// What a particle on a face of an entry's box takes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Faces {
    /// The entry's values: the box is closed.
    #[default]
    Inside,
    /// The mean over the cells around the particle of the values each side
    /// takes: half the entry's on a face inside the body, as at a jump of the
    /// bar's intervals.
    Mean,
}

/// One `[[initial]]` entry: the fields it sets on its box.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialRegion<const D: usize> {
    /// From, to along each axis (m); the whole body if left out.
    pub region: Option<[[f64; 2]; D]>,
    /// What a particle on its faces takes.
    pub faces: Faces,
    /// The velocity components (m/s).
    pub velocity: [Value; D],
    /// The stress components (Pa, tension positive), in the order of
    /// [`crate::dimension::Dimension::STRESS`].
    pub stress: Vec<Value>,
}

impl<const D: usize> InitialRegion<D>
where
    Dim<D>: Dimension<D>,
{
    /// The fields `given` (by their scenario keys: `vx`, `sxx`, ...) over the
    /// whole body, the others zero. Panics on a key the dimension has not: a
    /// scenario built in code names its fields.
    pub fn with(given: &[(&str, Value)]) -> Self {
        let mut entry = Self::zero(Dim::<D>::STRESS.len());
        for (key, value) in given {
            let velocity = ["vx", "vy", "vz"][..D].iter().position(|v| v == key);
            let stress = Dim::<D>::STRESS_KEYS.iter().position(|s| s == key);
            match (velocity, stress) {
                (Some(a), _) => entry.velocity[a] = value.clone(),
                (None, Some(c)) => entry.stress[c] = value.clone(),
                (None, None) => panic!("`{key}` is not a field of a body of {D} dimensions"),
            }
        }
        entry
    }
}

impl<const D: usize> InitialRegion<D> {
    /// Zero fields over the whole body, with `stresses` stress components.
    pub fn zero(stresses: usize) -> Self {
        Self {
            region: None,
            faces: Faces::Inside,
            velocity: std::array::from_fn(|_| Value::default()),
            stress: vec![Value::default(); stresses],
        }
    }

    /// Whether the entry holds the side `cell` of `p` (bit a of `cell`: the
    /// side of larger x_a), within `tol` (m).
    fn holds(&self, p: &[f64; D], cell: usize, tol: f64) -> bool {
        let Some(range) = &self.region else {
            return true;
        };
        (0..D).all(|a| {
            let [lo, hi] = range[a];
            match (self.faces, cell >> a & 1 == 1) {
                (Faces::Inside, _) => p[a] >= lo - tol && p[a] <= hi + tol,
                (Faces::Mean, true) => p[a] >= lo - tol && p[a] < hi - tol,
                (Faces::Mean, false) => p[a] > lo + tol && p[a] <= hi + tol,
            }
        })
    }

    /// Its fields at `p`: the velocity, then the stress.
    fn eval(&self, p: &[f64; D]) -> Vec<f64> {
        let vars: Vec<(&str, f64)> = AXES[..D].iter().copied().zip(*p).collect();
        self.velocity
            .iter()
            .chain(&self.stress)
            .map(|v| v.eval(&vars))
            .collect()
    }
}

/// The initial velocity and stress (in that order, one value per component)
/// at a real particle at `p` of a body of `size` with the cells `around`
/// ([`crate::geometry::Lattice::around`]): on each cell's side, the last
/// entry that holds it; the mean over the cells where they differ, zero
/// where none holds.
pub fn initial_fields<const D: usize>(
    entries: &[InitialRegion<D>],
    size: [f64; D],
    p: [f64; D],
    around: u8,
    count: usize,
) -> Vec<f64> {
    let tol = ON_FACE_TOLERANCE * size.iter().fold(0.0f64, |m, &l| m.max(l));
    let winner = |cell: usize| entries.iter().rposition(|e| e.holds(&p, cell, tol));
    let cells: Vec<usize> = (0..8).filter(|c| around >> c & 1 == 1).collect();
    let first = winner(cells[0]);
    let values = |w: Option<usize>| w.map_or(vec![0.0; count], |k| entries[k].eval(&p));
    if cells.iter().all(|&c| winner(c) == first) {
        return values(first);
    }
    let mut sum = vec![0.0; count];
    for &c in &cells {
        for (s, v) in sum.iter_mut().zip(values(winner(c))) {
            *s += v;
        }
    }
    sum.iter().map(|s| s / cells.len() as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formula::Formula;

    fn interval(from: f64, to: f64, velocity: f64, stress: f64) -> InitialRegion<1> {
        InitialRegion {
            region: Some([[from, to]]),
            faces: Faces::Mean,
            velocity: [Value::Number(velocity)],
            stress: vec![Value::Number(stress)],
        }
    }

    /// The state of a bar of length 1 with 11 particles at x.
    fn bar(entries: &[InitialRegion<1>], x: f64) -> (f64, f64) {
        let around = if x == 0.0 {
            2
        } else if x == 1.0 {
            1
        } else {
            3
        };
        let v = initial_fields(entries, [1.0], [x], around, 2);
        (v[1], v[0])
    }

    #[test]
    fn interior_ends_of_a_bars_intervals_take_the_mean_and_bar_ends_are_inside() {
        let ivs = [interval(0.0, 0.5, -5.0, 2.0)];
        assert_eq!(bar(&ivs, 0.0), (2.0, -5.0));
        assert_eq!(bar(&ivs, 0.25), (2.0, -5.0));
        assert_eq!(bar(&ivs, 0.5), (1.0, -2.5));
        assert_eq!(bar(&ivs, 0.5 + 1e-14), (1.0, -2.5));
        assert_eq!(bar(&ivs, 0.75), (0.0, 0.0));
        let touching = [interval(0.2, 0.4, 1.0, 0.0), interval(0.4, 1.0, 3.0, 0.0)];
        assert_eq!(bar(&touching, 0.4).1, 2.0);
        assert_eq!(bar(&touching, 1.0).1, 3.0);
        assert_eq!(bar(&touching, 0.2).1, 0.5);
    }

    #[test]
    fn later_entries_override_earlier_ones_and_formulas_read_x_and_y() {
        let mut whole = InitialRegion::<2>::zero(4);
        whole.velocity[0] = Value::Number(1.0);
        let mut part = InitialRegion::<2>::zero(4);
        part.region = Some([[0.0, 0.5], [0.0, 0.1]]);
        part.stress[0] = Value::Formula(Formula::parse("2 * x + y").unwrap());
        let entries = [whole, part];
        let inside = initial_fields(&entries, [1.0, 0.1], [0.5, 0.1], 0b0011, 6);
        assert_eq!(inside, [0.0, 0.0, 1.1, 0.0, 0.0, 0.0]);
        let outside = initial_fields(&entries, [1.0, 0.1], [0.75, 0.05], 0b1111, 6);
        assert_eq!(outside, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }
}
