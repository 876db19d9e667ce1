//! The two-step Taylor scheme of the paper (eq. 16-23) with the corrected SPH
//! space discretisation (eq. 33-34), for the 1D bar
//!
//!   sigma_t - E (1 - D) v_x = S_sigma,   v_t - sigma_x / rho = 0   (eq. 12-14).
//!
//! First step (eq. 19, 33), at the virtual particles:
//!   U^{n+1/2} = U^n + dt/2 (S - A U_x)^n,
//! with U^n, S^n and U_x^n interpolated from the real particles (eq. 27, 31).
//!
//! Second step (eq. 23, 34), at the real particles:
//!   U^{n+1} = U^n + dt (S^{n+1/2} + A^n U_x^n - A^{n+1/2} U_x^n - A^n U_x^{n+1/2}),
//! with the half-step fields interpolated from the virtual particles.
//!
//! Only the row of sigma carries a varying coefficient, -E (1 - D); the row of v
//! has the constant -1/rho, so its A^n - A^{n+1/2} term vanishes. The internal
//! variables follow the same two steps: kappa^{n+1/2} = kappa^n + dt/2 kappa_dot^n
//! and kappa^{n+1} = kappa^n + dt kappa_dot^{n+1/2}, eps likewise with v_x; the
//! damage is D(kappa) (eq. 9) at each stage.

use crate::boundary::{Boundary, Prescribed};
use crate::material::Material;
use crate::operators::Stencils;
use crate::state::BarState;
use thiserror::Error;

/// What one step did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepInfo {
    /// Steps taken after this one.
    pub step: u64,
    /// Time reached (s).
    pub time: f64,
    /// Real particles that failed during this step.
    pub failed: Vec<usize>,
}

/// Why a step failed. The state passed to [`TaylorScheme::step`] is left as it
/// was before the step: the last good state.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SchemeError {
    /// A value became non-finite or ran away (beyond `bound`).
    #[error(
        "the solution diverged at step {step} (t = {time:.6e} s): {quantity} = {value:.6e} at x = {x:.6e} m \
         exceeds {bound:.3e}; the last finite state is at t = {last_time:.6e} s"
    )]
    Diverged {
        step: u64,
        time: f64,
        last_time: f64,
        x: f64,
        quantity: &'static str,
        value: f64,
        bound: f64,
    },
}

/// The scheme for one bar: operators, parameters and work arrays. It holds no
/// state of the bar between steps.
#[derive(Debug, Clone)]
pub struct TaylorScheme {
    dt: f64,
    material: Material,
    left: Boundary,
    right: Boundary,
    positions: Vec<f64>,
    real_to_virtual: Stencils<1>,
    virtual_to_real: Stencils<1>,
    /// Largest |sigma| and |v| that count as finite results.
    bounds: (f64, f64),
    work: Work,
}

/// Work arrays of one step, allocated once.
#[derive(Debug, Clone)]
struct Work {
    /// Rates at t^n at the real particles: S_sigma and kappa_dot.
    source_now: Vec<f64>,
    kappa_rate_now: Vec<f64>,
    /// Half-step fields at the virtual particles.
    sigma_half: Vec<f64>,
    v_half: Vec<f64>,
    damage_half: Vec<f64>,
    source_half: Vec<f64>,
    kappa_rate_half: Vec<f64>,
    /// v_x at t^n at the virtual particles, for the A^n - A^{n+1/2} term.
    dv_now: Vec<f64>,
    /// The next state at the real particles.
    next: BarState,
}

