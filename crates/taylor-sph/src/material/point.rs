//! One material point driven along a strain-rate history by the time scheme of
//! the bar (eq. 19 and 23 with v_x prescribed): used to verify the models
//! against closed forms.

use super::Material;

/// The state of one material point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointState {
    /// Time (s).
    pub t: f64,
    /// Stress (Pa).
    pub sigma: f64,
    /// Total strain.
    pub eps: f64,
    /// Accumulated viscoplastic strain.
    pub kappa: f64,
    /// Damage.
    pub damage: f64,
    /// Whether the point has failed.
    pub failed: bool,
}

/// Advances `state` by one step dt under the total strain rate `strain_rate(t)`
/// with the two-step Taylor scheme: a half step with the rates at t^n, then a
/// full step with the rates at t^{n+1/2} (eq. 19, 23; for a point, U_x is the
/// prescribed strain rate).
pub fn step(
    material: &Material,
    state: &mut PointState,
    dt: f64,
    strain_rate: impl Fn(f64) -> f64,
) {
    if state.failed {
        state.t += dt;
        return;
    }
    let e = material.young_modulus();
    let now = material.rates(state.sigma, state.kappa, state.damage);
    let rate_now = strain_rate(state.t);
    let modulus_now = e * (1.0 - state.damage);
    let kappa_half = state.kappa + 0.5 * dt * now.kappa;
    let damage_half = material.damage(kappa_half);
    let sigma_half = state.sigma + 0.5 * dt * (now.sigma + modulus_now * rate_now);
    let half = material.rates(sigma_half, kappa_half, damage_half);
    let rate_half = strain_rate(state.t + 0.5 * dt);
    let modulus_half = e * (1.0 - damage_half);
    state.sigma +=
        dt * (half.sigma + (modulus_half - modulus_now) * rate_now + modulus_now * rate_half);
    state.eps += dt * rate_half;
    state.kappa += dt * half.kappa;
    state.damage = material.damage(state.kappa).max(state.damage);
    state.t += dt;
    if material.fails_within(state.sigma, state.kappa, state.damage, dt) {
        state.failed = true;
        state.sigma = 0.0;
        state.damage = 1.0;
    }
}
