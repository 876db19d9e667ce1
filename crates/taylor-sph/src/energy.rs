//! The energy account of a run: kinetic, stored elastic, dissipated, and the
//! work done through the ends.
//!
//! With the energy density e = rho v^2 / 2 + (1 - D) E eps_e^2 / 2, eq. 12-13
//! (with `NOTES.md`, point 1) give
//!   e_t = (sigma v)_x - sigma eps_vp_dot - E eps_e^2 D_dot / 2,
//! so that, integrated over the bar,
//!   K + U + Diss = K0 + U0 + W,
//! with the dissipation rate d = sigma eps_vp_dot + sigma^2 D_dot / (2 E (1 - D)^2) >= 0
//! and the power through the ends P = sigma(L) v(L) - sigma(0) v(0). The
//! integrals in space use the trapezoidal weights; those in time the trapezoidal
//! rule over the steps. A point that fails releases its stored energy, which is
//! counted as dissipated.

use crate::material::Material;
use crate::scheme::Failed;
use crate::state::BarState;
use rayon::prelude::*;
use serde::Serialize;

/// The energies (J per unit cross-section, i.e. J/m^2) at the end of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct EnergyAccount {
    /// Kinetic energy, int rho v^2 / 2.
    pub kinetic: f64,
    /// Stored elastic energy, int sigma^2 / (2 E (1 - D)).
    pub elastic: f64,
    /// Energy dissipated by viscoplastic flow and damage, and released by failures.
    pub dissipated: f64,
    /// Work done on the bar through its ends.
    pub boundary_work: f64,
    /// Kinetic plus elastic energy at t = 0.
    pub initial: f64,
    /// (kinetic + elastic + dissipated - initial - boundary_work) divided by the
    /// largest of initial + boundary_work and the total energy; 0 where all vanish.
    pub relative_imbalance: f64,
}

/// Accumulates the energy account step by step.
#[derive(Debug, Clone)]
pub struct EnergyMeter {
    weights: Vec<f64>,
    account: EnergyAccount,
    power: f64,
    dissipation: f64,
}

impl EnergyMeter {
    /// Starts the account from the initial state.
    pub fn new(material: &Material, state: &BarState, weights: Vec<f64>) -> Self {
        let mut meter = Self {
            weights,
            account: EnergyAccount::default(),
            power: 0.0,
            dissipation: 0.0,
        };
        meter.account.initial =
            kinetic(&meter.weights, material, state) + elastic(&meter.weights, material, state);
        meter.power = power(state);
        meter.dissipation = meter.dissipation_rate(material, state);
        meter.update_totals(material, state);
        meter
    }

    /// Adds the step to `state` (time step dt); `failed` are the particles that
    /// failed in it, with their state before.
    pub fn step(&mut self, material: &Material, state: &BarState, dt: f64, failed: &[Failed]) {
        let power = power(state);
        let dissipation = self.dissipation_rate(material, state);
        self.account.boundary_work += 0.5 * dt * (self.power + power);
        self.account.dissipated += 0.5 * dt * (self.dissipation + dissipation);
        let e = material.young_modulus();
        for f in failed {
            let (s, d) = (f.sigma_before, f.damage_before);
            if d < 1.0 {
                self.account.dissipated += self.weights[f.index] * s * s / (2.0 * e * (1.0 - d));
            }
        }
        self.power = power;
        self.dissipation = dissipation;
        self.update_totals(material, state);
    }

    /// The account so far.
    pub fn account(&self) -> EnergyAccount {
        self.account
    }

    fn update_totals(&mut self, material: &Material, state: &BarState) {
        let a = &mut self.account;
        a.kinetic = kinetic(&self.weights, material, state);
        a.elastic = elastic(&self.weights, material, state);
        let supplied = a.initial + a.boundary_work;
        let held = a.kinetic + a.elastic + a.dissipated;
        let scale = supplied.abs().max(held.abs());
        a.relative_imbalance = if scale > 0.0 {
            (held - supplied) / scale
        } else {
            0.0
        };
    }

    fn dissipation_rate(&self, material: &Material, state: &BarState) -> f64 {
        if matches!(material, Material::Elastic(_)) {
            return 0.0;
        }
        let e = material.young_modulus();
        sum_over(state.sigma.len(), |i| {
            if state.failed[i] {
                return 0.0;
            }
            let (s, d) = (state.sigma[i], state.damage[i]);
            let r = material.rates(s, state.kappa[i], d);
            let intact = 1.0 - d;
            self.weights[i] * (s * r.eps_vp + s * s * r.damage / (2.0 * e * intact * intact))
        })
    }
}

/// Particles per partial sum: fixed, so that the sums do not depend on the
/// number of threads.
const CHUNK: usize = 1 << 12;

/// The sum of f(i) over 0..n, in fixed chunks summed in order (deterministic),
/// the chunks in parallel for long bars.
fn sum_over(n: usize, f: impl Fn(usize) -> f64 + Sync) -> f64 {
    let chunk = |c: usize| (c * CHUNK..((c + 1) * CHUNK).min(n)).map(&f).sum::<f64>();
    let chunks = n.div_ceil(CHUNK);
    if n >= 8 * CHUNK {
        let partial: Vec<f64> = (0..chunks).into_par_iter().map(chunk).collect();
        partial.iter().sum()
    } else {
        (0..chunks).map(chunk).sum()
    }
}

fn kinetic(weights: &[f64], material: &Material, state: &BarState) -> f64 {
    let rho = material.density();
    sum_over(state.velocity.len(), |i| {
        0.5 * weights[i] * rho * state.velocity[i] * state.velocity[i]
    })
}

fn elastic(weights: &[f64], material: &Material, state: &BarState) -> f64 {
    let e = material.young_modulus();
    sum_over(state.sigma.len(), |i| {
        if state.failed[i] {
            return 0.0;
        }
        let s = state.sigma[i];
        weights[i] * s * s / (2.0 * e * (1.0 - state.damage[i]))
    })
}

/// The power through the ends, sigma(L) v(L) - sigma(0) v(0).
fn power(state: &BarState) -> f64 {
    let last = state.sigma.len() - 1;
    state.sigma[last] * state.velocity[last] - state.sigma[0] * state.velocity[0]
}
