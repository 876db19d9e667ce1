//! The state of a body at one time: the unknowns and internal variables at the
//! real particles, one array per component (structure of arrays).

use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::material::Point;
use std::ops::Range;

/// The fields at the real particles at time `time`, after `step` steps: the
/// physics of the body and nothing else. The integrator is separate: a state
/// can be saved and restored.
///
/// The fields are read through accessors and written through
/// [`State::fields_mut`], which gives the state a new revision: a scheme
/// keeps what it found at a state (the material rates) with the revision it
/// found it at, and finds it again for a state of another.
#[derive(Clone)]
pub struct State<const D: usize> {
    /// Number of steps taken.
    pub step: u64,
    /// Time of the state (s).
    pub time: f64,
    pub(crate) velocity: [Vec<f64>; D],
    pub(crate) stress: Vec<Vec<f64>>,
    pub(crate) strain: Vec<Vec<f64>>,
    pub(crate) kappa: Vec<f64>,
    pub(crate) damage: Vec<f64>,
    pub(crate) failed: Vec<bool>,
    /// Which writing of the fields this is: unique to the fields written by
    /// one step or one [`State::fields_mut`] (a copy keeps it).
    pub(crate) revision: u64,
}

/// A revision that no state has had before.
pub(crate) fn new_revision() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// Whether κ and D are +0 (their bits all zero: -0 and NaN are not) and none
/// has failed at every particle: none has ever flowed there. Folds of the
/// bits with `|`, which vectorise.
pub(crate) fn pristine(kappa: &[f64], damage: &[f64], failed: &[bool]) -> bool {
    let bits = |values: &[f64]| values.iter().fold(0u64, |bits, x| bits | x.to_bits());
    bits(kappa) | bits(damage) == 0 && !failed.contains(&true)
}

/// The fields of a [`State`], to write.
#[derive(Debug)]
pub struct FieldsMut<'a, const D: usize> {
    /// Velocity components v_a (m/s).
    pub velocity: &'a mut [Vec<f64>; D],
    /// Stress components, in the order of [`Dimension::STRESS`] (Pa, tension
    /// positive).
    pub stress: &'a mut [Vec<f64>],
    /// Total strain components, in the order of [`Dimension::STRAIN`].
    pub strain: &'a mut [Vec<f64>],
    /// Accumulated viscoplastic strain κ.
    pub kappa: &'a mut [f64],
    /// Damage D in [0, 1]; it scales the stiffness, (1 - D) C (eq. 10).
    pub damage: &'a mut [f64],
    /// Whether each particle has failed (D = 1, no stress, material state frozen).
    pub failed: &'a mut [bool],
}

impl<const D: usize> std::fmt::Debug for State<D> {
    /// The step, time and fields (the revision aside: two states of equal
    /// fields print alike).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("State")
            .field("step", &self.step)
            .field("time", &self.time)
            .field("velocity", &self.velocity)
            .field("stress", &self.stress)
            .field("strain", &self.strain)
            .field("kappa", &self.kappa)
            .field("damage", &self.damage)
            .field("failed", &self.failed)
            .finish()
    }
}

impl<const D: usize> PartialEq for State<D> {
    /// The same step, time and fields (the revision aside).
    fn eq(&self, other: &Self) -> bool {
        self.step == other.step
            && self.time == other.time
            && self.velocity == other.velocity
            && self.stress == other.stress
            && self.strain == other.strain
            && self.kappa == other.kappa
            && self.damage == other.damage
            && self.failed == other.failed
    }
}

