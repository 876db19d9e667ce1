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

use crate::material::{Material, Model};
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
    /// The spacing dx when `weights` are the trapezoidal rule of a uniform bar
    /// (dx inside, dx/2 at the ends): the passes then need not read them.
    trapezoid: Option<f64>,
    account: EnergyAccount,
    power: f64,
    /// The totals of the last state measured.
    last: Totals,
}

impl EnergyMeter {
    /// Starts the account from the initial state.
    pub fn new(material: &Material, state: &BarState, weights: Vec<f64>) -> Self {
        let trapezoid = Weights::trapezoid_of(&weights);
        let mut meter = Self {
            weights,
            trapezoid,
            account: EnergyAccount::default(),
            power: power(state),
            last: Totals::default(),
        };
        meter.last = totals(material, state, meter.weights());
        meter.account.initial = meter.last.kinetic + meter.last.elastic;
        meter.update_totals();
        meter
    }

    /// Adds the step to `state` (time step dt); `failed` are the particles that
    /// failed in it, with their state before.
    pub fn step(&mut self, material: &Material, state: &BarState, dt: f64, failed: &[Failed]) {
        self.step_with_totals(material, state, dt, failed, None);
    }

    /// As [`EnergyMeter::step`], with the totals of `state` if they are
    /// already taken (by the step, block by block:
    /// [`crate::scheme::Scheme::step_measured`]).
    pub(crate) fn step_with_totals(
        &mut self,
        material: &Material,
        state: &BarState,
        dt: f64,
        failed: &[Failed],
        now: Option<Totals>,
    ) {
        let now = now.unwrap_or_else(|| totals(material, state, self.weights()));
        let power = power(state);
        self.account.boundary_work += 0.5 * dt * (self.power + power);
        self.account.dissipated += 0.5 * dt * (self.last.dissipation + now.dissipation);
        let e = material.young_modulus();
        for f in failed {
            let (s, d) = (f.sigma_before, f.damage_before);
            if d < 1.0 {
                self.account.dissipated += self.weights[f.index] * s * s / (2.0 * e * (1.0 - d));
            }
        }
        self.power = power;
        self.last = now;
        self.update_totals();
    }

    /// The quadrature weights of the real particles, as the passes read them.
    pub(crate) fn weights(&self) -> Weights<'_> {
        match self.trapezoid {
            Some(dx) => Weights::Trapezoid {
                dx,
                n: self.weights.len(),
            },
            None => Weights::Each(&self.weights),
        }
    }

    /// The account so far.
    pub fn account(&self) -> EnergyAccount {
        self.account
    }

    /// The largest damage of the last state measured and the lowest index of
    /// a particle that has it: `None` if no particle is damaged (or the material
    /// cannot damage). Measured in the same pass as the energies.
    pub fn peak_damage(&self) -> Option<(usize, f64)> {
        self.last.peak_damage
    }

    fn update_totals(&mut self) {
        let a = &mut self.account;
        a.kinetic = self.last.kinetic;
        a.elastic = self.last.elastic;
        let supplied = a.initial + a.boundary_work;
        let held = a.kinetic + a.elastic + a.dissipated;
        let scale = supplied.abs().max(held.abs());
        a.relative_imbalance = if scale > 0.0 {
            (held - supplied) / scale
        } else {
            0.0
        };
    }
}

/// What the account needs of one state, from one pass over it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Totals {
    /// int rho v^2 / 2.
    pub(crate) kinetic: f64,
    /// int sigma^2 / (2 E (1 - D)), failed points holding none.
    pub(crate) elastic: f64,
    /// The dissipation rate, int sigma eps_vp_dot + sigma^2 D_dot / (2 E (1 - D)^2).
    pub(crate) dissipation: f64,
    /// The largest damage above 0, at its lowest index.
    pub(crate) peak_damage: Option<(usize, f64)>,
}

