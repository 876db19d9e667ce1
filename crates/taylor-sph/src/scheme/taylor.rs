//! The two-step Taylor scheme of the paper (eq. 16-23) with the corrected SPH
//! space discretisation (eq. 33-34), for the 1D bar
//!
//!   sigma_t - E (1 - D) v_x = S_sigma,   v_t - sigma_x / rho = 0   (eq. 12-14).
//!
//! First step (eq. 19, 33), at the virtual particles:
//!   U^{n+1/2} = U^n + dt/2 (S - A U_x)^n,
//! with U^n and U_x^n interpolated from the real particles (eq. 27, 31).
//!
//! Second step (eq. 23, 34), at the real particles:
//!   U^{n+1} = U^n + dt (S^{n+1/2} + A^n U_x^n - A^{n+1/2} U_x^n - A^n U_x^{n+1/2}),
//! with the half-step fields interpolated from the virtual particles.
//!
//! Only the row of sigma carries a varying coefficient, -E (1 - D); the row of v
//! has the constant -1/rho, so its A^n - A^{n+1/2} term vanishes.

use crate::boundary::{Boundary, Prescribed};
use crate::operators::Stencils;
use crate::state::BarState;
use thiserror::Error;

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// Steps taken after this one.
    pub step: u64,
    /// Time reached (s).
    pub time: f64,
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
    density: f64,
    modulus: f64,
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
    sigma_half: Vec<f64>,
    v_half: Vec<f64>,
    damage_half: Vec<f64>,
    /// v_x at t^n at the virtual particles, for the A^n - A^{n+1/2} term.
    dv_now: Vec<f64>,
    sigma_next: Vec<f64>,
    v_next: Vec<f64>,
}

impl TaylorScheme {
    /// A scheme of time step `dt` for a bar of real-particle `positions`,
    /// material `density` and `modulus` E, ends `left` and `right`, with the
    /// corrected stencils between the sets; results beyond `bounds` (|sigma|, |v|)
    /// count as divergence.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        dt: f64,
        density: f64,
        modulus: f64,
        (left, right): (Boundary, Boundary),
        positions: Vec<f64>,
        real_to_virtual: Stencils<1>,
        virtual_to_real: Stencils<1>,
        bounds: (f64, f64),
    ) -> Self {
        let nv = real_to_virtual.len();
        let nr = virtual_to_real.len();
        let work = Work {
            sigma_half: vec![0.0; nv],
            v_half: vec![0.0; nv],
            damage_half: vec![0.0; nv],
            dv_now: vec![0.0; nv],
            sigma_next: vec![0.0; nr],
            v_next: vec![0.0; nr],
        };
        Self {
            dt,
            density,
            modulus,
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
        let inv_rho = 1.0 / self.density;
        let e = self.modulus;
        let t_next = (state.step + 1) as f64 * dt;
        let w = &mut self.work;

        // First step, eq. 19 and 33: U^{n+1/2} at the virtual particles.
        let rv = &self.real_to_virtual;
        for k in 0..rv.len() {
            let sigma = rv.interpolate_at(k, &state.sigma);
            let v = rv.interpolate_at(k, &state.velocity);
            let damage = rv.interpolate_at(k, &state.damage);
            let dsigma = rv.derivative_at(k, &state.sigma, sigma);
            let dv = rv.derivative_at(k, &state.velocity, v);
            w.sigma_half[k] = sigma + 0.5 * dt * e * (1.0 - damage) * dv;
            w.v_half[k] = v + 0.5 * dt * inv_rho * dsigma;
            w.damage_half[k] = damage;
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
            let dv_now = vr.interpolate_at(i, &w.dv_now);
            let modulus_now = e * (1.0 - state.damage[i]);
            let modulus_half = e * (1.0 - vr.interpolate_at(i, &w.damage_half));
            w.sigma_next[i] = state.sigma[i]
                + dt * ((modulus_half - modulus_now) * dv_now + modulus_now * dv_half);
            w.v_next[i] = state.velocity[i] + dt * inv_rho * dsigma_half;
        }

        // Essential conditions at t^{n+1}.
        for (end, i) in [(&self.left, 0), (&self.right, last)] {
            let value = end.value(t_next);
            match end.prescribed() {
                Prescribed::Stress => w.sigma_next[i] = value,
                Prescribed::Velocity => w.v_next[i] = value,
            }
        }

        let step = state.step + 1;
        let (sigma_bound, v_bound) = self.bounds;
        for (quantity, values, bound) in [
            ("stress", &w.sigma_next, sigma_bound),
            ("velocity", &w.v_next, v_bound),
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
        std::mem::swap(&mut state.sigma, &mut w.sigma_next);
        std::mem::swap(&mut state.velocity, &mut w.v_next);
        state.step = step;
        state.time = t_next;
        Ok(StepInfo { step, time: t_next })
    }
}