impl<const D: usize> State<D>
where
    Dim<D>: Dimension<D>,
{
    /// The state at t = 0 with all fields zero on `n` particles.
    pub fn zeros(n: usize) -> Self {
        let components = |count: usize| (0..count).map(|_| vec![0.0; n]).collect();
        Self {
            step: 0,
            time: 0.0,
            velocity: std::array::from_fn(|_| vec![0.0; n]),
            stress: components(Dim::<D>::STRESS.len()),
            strain: components(Dim::<D>::STRAIN.len()),
            kappa: vec![0.0; n],
            damage: vec![0.0; n],
            failed: vec![false; n],
            revision: new_revision(),
        }
    }

    /// The point of particle `i`, as a material model reads it (no damage
    /// where failed).
    #[inline]
    pub fn point(&self, i: usize) -> Point<D> {
        Point {
            stress: Tensor::<D>::from_fn(|c| self.stress[c][i]),
            kappa: self.kappa[i],
            damage: if self.failed[i] { 0.0 } else { self.damage[i] },
        }
    }
}

impl<const D: usize> State<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.kappa.len()
    }

    /// Whether the state has no particle.
    pub fn is_empty(&self) -> bool {
        self.kappa.is_empty()
    }

    /// [`pristine`] at the particles `p`.
    pub(crate) fn is_pristine(&self, p: Range<usize>) -> bool {
        pristine(
            &self.kappa[p.clone()],
            &self.damage[p.clone()],
            &self.failed[p],
        )
    }

    /// Velocity components v_a (m/s).
    pub fn velocity(&self) -> &[Vec<f64>; D] {
        &self.velocity
    }

    /// Stress components, in the order of [`Dimension::STRESS`] (Pa, tension
    /// positive).
    pub fn stress(&self) -> &[Vec<f64>] {
        &self.stress
    }

    /// Total strain components, in the order of [`Dimension::STRAIN`].
    pub fn strain(&self) -> &[Vec<f64>] {
        &self.strain
    }

    /// Accumulated viscoplastic strain κ.
    pub fn kappa(&self) -> &[f64] {
        &self.kappa
    }

    /// Damage D.
    pub fn damage(&self) -> &[f64] {
        &self.damage
    }

    /// Whether each particle has failed.
    pub fn failed(&self) -> &[bool] {
        &self.failed
    }

    /// The fields, to write, under a new revision.
    pub fn fields_mut(&mut self) -> FieldsMut<'_, D> {
        self.revision = new_revision();
        FieldsMut {
            velocity: &mut self.velocity,
            stress: &mut self.stress,
            strain: &mut self.strain,
            kappa: &mut self.kappa,
            damage: &mut self.damage,
            failed: &mut self.failed,
        }
    }

    /// Bytes held on the heap by the fields.
    pub fn heap_bytes(&self) -> usize {
        let arrays = |v: &[Vec<f64>]| v.iter().map(|a| a.capacity() * 8).sum::<usize>();
        arrays(&self.velocity)
            + arrays(&self.stress)
            + arrays(&self.strain)
            + (self.kappa.capacity() + self.damage.capacity()) * 8
            + self.failed.capacity()
    }
}

#[cfg(test)]
mod tests {
    use super::State;
    use proptest::prelude::*;

    proptest! {
        /// Pristine only where κ and D are +0 and none has failed: one -0,
        /// NaN or the least positive double in κ or in D, or one failed
        /// particle, anywhere in the range (in whole chunks of lanes or the
        /// rest), and it is not; outside the range, it still is.
        #[test]
        fn a_range_is_pristine_only_where_every_internal_variable_is_plus_zero(
            len in 1usize..40,
            at in 0usize..40,
            odd in 0usize..7,
        ) {
            let mut state = State::<2>::zeros(len + 1);
            prop_assert!(state.is_pristine(0..len + 1));
            let at = at % (len + 1);
            let f = state.fields_mut();
            let values = [-0.0, f64::NAN, f64::from_bits(1)];
            match odd {
                0..3 => f.kappa[at] = values[odd],
                3..6 => f.damage[at] = values[odd - 3],
                _ => f.failed[at] = true,
            }
            prop_assert!(!state.is_pristine(0..len + 1));
            let other = if at == 0 { 1..len + 1 } else { 0..at };
            prop_assert!(state.is_pristine(other));
        }
    }
}