impl Totals {
    /// The totals of two consecutive parts of the bar, `self` first.
    pub(crate) fn then(self, next: Totals) -> Totals {
        let peak_damage = match (self.peak_damage, next.peak_damage) {
            (Some(a), Some(b)) => Some(if b.1 > a.1 { b } else { a }),
            (a, b) => a.or(b),
        };
        Totals {
            kinetic: self.kinetic + next.kinetic,
            elastic: self.elastic + next.elastic,
            dissipation: self.dissipation + next.dissipation,
            peak_damage,
        }
    }
}

/// The quadrature weights of the real particles, as the passes read them.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Weights<'a> {
    /// The trapezoidal rule on a uniform bar of `n` points: `dx` inside and
    /// `dx / 2` at the two ends. The sums are taken with unit weights, the
    /// ends' terms halved and the whole scaled by dx: no array to read.
    Trapezoid { dx: f64, n: usize },
    /// One weight per point.
    Each(&'a [f64]),
}

impl Weights<'_> {
    /// The spacing dx if `weights` are the trapezoidal rule of a uniform bar,
    /// to the bit.
    fn trapezoid_of(weights: &[f64]) -> Option<f64> {
        let n = weights.len();
        let dx = 2.0 * weights.first()?;
        let inside = weights.get(1..n - 1).unwrap_or_default();
        (n >= 2
            && inside.iter().all(|&w| w == dx)
            && weights[0] == 0.5 * dx
            && weights[n - 1] == 0.5 * dx)
            .then_some(dx)
    }
}

/// Particles per partial sum: fixed, so that the sums do not depend on the
/// number of threads, and those of the step's blocks, so that a step can take
/// the sums of its blocks while their values are in cache, with the same bits.
const CHUNK: usize = crate::scheme::BLOCK;

/// The totals of `state` with the quadrature `weights`, in fixed chunks of the
/// bar combined in order (deterministic), the chunks in parallel for long bars.
pub(crate) fn totals(material: &Material, state: &BarState, weights: Weights<'_>) -> Totals {
    let (rho, e) = (material.density(), material.young_modulus());
    let n = state.sigma.len();
    let chunk = |c: usize| {
        let range = c * CHUNK..((c + 1) * CHUNK).min(n);
        let unknowns = (&state.velocity[range.clone()], &state.sigma[range.clone()]);
        let internal = (
            &state.kappa[range.clone()],
            &state.damage[range.clone()],
            &state.failed[range.clone()],
        );
        let start = range.start;
        match material {
            Material::Elastic(m) => {
                part_totals::<false, _>(m, (rho, e), start, weights, unknowns, internal)
            }
            Material::Viscoplastic(m) => {
                part_totals::<true, _>(m, (rho, e), start, weights, unknowns, internal)
            }
            Material::ViscoplasticDamage(m) => {
                part_totals::<true, _>(m, (rho, e), start, weights, unknowns, internal)
            }
        }
    };
    let chunks = n.div_ceil(CHUNK);
    let combine = |a: Totals, b: Totals| a.then(b);
    if n >= crate::scheme::PARALLEL_MIN {
        let partial: Vec<Totals> = (0..chunks).into_par_iter().map(chunk).collect();
        partial.into_iter().reduce(combine).unwrap_or_default()
    } else {
        (0..chunks).map(chunk).reduce(combine).unwrap_or_default()
    }
}