impl TaylorScheme {
    /// A scheme of time step `dt` for a bar of real-particle `positions` and
    /// `material`, with ends `left` and `right` and the corrected stencils between
    /// the sets; results beyond `bounds` (|sigma|, |v|) count as divergence.
    pub fn new(
        dt: f64,
        material: Material,
        (left, right): (Boundary, Boundary),
        positions: Vec<f64>,
        (real_to_virtual, virtual_to_real): (Stencils<1>, Stencils<1>),
        bounds: (f64, f64),
    ) -> Self {
        let nv = real_to_virtual.len();
        let nr = virtual_to_real.len();
        let work = Work {
            source_now: vec![0.0; nr],
            kappa_rate_now: vec![0.0; nr],
            sigma_half: vec![0.0; nv],
            v_half: vec![0.0; nv],
            damage_half: vec![0.0; nv],
            source_half: vec![0.0; nv],
            kappa_rate_half: vec![0.0; nv],
            dv_now: vec![0.0; nv],
            next: BarState::zeros(nr),
        };
        Self {
            dt,
            material,
            left,
            right,
            positions,
            real_to_virtual,
            virtual_to_real,
            bounds,
            work,
        }
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The stencils from the real to the virtual particles.
    pub fn real_to_virtual(&self) -> &Stencils<1> {
        &self.real_to_virtual
    }

    /// The stencils from the virtual to the real particles.
    pub fn virtual_to_real(&self) -> &Stencils<1> {
        &self.virtual_to_real
    }

    /// Advances `state` by one step, or leaves it untouched and says why not.
    pub fn step(&mut self, state: &mut BarState) -> Result<StepInfo, SchemeError> {
        let dt = self.dt;
        let material = &self.material;
        let inv_rho = 1.0 / material.density();
        let e = material.young_modulus();
        let t_next = (state.step + 1) as f64 * dt;
        let w = &mut self.work;

        // Rates at t^n at the real particles (zero where failed).
        for i in 0..state.sigma.len() {
            let r = if state.failed[i] {
                Default::default()
            } else {
                material.rates(state.sigma[i], state.kappa[i], state.damage[i])
            };
            w.source_now[i] = r.sigma;
            w.kappa_rate_now[i] = r.kappa;
        }

        // First step, eq. 19 and 33: U^{n+1/2} at the virtual particles.
        let rv = &self.real_to_virtual;
        for k in 0..rv.len() {
            let sigma = rv.interpolate_at(k, &state.sigma);
            let v = rv.interpolate_at(k, &state.velocity);
            let damage = rv.interpolate_at(k, &state.damage);
            let kappa = rv.interpolate_at(k, &state.kappa);
            let source = rv.interpolate_at(k, &w.source_now);
            let kappa_rate = rv.interpolate_at(k, &w.kappa_rate_now);
            let dsigma = rv.derivative_at(k, &state.sigma, sigma);
            let dv = rv.derivative_at(k, &state.velocity, v);
            let sigma_half = sigma + 0.5 * dt * (source + e * (1.0 - damage) * dv);
            let kappa_half = kappa + 0.5 * dt * kappa_rate;
            let damage_half = material.damage(kappa_half).max(damage).min(1.0);
            let r = if material.has_failed(kappa_half, damage_half) {
                Default::default()
            } else {
                material.rates(sigma_half, kappa_half, damage_half)
            };
            w.sigma_half[k] = sigma_half;
            w.v_half[k] = v + 0.5 * dt * inv_rho * dsigma;
            w.damage_half[k] = damage_half;
            w.source_half[k] = r.sigma;
            w.kappa_rate_half[k] = r.kappa;
            w.dv_now[k] = dv;
        }

        // Boundary values over the step: the prescribed unknown of each end,
        // centred in time between t^n and t^{n+1} (exact at C = 1, NOTES.md).
        let last = state.sigma.len() - 1;
        let centred = |end: &Boundary, i: usize| {
            let now = match end.prescribed() {
                Prescribed::Stress => state.sigma[i],
                Prescribed::Velocity => state.velocity[i],
            };
            (end.prescribed(), 0.5 * (now + end.value(t_next)))
        };
        let ends = [
            (0, centred(&self.left, 0)),
            (last, centred(&self.right, last)),
        ];

        // Second step, eq. 23 and 34: U^{n+1} at the real particles.
        let vr = &self.virtual_to_real;
        let next = &mut w.next;
        let mut newly_failed = Vec::new();
        for i in 0..vr.len() {
            let mut sigma_self = vr.interpolate_at(i, &w.sigma_half);
            let mut v_self = vr.interpolate_at(i, &w.v_half);
            for &(j, (which, value)) in &ends {
                if i == j {
                    match which {
                        Prescribed::Stress => sigma_self = value,
                        Prescribed::Velocity => v_self = value,
                    }
                }
            }
            let dsigma_half = vr.derivative_at(i, &w.sigma_half, sigma_self);
            let dv_half = vr.derivative_at(i, &w.v_half, v_self);
            next.velocity[i] = state.velocity[i] + dt * inv_rho * dsigma_half;
            if state.failed[i] {
                next.sigma[i] = 0.0;
                next.eps[i] = state.eps[i];
                next.kappa[i] = state.kappa[i];
                next.damage[i] = 1.0;
                next.failed[i] = true;
                continue;
            }
            let dv_now = vr.interpolate_at(i, &w.dv_now);
            let modulus_now = e * (1.0 - state.damage[i]);
            let modulus_half = e * (1.0 - vr.interpolate_at(i, &w.damage_half));
            let source_half = vr.interpolate_at(i, &w.source_half);
            next.sigma[i] = state.sigma[i]
                + dt * (source_half
                    + (modulus_half - modulus_now) * dv_now
                    + modulus_now * dv_half);
            next.eps[i] = state.eps[i] + dt * dv_half;
            let kappa = state.kappa[i] + dt * vr.interpolate_at(i, &w.kappa_rate_half);
            let damage = material.damage(kappa).max(state.damage[i]);
            next.kappa[i] = kappa;
            next.damage[i] = damage;
            next.failed[i] = material.fails_within(next.sigma[i], kappa, damage, dt);
            if next.failed[i] {
                next.sigma[i] = 0.0;
                next.damage[i] = 1.0;
                newly_failed.push(i);
            }
        }

        // Essential conditions at t^{n+1}.
        for (end, i) in [(&self.left, 0), (&self.right, last)] {
            let value = end.value(t_next);
            match end.prescribed() {
                Prescribed::Stress => next.sigma[i] = value,
                Prescribed::Velocity => next.velocity[i] = value,
            }
        }

        let step = state.step + 1;
        let (sigma_bound, v_bound) = self.bounds;
        for (quantity, values, bound) in [
            ("stress", &next.sigma, sigma_bound),
            ("velocity", &next.velocity, v_bound),
            ("strain", &next.eps, f64::MAX),
            ("kappa", &next.kappa, f64::MAX),
        ] {
            if let Some(i) = values
                .iter()
                .position(|x| !x.is_finite() || x.abs() > bound)
            {
                return Err(SchemeError::Diverged {
                    step,
                    time: t_next,
                    last_time: state.time,
                    x: self.positions[i],
                    quantity,
                    value: values[i],
                    bound,
                });
            }
        }
        next.step = step;
        next.time = t_next;
        std::mem::swap(state, next);
        Ok(StepInfo {
            step,
            time: t_next,
            failed: newly_failed,
        })
    }
}
