//! The work arrays of one worker, reused block after block, step after step.

use crate::dimension::{Dim, Dimension};

/// One array per component, each of `len` values.
fn arrays(count: usize, len: usize) -> Vec<Vec<f64>> {
    (0..count).map(|_| vec![0.0; len]).collect()
}

/// The work arrays of one worker (the inelastic ones empty for an elastic
/// body). Gradients are stored component by component: `grad_v[a * D + b]`
/// holds ∂v_a/∂x_b, `grad_stress[c * D + b]` ∂σ_c/∂x_b.
#[derive(Debug, Clone, Default)]
pub(super) struct Scratch {
    /// At the block's virtual particles: U^n and its gradients interpolated
    /// (eq. 33; ∇v^n is also what A^n - A^{n+1/2} multiplies), D^n, κ^n (then
    /// κ^{n+1/2}) and the rates at t^n interpolated, and the half-step fields.
    pub(super) stress: Vec<Vec<f64>>,
    pub(super) velocity: Vec<Vec<f64>>,
    pub(super) grad_stress: Vec<Vec<f64>>,
    pub(super) grad_v: Vec<Vec<f64>>,
    pub(super) damage: Vec<f64>,
    pub(super) kappa: Vec<f64>,
    pub(super) source: Vec<Vec<f64>>,
    pub(super) kappa_rate: Vec<f64>,
    pub(super) stress_half: Vec<Vec<f64>>,
    pub(super) velocity_half: Vec<Vec<f64>>,
    pub(super) damage_half: Vec<f64>,
    pub(super) source_half: Vec<Vec<f64>>,
    pub(super) kappa_rate_half: Vec<f64>,
    /// At its real particles, the half-step fields interpolated (eq. 34).
    pub(super) at_real: AtReal,
    /// Which points of a pass are quiet, at rest (`Model::at_rest`) and not
    /// failed: 1, else 0.
    pub(super) rest: Vec<u8>,
}

/// The gathers of the second step at a block's real particles, and the
/// dissipation of its new state.
#[derive(Debug, Clone, Default)]
pub(super) struct AtReal {
    pub(super) stress: Vec<Vec<f64>>,
    pub(super) velocity: Vec<Vec<f64>>,
    pub(super) grad_stress: Vec<Vec<f64>>,
    pub(super) grad_v: Vec<Vec<f64>>,
    pub(super) grad_v_now: Vec<Vec<f64>>,
    pub(super) damage: Vec<f64>,
    pub(super) source: Vec<Vec<f64>>,
    pub(super) kappa_rate: Vec<f64>,
    /// The dissipation rate of each particle of the new state (where flowing).
    pub(super) dissipation: Vec<f64>,
    /// The damage rate there, between two passes of the model.
    pub(super) damage_rate: Vec<f64>,
}

impl Scratch {
    /// The arrays of a block of at most `virtuals` virtual and `reals` real
    /// particles in D dimensions.
    pub(super) fn new<const D: usize>(inelastic: bool, (virtuals, reals): (usize, usize)) -> Self
    where
        Dim<D>: Dimension<D>,
    {
        let n = Dim::<D>::STRESS.len();
        let some = |len: usize| if inelastic { len } else { 0 };
        Self {
            stress: arrays(n, virtuals),
            velocity: arrays(D, virtuals),
            grad_stress: arrays(n * D, virtuals),
            grad_v: arrays(D * D, virtuals),
            damage: vec![0.0; some(virtuals)],
            kappa: vec![0.0; some(virtuals)],
            source: arrays(n, some(virtuals)),
            kappa_rate: vec![0.0; some(virtuals)],
            stress_half: arrays(n, virtuals),
            velocity_half: arrays(D, virtuals),
            damage_half: vec![0.0; some(virtuals)],
            source_half: arrays(n, some(virtuals)),
            kappa_rate_half: vec![0.0; some(virtuals)],
            at_real: AtReal {
                stress: arrays(n, reals),
                velocity: arrays(D, reals),
                grad_stress: arrays(n * D, reals),
                grad_v: arrays(D * D, reals),
                grad_v_now: arrays(D * D, some(reals)),
                damage: vec![0.0; some(reals)],
                source: arrays(n, some(reals)),
                kappa_rate: vec![0.0; some(reals)],
                dissipation: vec![0.0; some(reals)],
                damage_rate: vec![0.0; some(reals)],
            },
            rest: vec![0; some(virtuals.max(reals))],
        }
    }

    /// Bytes held on the heap.
    pub(super) fn bytes(&self) -> usize {
        let r = &self.at_real;
        let groups = [
            &self.stress,
            &self.velocity,
            &self.grad_stress,
            &self.grad_v,
            &self.source,
            &self.stress_half,
            &self.velocity_half,
            &self.source_half,
            &r.stress,
            &r.velocity,
            &r.grad_stress,
            &r.grad_v,
            &r.grad_v_now,
            &r.source,
        ];
        let singles = [
            &self.damage,
            &self.kappa,
            &self.kappa_rate,
            &self.damage_half,
            &self.kappa_rate_half,
            &r.damage,
            &r.kappa_rate,
            &r.dissipation,
            &r.damage_rate,
        ];
        groups
            .iter()
            .flat_map(|g| g.iter())
            .chain(singles)
            .map(|a| a.capacity() * 8)
            .sum::<usize>()
            + self.rest.capacity()
    }
}
