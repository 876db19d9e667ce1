//! One material point driven along a history of the velocity gradient by the
//! two steps of the Taylor scheme (eq. 19 and 23 with ∇v prescribed), with
//! the updates of [`crate::balance`]: used to verify the models against
//! closed forms, and the bodies in homogeneous deformation against it.

use super::{Material, Model, Point};
use crate::balance::{Balance, HalfStepTerms};
use crate::dimension::{Dim, Dimension, Strain, Tensor};
use crate::material::SourceIntegration;

/// The state of one material point in D dimensions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointState<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// Time (s).
    pub t: f64,
    /// Stress (Pa).
    pub stress: Tensor<D>,
    /// Total strain.
    pub strain: Strain<D>,
    /// Accumulated viscoplastic strain.
    pub kappa: f64,
    /// Damage.
    pub damage: f64,
    /// Whether the point has failed.
    pub failed: bool,
}

impl<const D: usize> Default for PointState<D>
where
    Dim<D>: Dimension<D>,
{
    /// At rest at t = 0: every field zero.
    fn default() -> Self {
        Self {
            t: 0.0,
            stress: Tensor::<D>::default(),
            strain: Strain::<D>::default(),
            kappa: 0.0,
            damage: 0.0,
            failed: false,
        }
    }
}

/// Advances `state` by one step dt under the velocity gradient
/// `grad_v(t)` with the two-step Taylor scheme and the scenarios' default
/// source integration, `auto` ([`step_with`]).
pub fn step<const D: usize>(
    material: &Material,
    state: &mut PointState<D>,
    dt: f64,
    grad_v: impl Fn(f64) -> [[f64; D]; D],
) where
    Dim<D>: Dimension<D>,
{
    step_with(material, state, dt, grad_v, SourceIntegration::default());
}

/// Advances `state` by one step dt under the velocity gradient `grad_v(t)`
/// with the two-step Taylor scheme: a half step with the rates at t^n, then a
/// full step with the rates at t^{n+1/2} (eq. 19, 23; for a point, U_x is the
/// prescribed gradient); or, where `source` finds the point stiff at t^n,
/// backward Euler from the predictor σ^n + dt (1 - D^n) C : sym(∇v^{n+1/2})
/// (eq. I1), as the scheme's real particles take it.
pub fn step_with<const D: usize>(
    material: &Material,
    state: &mut PointState<D>,
    dt: f64,
    grad_v: impl Fn(f64) -> [[f64; D]; D],
    source: SourceIntegration,
) where
    Dim<D>: Dimension<D>,
{
    if state.failed {
        state.t += dt;
        return;
    }
    let balance = Balance::<D>::new(material.density(), material.elastic().stiffness::<D>());
    let point = Point {
        stress: state.stress,
        kappa: state.kappa,
        damage: state.damage,
    };
    let stiffness_now = balance.damaged(state.damage);
    let half_dt = 0.5 * dt;
    if material.stiff::<D>(state.kappa, source.horizon(dt)) {
        let grad_half = grad_v(state.t + half_dt);
        let predictor = Point {
            stress: Balance::<D>::full_step_stress(
                dt,
                &state.stress,
                None,
                &stiffness_now,
                &grad_half,
            ),
            ..point
        };
        let relaxed = material.relax(&predictor, dt);
        state.stress = relaxed.stress;
        state.strain = Balance::<D>::strain(dt, &state.strain, &grad_half);
        state.kappa = relaxed.kappa;
        finish(material, state, dt);
        return;
    }
    let now = material.rates(&point);
    let grad_now = grad_v(state.t);
    let kappa_half = state.kappa + half_dt * now.kappa;
    let damage_half = material.damage(kappa_half);
    let stress_half = Balance::<D>::half_step_stress(
        half_dt,
        &state.stress,
        Some(&now.source),
        &stiffness_now,
        &grad_now,
    );
    let half = material.rates(&Point {
        stress: stress_half,
        kappa: kappa_half,
        damage: damage_half,
    });
    let grad_half = grad_v(state.t + half_dt);
    let terms = HalfStepTerms {
        source: &half.source,
        stiffness: &balance.damaged(damage_half),
        grad_v: &grad_now,
    };
    state.stress =
        Balance::<D>::full_step_stress(dt, &state.stress, Some(terms), &stiffness_now, &grad_half);
    state.strain = Balance::<D>::strain(dt, &state.strain, &grad_half);
    state.kappa += dt * half.kappa;
    finish(material, state, dt);
}

/// The end of a step at a point of new stress and κ: D^{n+1} = max(D(κ), D^n),
/// the time, and failure, as the scheme's real particles take them.
fn finish<const D: usize>(material: &Material, state: &mut PointState<D>, dt: f64)
where
    Dim<D>: Dimension<D>,
{
    state.damage = material.damage(state.kappa).max(state.damage);
    state.t += dt;
    let after = Point {
        stress: state.stress,
        kappa: state.kappa,
        damage: state.damage,
    };
    if crate::material::fails_within(material, &after, &material.rates(&after), dt) {
        state.failed = true;
        state.stress = Tensor::<D>::default();
        state.damage = 1.0;
    }
}
