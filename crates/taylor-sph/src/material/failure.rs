//! When a material point fails: it has failed already, or its damage rate
//! carries it past the critical damage within the next step.

use super::{Model, Point, Rates};
use crate::dimension::{Dim, Dimension};

/// Whether a point of state `point` after a step, with rates `rates` there,
/// fails within the next step of length dt: it has failed already
/// ([`Model::has_failed`]), or its damage rate would carry it past the
/// critical damage within dt. Near complete damage the damage rate grows like
/// the effective overstress σ / (1 - D); an explicit step cannot follow it
/// there, and the point is at the end of its softening branch within the step
/// anyway: it fails now rather than overshoot.
#[inline]
pub fn fails_within<M: Model, const D: usize>(
    model: &M,
    point: &Point<D>,
    rates: &Rates<D>,
    dt: f64,
) -> bool
where
    Dim<D>: Dimension<D>,
{
    fails_at_rate(model, (point.kappa, point.damage), rates.damage, dt)
}

/// [`fails_within`] for a point of accumulated strain and damage
/// `(kappa, damage)` whose damage rate is `damage_rate`.
#[inline(always)]
pub(crate) fn fails_at_rate<M: Model>(
    model: &M,
    (kappa, damage): (f64, f64),
    damage_rate: f64,
    dt: f64,
) -> bool {
    // `|` and `&`, not `||` and `&&`: no branches, so that a loop over
    // points vectorises.
    let predicted = match model.damage_limits() {
        Some((threshold, critical)) => {
            (kappa >= threshold) & (damage + dt * damage_rate >= critical)
        }
        None => false,
    };
    model.has_failed(kappa, damage) | predicted
}