/// The totals of the consecutive particles from index `start` with the bar's
/// quadrature `weights`, velocities and stresses `(v, sigma)` and internal
/// variables `(kappa, damage, failed)`, with the model `material` of density
/// and Young's modulus `(rho, e)`. `INELASTIC = false` is for the elastic
/// material: no damage, no failure, no dissipation; the internal variables,
/// as long as the others, are then not read.
pub(crate) fn part_totals<const INELASTIC: bool, M: Model>(
    material: &M,
    (rho, e): (f64, f64),
    start: usize,
    weights: Weights<'_>,
    (v, sigma): (&[f64], &[f64]),
    (kappa, damage, failed): (&[f64], &[f64], &[bool]),
) -> Totals {
    let points = start..start + v.len();
    let internal = |r: std::ops::Range<usize>| (&kappa[r.clone()], &damage[r.clone()], &failed[r]);
    let [kinetic, elastic, dissipation, peak] = match weights {
        Weights::Each(w) => energies::<INELASTIC, true, M>(
            material,
            (rho, e),
            &w[points],
            (v, sigma),
            (kappa, damage, failed),
        ),
        Weights::Trapezoid { dx, n } => {
            let unit = |r: std::ops::Range<usize>| {
                let (v, sigma) = (&v[r.clone()], &sigma[r.clone()]);
                energies::<INELASTIC, false, M>(material, (rho, e), &[], (v, sigma), internal(r))
            };
            let mut sums = unit(0..v.len());
            // n >= 2: two ends.
            for end in [0, n - 1] {
                if points.contains(&end) {
                    let k = end - start;
                    let terms = unit(k..k + 1);
                    for (sum, term) in sums.iter_mut().zip(terms).take(3) {
                        *sum -= 0.5 * term;
                    }
                }
            }
            [dx * sums[0], dx * sums[1], dx * sums[2], sums[3]]
        }
    };
    let peak_damage = (peak > 0.0)
        .then(|| damage.iter().position(|&d| d == peak))
        .flatten()
        .map(|i| (start + i, peak));
    Totals {
        kinetic,
        elastic,
        dissipation,
        peak_damage,
    }
}

/// Independent partial sums: lane k adds the terms of the points k, k + LANES,
/// k + 2 LANES, ... of a chunk, so that the additions run side by side; the
/// lanes are then added in order. The order depends on the chunk only, so the
/// sums are the same on any number of threads.
const LANES: usize = 4;

/// Over a chunk: the kinetic energy rho / 2 sum w v^2 and the stored one
/// sum w sigma^2 / (1 - D) / (2 E) (none where failed), in [`LANES`] lanes; the
/// dissipation rate sum w (sigma eps_vp_dot + sigma^2 D_dot / (2 E (1 - D)^2))
/// in index order; the largest damage. Points at rest (`Model::at_rest`) and
/// failed ones dissipate nothing: the model's rates are called only where
/// some of LANES points are neither. `INELASTIC = false` skips what the
/// elastic material does not have (the last two are then 0).
///
/// Compiled also for AVX2, as the step is: the lanes then run in one register.
#[multiversion::multiversion(targets("x86_64+avx2"))]
fn energies<const INELASTIC: bool, const WEIGHTED: bool, M: Model>(
    material: &M,
    (rho, e): (f64, f64),
    w: &[f64],
    (v, sigma): (&[f64], &[f64]),
    (kappa, damage, failed): (&[f64], &[f64], &[bool]),
) -> [f64; 4] {
    // The weight of point i: 1 when not WEIGHTED (x * 1 is x, to the bit).
    let weight = |i: usize| if WEIGHTED { w[i] } else { 1.0 };
    // sum w v^2 and sum w sigma^2 / (1 - D): the constant factors come last.
    let (mut kinetic, mut elastic, mut top) = ([0.0; LANES], [0.0; LANES], [0.0f64; LANES]);
    let mut dissipation = 0.0;
    let mut dissipate = |points: std::ops::Range<usize>| {
        for i in points {
            let (s, d) = (sigma[i], damage[i]);
            if !failed[i] && !material.at_rest(s, kappa[i], d) {
                let r = material.rates(s, kappa[i], d);
                let intact = 1.0 - d;
                dissipation +=
                    weight(i) * (s * r.eps_vp + s * s * r.damage / (2.0 * e * intact * intact));
            }
        }
    };
    let (v4, v_rest) = v.as_chunks::<LANES>();
    let s4 = sigma.as_chunks::<LANES>().0;
    let w4 = w.as_chunks::<LANES>().0;
    let weights = |c: usize| if WEIGHTED { w4[c] } else { [1.0; LANES] };
    let whole = v.len() - v_rest.len();
    if INELASTIC {
        let (k4, d4, f4) = (
            kappa.as_chunks::<LANES>().0,
            damage.as_chunks::<LANES>().0,
            failed.as_chunks::<LANES>().0,
        );
        for c in 0..v4.len() {
            let (w, v, s, kap, d, f) = (weights(c), &v4[c], &s4[c], &k4[c], &d4[c], &f4[c]);
            let mut moving = false;
            for k in 0..LANES {
                kinetic[k] += w[k] * v[k] * v[k];
                let stored = w[k] * s[k] * s[k] / (1.0 - d[k]);
                elastic[k] += if f[k] { 0.0 } else { stored };
                top[k] = top[k].max(d[k]);
                moving |= !f[k] & !material.at_rest(s[k], kap[k], d[k]);
            }
            if moving {
                dissipate(c * LANES..(c + 1) * LANES);
            }
        }
        for (k, i) in (whole..v.len()).enumerate() {
            kinetic[k] += weight(i) * v[i] * v[i];
            let stored = weight(i) * sigma[i] * sigma[i] / (1.0 - damage[i]);
            elastic[k] += if failed[i] { 0.0 } else { stored };
            top[k] = top[k].max(damage[i]);
        }
        dissipate(whole..v.len());
    } else {
        for c in 0..v4.len() {
            let (w, v, s) = (weights(c), &v4[c], &s4[c]);
            for k in 0..LANES {
                kinetic[k] += w[k] * v[k] * v[k];
                elastic[k] += w[k] * s[k] * s[k];
            }
        }
        for (k, i) in (whole..v.len()).enumerate() {
            kinetic[k] += weight(i) * v[i] * v[i];
            elastic[k] += weight(i) * sigma[i] * sigma[i];
        }
    }
    let sum = |lanes: [f64; LANES]| lanes.iter().sum::<f64>();
    [
        0.5 * rho * sum(kinetic),
        sum(elastic) / (2.0 * e),
        dissipation,
        top.into_iter().fold(0.0, f64::max),
    ]
}

