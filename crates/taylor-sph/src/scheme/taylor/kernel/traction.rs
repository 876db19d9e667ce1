//! The velocity gradients at particles of traction edges and faces: their
//! normal derivatives from the rates of the prescribed tractions, eq. 34 of
//! the boundary (`docs/plane-strain.md`), for elastic and inelastic bodies.

use super::{PerStress, StepContext};
use crate::boundary::Field;
use crate::dimension::{Components, Dim, Dimension};
use crate::scheme::taylor::blocks::Block;
use crate::scheme::taylor::scratch::Scratch;
use std::ops::Range;

/// The velocity gradients at the block's particles of traction edges, their
/// normal derivatives from the rates of the tractions
/// ([`Dimension::traction_gradient`]): `elastic(m, c, rate)` is the rate of
/// the elastic part C : sym(∇v) of stress component c at the block's particle
/// m whose prescribed stress rate is `rate`.
#[inline(always)]
pub(super) fn traction_gradients<const D: usize, Z, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    grad_v: &mut [Vec<f64>],
    elastic: impl Fn(usize, usize, f64) -> f64,
) where
    Dim<D>: Dimension<D>,
{
    let constraints = cx.constraints_in(&block.reals);
    for at_particle in constraints.chunk_by(|a, b| a.particle == b.particle) {
        let m = at_particle[0].particle - block.reals.start;
        let mut tractions = PerStress::<D, (u8, f64)>::from_fn(|_| (0, 0.0));
        for constraint in at_particle {
            if let Field::Stress(c) = constraint.field {
                tractions[c] = (constraint.axes, elastic(m, c, constraint.rate));
            }
        }
        if tractions.as_ref().iter().all(|&(axes, _)| axes == 0) {
            continue;
        }
        let mut g: [[f64; D]; D] =
            std::array::from_fn(|a| std::array::from_fn(|b| grad_v[a * D + b][m]));
        Dim::<D>::traction_gradient(cx.balance.stiffness(), &mut g, &tractions);
        for (a, row) in g.iter().enumerate() {
            for (b, g) in row.iter().enumerate() {
                grad_v[a * D + b][m] = *g;
            }
        }
    }
}

/// [`traction_gradients`] of an inelastic body. The second step's stress rate
/// (eq. 23) is S^{n+1/2} + (K^{n+1/2} - K^n) : sym(∇v^n) + K^n : sym(∇v^{n+1/2})
/// with K = (1 - D) C, so a prescribed rate σ̇_c asks of the elastic part
/// C : sym(∇v^{n+1/2}) the rate (σ̇_c - S_c - ((K^{n+1/2} - K^n) : sym(∇v^n))_c) /
/// (1 - D^n). Outside `near` the source and the change of stiffness are zero,
/// as the step takes them; a failed particle keeps the elastic rule.
#[inline(always)]
pub(super) fn inelastic_traction_gradients<const D: usize, Z, O>(
    cx: &StepContext<'_, D, Z, O>,
    block: &Block,
    scratch: &mut Scratch,
    near: &Range<usize>,
) where
    Dim<D>: Dimension<D>,
{
    let (balance, state, a) = (cx.balance, cx.state, block.reals.start);
    let r = &mut scratch.at_real;
    let (source, damage_half, grad_now) = (&r.source, &r.damage, &r.grad_v_now);
    traction_gradients(cx, block, &mut r.grad_v, |m, c, rate| {
        let (failed, damage) = (state.failed[a + m], state.damage[a + m]);
        let intact = 1.0 - damage;
        if failed || intact <= 0.0 {
            return rate;
        }
        let (s, change) = if near.contains(&m) {
            let k =
                Dim::<D>::difference(&balance.damaged(damage_half[m]), &balance.damaged(damage));
            let g: [[f64; D]; D] =
                std::array::from_fn(|i| std::array::from_fn(|j| grad_now[i * D + j][m]));
            (source[c][m], Dim::<D>::stress_rate(&k, &g)[c])
        } else {
            (0.0, 0.0)
        };
        (rate - s - change) / intact
    });
}
