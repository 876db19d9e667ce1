//! Classical collocated corrected SPH, the baseline Taylor-SPH is measured
//! against: the real particles only (no virtual particles), the same corrected
//! gradient (eq. 31-32) from the real particles onto themselves, and the
//! semi-discrete system
//!
//!   sigma_t = E (1 - D) v_x + S_sigma,  v_t = sigma_x / rho,
//!   eps_t = v_x,  kappa_t = kappa_dot,  D = D(kappa),
//!
//! integrated by a standard Runge-Kutta method: classical RK4, or Heun's
//! second-order method (RK2). The essential conditions are imposed on the
//! prescribed unknown at every stage time. This is the "SPH with standard time
//! integrators" of the paper's introduction and of Idder, Mabssout & Herreros
//! (2015), which compares against corrected SPH with RK4.

use super::taylor::{end_step, impose_ends};
use super::{Failed, SchemeError, StepInfo};
use crate::boundary::Boundary;
use crate::material::Material;
use crate::operators::Stencils;
use crate::state::BarState;

/// The Runge-Kutta method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RungeKutta {
    /// Heun's method: k1 = L(U), k2 = L(U + dt k1), U + dt (k1 + k2) / 2.
    Heun2,
    /// Classical fourth-order Runge-Kutta.
    Classical4,
}

impl RungeKutta {
    /// Stage nodes c_k, the coefficient a_k of the previous stage rate, and the
    /// weights b_k (both tableaux are of the form U_k = U + dt a_k K_{k-1}).
    fn tableau(self) -> (&'static [f64], &'static [f64], &'static [f64]) {
        match self {
            RungeKutta::Heun2 => (&[0.0, 1.0], &[0.0, 1.0], &[0.5, 0.5]),
            RungeKutta::Classical4 => (
                &[0.0, 0.5, 0.5, 1.0],
                &[0.0, 0.5, 0.5, 1.0],
                &[1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
            ),
        }
    }
}

/// Time derivatives of the integrated fields at the real particles.
#[derive(Debug, Clone)]
struct Rates {
    sigma: Vec<f64>,
    v: Vec<f64>,
    eps: Vec<f64>,
    kappa: Vec<f64>,
}

impl Rates {
    fn zeros(n: usize) -> Self {
        Self {
            sigma: vec![0.0; n],
            v: vec![0.0; n],
            eps: vec![0.0; n],
            kappa: vec![0.0; n],
        }
    }
}

/// Collocated corrected SPH with a Runge-Kutta integrator.
#[derive(Debug, Clone)]
pub struct CollocatedScheme {
    dt: f64,
    method: RungeKutta,
    material: Material,
    left: Boundary,
    right: Boundary,
    positions: Vec<f64>,
    real_to_real: Stencils<1>,
    bounds: (f64, f64),
    stage: BarState,
    rates: Vec<Rates>,
    next: BarState,
}

impl CollocatedScheme {
    /// A scheme of step `dt` on the real particles at `positions`, with the
    /// corrected stencils of the real particles onto themselves.
    pub fn new(
        dt: f64,
        method: RungeKutta,
        material: Material,
        (left, right): (Boundary, Boundary),
        positions: Vec<f64>,
        real_to_real: Stencils<1>,
        bounds: (f64, f64),
    ) -> Self {
        let n = positions.len();
        let stages = method.tableau().0.len();
        Self {
            dt,
            method,
            material,
            left,
            right,
            positions,
            real_to_real,
            bounds,
            stage: BarState::zeros(n),
            rates: (0..stages).map(|_| Rates::zeros(n)).collect(),
            next: BarState::zeros(n),
        }
    }

    /// The stencils of the real particles onto themselves.
    pub fn real_to_real(&self) -> &Stencils<1> {
        &self.real_to_real
    }

    /// Bytes of the work arrays: a stage state, the next state, the stage rates.
    pub fn work_bytes(&self) -> usize {
        let n = self.positions.len();
        2 * n * (5 * 8 + 1) + self.rates.len() * 4 * n * 8
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The rates of `state` (the semi-discrete right-hand side).
    fn rhs(material: &Material, op: &Stencils<1>, state: &BarState, out: &mut Rates) {
        let e = material.young_modulus();
        let inv_rho = 1.0 / material.density();
        for i in 0..state.sigma.len() {
            let dv = op.derivative_at(i, &state.velocity, state.velocity[i]);
            let dsigma = op.derivative_at(i, &state.sigma, state.sigma[i]);
            out.v[i] = inv_rho * dsigma;
            if state.failed[i] {
                out.sigma[i] = 0.0;
                out.eps[i] = 0.0;
                out.kappa[i] = 0.0;
                continue;
            }
            let r = material.rates(state.sigma[i], state.kappa[i], state.damage[i]);
            out.sigma[i] = e * (1.0 - state.damage[i]) * dv + r.sigma;
            out.eps[i] = dv;
            out.kappa[i] = r.kappa;
        }
    }

    /// Advances `state` by one step, or leaves it untouched and says why not.
    pub fn step(&mut self, state: &mut BarState) -> Result<StepInfo, SchemeError> {
        let dt = self.dt;
        let t = state.time;
        let (nodes, a, b) = self.method.tableau();
        for k in 0..nodes.len() {
            self.stage.clone_from(state);
            if k > 0 {
                let prev = &self.rates[k - 1];
                let s = &mut self.stage;
                for i in 0..s.sigma.len() {
                    s.sigma[i] += dt * a[k] * prev.sigma[i];
                    s.velocity[i] += dt * a[k] * prev.v[i];
                    s.eps[i] += dt * a[k] * prev.eps[i];
                    s.kappa[i] += dt * a[k] * prev.kappa[i];
                    if !s.failed[i] {
                        s.damage[i] = self.material.damage(s.kappa[i]).max(state.damage[i]);
                    }
                }
            }
            impose_ends(&self.left, &self.right, &mut self.stage, t + nodes[k] * dt);
            let (done, rest) = self.rates.split_at_mut(k);
            let _ = done;
            Self::rhs(
                &self.material,
                &self.real_to_real,
                &self.stage,
                &mut rest[0],
            );
        }
        let next = &mut self.next;
        next.clone_from(state);
        let mut newly_failed = Vec::new();
        for i in 0..next.sigma.len() {
            let sum = |f: fn(&Rates) -> &Vec<f64>| -> f64 {
                self.rates.iter().zip(b).map(|(r, w)| w * f(r)[i]).sum()
            };
            next.velocity[i] += dt * sum(|r| &r.v);
            if state.failed[i] {
                continue;
            }
            next.sigma[i] += dt * sum(|r| &r.sigma);
            next.eps[i] += dt * sum(|r| &r.eps);
            next.kappa[i] += dt * sum(|r| &r.kappa);
            next.damage[i] = self.material.damage(next.kappa[i]).max(state.damage[i]);
            if self
                .material
                .fails_within(next.sigma[i], next.kappa[i], next.damage[i], dt)
            {
                next.failed[i] = true;
                next.sigma[i] = 0.0;
                next.damage[i] = 1.0;
                newly_failed.push(Failed::of(state, i));
            }
        }
        let t_next = (state.step + 1) as f64 * dt;
        end_step(
            (&self.left, &self.right),
            (state, next, t_next),
            (&self.positions, self.bounds),
            true,
            newly_failed,
        )
    }
}