/// The power through the ends, sigma(L) v(L) - sigma(0) v(0).
fn power(state: &BarState) -> f64 {
    let last = state.sigma.len() - 1;
    state.sigma[last] * state.velocity[last] - state.sigma[0] * state.velocity[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problems::{damage_bar, smooth_pulse_bar};

    /// A long bar (parallel chunks, and a last chunk that is not a whole
    /// number of lanes) with points flowing, at rest, damaged and failed.
    fn mixed_state(n: usize) -> BarState {
        let mut s = BarState::zeros(n);
        for i in 0..n {
            let x = i as f64;
            s.sigma[i] = 1.5e7 * (0.37 * x).sin();
            s.velocity[i] = (0.11 * x).cos();
            if i % 3 == 0 {
                s.kappa[i] = 2e-4 * (0.05 * x).sin().abs();
            }
            if i % 5 == 0 {
                s.damage[i] = 0.03 * ((7 * i) % 10) as f64;
            }
            if i % 97 == 50 {
                (s.sigma[i], s.damage[i], s.failed[i]) = (0.0, 1.0, true);
            }
        }
        s
    }

    /// The totals by their definitions, one point after the other, with the
    /// model's rates called at every point that has not failed.
    #[allow(clippy::needless_range_loop)]
    fn plain(material: &Material, s: &BarState, w: &[f64]) -> (Totals, usize) {
        let (rho, e) = (material.density(), material.young_modulus());
        let mut t = Totals::default();
        let mut at_rest = 0;
        for i in 0..w.len() {
            let (sigma, d) = (s.sigma[i], s.damage[i]);
            t.kinetic += 0.5 * w[i] * rho * s.velocity[i] * s.velocity[i];
            if s.failed[i] {
                continue;
            }
            t.elastic += w[i] * sigma * sigma / (2.0 * e * (1.0 - d));
            let r = material.rates(sigma, s.kappa[i], d);
            at_rest += usize::from(r == Default::default());
            let intact = 1.0 - d;
            t.dissipation +=
                w[i] * (sigma * r.eps_vp + sigma * sigma * r.damage / (2.0 * e * intact * intact));
        }
        t.peak_damage = s
            .damage
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
            .filter(|p| p.1 > 0.0);
        (t, at_rest)
    }

    fn assert_close(what: &str, got: f64, want: f64) {
        // Every term is >= 0: reassociating n of them moves the sum by at most
        // about n eps relative (n = 40 003 here, so 4.4e-12).
        assert!(
            (got - want).abs() <= 5e-12 * want.abs(),
            "{what}: {got:e} against {want:e}"
        );
    }

    /// The weights as the meter reads them.
    fn weigh(w: &[f64]) -> Weights<'_> {
        match Weights::trapezoid_of(w) {
            Some(dx) => Weights::Trapezoid { dx, n: w.len() },
            None => Weights::Each(w),
        }
    }

    /// The trapezoidal rule on n points of spacing dx, and weights that vary.
    fn weight_sets(n: usize, dx: f64) -> [Vec<f64>; 2] {
        let mut trapezoid = vec![dx; n];
        (trapezoid[0], trapezoid[n - 1]) = (0.5 * dx, 0.5 * dx);
        let varying = (0..n).map(|i| dx * (1.0 + (i % 3) as f64)).collect();
        [trapezoid, varying]
    }

    #[test]
    fn one_pass_gives_the_sums_of_the_definitions_and_the_first_peak() {
        let n = 40_003;
        let material = damage_bar().material;
        let mut state = mixed_state(n);
        // The ends flow: their halved weights count in the dissipation too.
        (state.sigma[0], state.sigma[n - 1]) = (-1.4e7, 1.3e7);
        for (w, trapezoid) in weight_sets(n, 1e-4).iter().zip([true, false]) {
            let w = &w[..];
            assert_eq!(matches!(weigh(w), Weights::Trapezoid { .. }), trapezoid);
            let (want, at_rest) = plain(&material, &state, w);
            assert!(at_rest > n / 4 && at_rest < n - n / 4, "{at_rest} at rest");
            assert!(want.dissipation > 0.0);
            let got = totals(&material, &state, weigh(w));
            assert_close("kinetic", got.kinetic, want.kinetic);
            assert_close("elastic", got.elastic, want.elastic);
            assert_close("dissipation", got.dissipation, want.dissipation);
            // The failed points (D = 1), the first at 50.
            assert_eq!(got.peak_damage, Some((50, 1.0)));
            assert_eq!(got.peak_damage, want.peak_damage);
        }
        let w = vec![1e-4; n];

        // Without failures the peak is the first point of the largest damage
        // (0.15 at i = 5, 15, 25, ..., in every chunk and lane).
        let mut intact = state.clone();
        for (d, f) in intact.damage.iter_mut().zip(&mut intact.failed) {
            if *f {
                (*d, *f) = (0.0, false);
            }
        }
        let got = totals(&material, &intact, weigh(&w));
        assert_eq!(got.peak_damage, plain(&material, &intact, &w).0.peak_damage);
        assert_eq!(got.peak_damage, Some((5, 0.15)));
    }

    #[test]
    fn an_elastic_bar_holds_kinetic_and_stored_energy_and_dissipates_nothing() {
        let n = 40_003;
        let material = smooth_pulse_bar(101, 1.0, 1.0).material;
        let mut state = mixed_state(n);
        state.kappa.fill(0.0);
        state.damage.fill(0.0);
        state.failed.fill(false);
        state.velocity[n - 1] = 3.0;
        for w in weight_sets(n, 1e-4) {
            let (want, _) = plain(&material, &state, &w);
            let got = totals(&material, &state, weigh(&w));
            assert_close("kinetic", got.kinetic, want.kinetic);
            assert_close("elastic", got.elastic, want.elastic);
            assert_eq!((got.dissipation, got.peak_damage), (0.0, None));
        }
    }
}
