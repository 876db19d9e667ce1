//! The scratch arrays of a block cut into the slices that its loops read and
//! write, one per component, and the gathers into them.

use super::PerStress;
use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::operators::Stencils;
use crate::scheme::gather::value_and_gradient;
use std::ops::Range;

/// The slices `range` of component arrays, one per component.
#[inline(always)]
pub(super) fn parts<'a, C: Components<&'a [f64]>>(
    arrays: &'a [Vec<f64>],
    range: Range<usize>,
) -> C {
    C::from_fn(|c| &arrays[c][range.clone()])
}

/// The slices `range` of component arrays, one per component, to write.
#[inline(always)]
pub(super) fn parts_mut<'a, C: Components<&'a mut [f64]>>(
    arrays: &'a mut [Vec<f64>],
    range: Range<usize>,
) -> C {
    let mut arrays = arrays.iter_mut();
    C::from_fn(|_| &mut arrays.next().expect("one array per component")[range.clone()])
}

/// A field's gradient at a block's points: `grid[a][b][k]` = ∂f_a/∂x_b at k.
pub(super) type Grid<'a, const D: usize> = [[&'a [f64]; D]; D];

/// The slices `range` of the D x D arrays of a gradient of D components.
#[inline(always)]
pub(super) fn grid<const D: usize>(arrays: &[Vec<f64>], range: Range<usize>) -> [[&[f64]; D]; D] {
    std::array::from_fn(|a| std::array::from_fn(|b| &arrays[a * D + b][range.clone()]))
}

/// The gradient at point k of a D x D grid of arrays.
///
/// By index, not by `array::map`: the compiler left the nested `map` out of
/// line in the 3D half step, a call per point that kept its loop scalar.
#[inline(always)]
pub(super) fn at<const D: usize>(grid: &[[&[f64]; D]; D], k: usize) -> [[f64; D]; D] {
    std::array::from_fn(|a| std::array::from_fn(|b| grid[a][b][k]))
}

/// The stress and the velocity of the sources from `base`, with their
/// gradients, at the targets (eq. 33 and 34): into the arrays
/// `(σ, ∇σ)` and `(v, ∇v)`, as [`gather_components`] lays them out.
#[inline(always)]
pub(super) fn gather_stress_and_velocity<const D: usize>(
    stencils: &Stencils<D>,
    targets: Range<usize>,
    (base, stress, velocity): (usize, &[&[f64]], &[&[f64]]),
    (stress_out, grad_stress): (&mut [Vec<f64>], &mut [Vec<f64>]),
    (velocity_out, grad_v): (&mut [Vec<f64>], &mut [Vec<f64>]),
) {
    let fields = (base, stress);
    gather_components(stencils, targets.clone(), fields, stress_out, grad_stress);
    gather_components(stencils, targets, (base, velocity), velocity_out, grad_v);
}

/// The passes of a pointwise update over `0..n`: the range `near`, where the
/// interpolated rates are read (`true`), then the parts outside it, where
/// they are zeros.
#[inline(always)]
pub(super) fn near_first(near: &Range<usize>, n: usize) -> [(Range<usize>, bool); 3] {
    [
        (near.clone(), true),
        (0..near.start, false),
        (near.end..n, false),
    ]
}

/// Value and gradient of each of the component fields `fields` (of the
/// sources from `base`) at the targets, into `values` and `gradients`
/// (component c's gradient along b in `gradients[c * D + b]`).
#[inline(always)]
fn gather_components<const D: usize>(
    stencils: &Stencils<D>,
    targets: Range<usize>,
    (base, fields): (usize, &[&[f64]]),
    values: &mut [Vec<f64>],
    gradients: &mut [Vec<f64>],
) {
    let n = targets.len();
    for ((field, value), gradient) in fields.iter().zip(values).zip(gradients.chunks_mut(D)) {
        value_and_gradient(
            stencils,
            targets.clone(),
            base,
            field,
            &mut value[..n],
            parts_mut(gradient, 0..n),
        );
    }
}

/// The fields interpolated at a block's points, and their gradients, to read.
pub(super) struct Gathered<'a, const D: usize>
where
    Dim<D>: Dimension<D>,
{
    pub(super) stress: PerStress<D, &'a [f64]>,
    pub(super) velocity: [&'a [f64]; D],
    pub(super) grad_v: [[&'a [f64]; D]; D],
    pub(super) grad_stress: PerStress<D, [&'a [f64]; D]>,
}

impl<'a, const D: usize> Gathered<'a, D>
where
    Dim<D>: Dimension<D>,
{
    /// The first `n` points of the arrays `(stress, velocity, ∇v, ∇σ)`.
    #[inline(always)]
    pub(super) fn new(
        [stress, velocity, grad_v, grad_stress]: [&'a [Vec<f64>]; 4],
        n: usize,
    ) -> Self {
        Gathered {
            stress: parts(stress, 0..n),
            velocity: parts(velocity, 0..n),
            grad_v: grid::<D>(grad_v, 0..n),
            grad_stress: PerStress::<D, [&[f64]; D]>::from_fn(|c| {
                parts(&grad_stress[c * D..], 0..n)
            }),
        }
    }

    /// σ at point k.
    #[inline(always)]
    pub(super) fn stress(&self, k: usize) -> Tensor<D> {
        Tensor::<D>::from_fn(|c| self.stress[c][k])
    }

    /// v at point k.
    #[inline(always)]
    pub(super) fn velocity(&self, k: usize) -> [f64; D] {
        std::array::from_fn(|a| self.velocity[a][k])
    }

    /// ∇v at point k.
    #[inline(always)]
    pub(super) fn grad_v(&self, k: usize) -> [[f64; D]; D] {
        at(&self.grad_v, k)
    }

    /// div σ at point k.
    #[inline(always)]
    pub(super) fn div_stress(&self, k: usize) -> [f64; D] {
        Dim::<D>::divergence(&PerStress::<D, [f64; D]>::from_fn(|c| {
            std::array::from_fn(|b| self.grad_stress[c][b][k])
        }))
    }
}

/// The parts `range` of slices, one per component.
#[inline(always)]
pub(super) fn cut<'a, C: Components<&'a [f64]>>(parts: C, range: &Range<usize>) -> C {
    let mut parts = parts.into_iter();
    C::from_fn(|_| &parts.next().expect("one slice per component")[range.clone()])
}

/// The parts `range` of mutable slices, one per component.
#[inline(always)]
pub(super) fn cut_mut<'a, C: Components<&'a mut [f64]>>(parts: C, range: &Range<usize>) -> C {
    let mut parts = parts.into_iter();
    C::from_fn(|_| &mut parts.next().expect("one slice per component")[range.clone()])
}

/// Shared slices, one per component, copied from `parts`.
#[inline(always)]
pub(super) fn shared<'b, C: Components<&'b [f64]>>(parts: &[&'b [f64]]) -> C {
    C::from_fn(|c| parts[c])
}

/// Mutable slices, one per component, reborrowed from `parts`.
#[inline(always)]
pub(super) fn reborrow<'b, const D: usize, C: Components<&'b mut [f64]>>(
    parts: &'b mut [&mut [f64]],
) -> C {
    let mut parts = parts.iter_mut();
    C::from_fn(|_| &mut **parts.next().expect("one slice per component"))
}
