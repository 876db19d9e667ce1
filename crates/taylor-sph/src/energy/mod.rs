//! The energy account of a run: kinetic, stored elastic, dissipated, and the
//! work done through the boundaries.
//!
//! With the energy density e = ρ |v|² / 2 + σ : C⁻¹ : σ / (2 (1 - D)), the
//! balance laws (eq. 12-13, with `NOTES.md`, point 1) give
//!   e_t = div(σ v) - σ : ε̇_vp - Ḋ σ : C⁻¹ : σ / (2 (1 - D)²),
//! so that, integrated over the body,
//!   K + U + Diss = K0 + U0 + W,
//! with the dissipation rate d = σ : ε̇_vp + Ḋ σ : C⁻¹ : σ / (2 (1 - D)²) >= 0
//! ([`crate::material::Rates::dissipation`]) and the power through the
//! boundaries P = sum over their particles of (σ · n) · v; in a bar,
//! P = σ(L) v(L) - σ(0) v(0) and σ : C⁻¹ : σ = σ² / E. The integrals in space
//! use the quadrature weights of the body; those in time the trapezoidal rule
//! over the steps. A point that fails releases its stored energy, which is
//! counted as dissipated.
//!
//! The account observes the solver: a Taylor step hands it each block of its
//! new state while it is in cache ([`crate::scheme::Observer`]); after any
//! other step it makes its own pass.

use crate::boundary::Region;
use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::material::{Material, Model, Zones};
use crate::scheme::{BlockView, Failed, Observer, PARALLEL_MIN};
use crate::state::State;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

mod sums;
use sums::{add_point, energies, Part};

/// The energies (J per unit of the dimensions left out: J/m² in a bar) at the
/// end of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyAccount {
    /// Kinetic energy, ∫ ρ |v|² / 2.
    pub kinetic: f64,
    /// Stored elastic energy, ∫ σ : C⁻¹ : σ / (2 (1 - D)).
    pub elastic: f64,
    /// Energy dissipated by viscoplastic flow and damage, and released by failures.
    pub dissipated: f64,
    /// Kinetic and elastic energy taken out by the hourglass control
    /// (`kernel.hourglass`).
    pub hourglass: f64,
    /// Work done on the body through its boundaries.
    pub boundary_work: f64,
    /// Kinetic plus elastic energy at t = 0.
    pub initial: f64,
    /// (kinetic + elastic + dissipated + hourglass - initial - boundary_work) divided by the
    /// largest of initial + boundary_work and the total energy; 0 where all vanish.
    pub relative_imbalance: f64,
}

/// Accumulates the energy account step by step.
#[derive(Debug, Clone)]
pub struct EnergyMeter<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    weights: Vec<f64>,
    /// Particles per partial sum: those of the step's blocks
    /// ([`crate::scheme::Problem::block_len`]).
    chunk: usize,
    /// The spacing dx when `weights` are the trapezoidal rule of a uniform bar
    /// (dx inside, dx/2 at the ends): the passes then need not read them.
    trapezoid: Option<f64>,
    /// The boundaries, whose power is counted.
    regions: Vec<Region<D>>,
    pub(crate) account: EnergyAccount,
    /// The power through the boundaries at the last state measured.
    pub(crate) power: f64,
    /// The totals of the last state measured.
    pub(crate) last: Totals,
    /// The zones of the material, whose points dissipate by their own model.
    zones: Option<Arc<Zones>>,
}

impl<const D: usize> EnergyMeter<D>
where
    Dim<D>: Dimension<D>,
{
    /// Starts the account from the initial state, with the quadrature
    /// `weights` of the real particles and the boundaries `regions`, summed
    /// in partial sums of the `chunk` particles of each of the step's blocks.
    pub fn new(
        material: &Material,
        state: &State<D>,
        (weights, chunk): (Vec<f64>, usize),
        regions: Vec<Region<D>>,
    ) -> Self {
        let trapezoid = Weights::trapezoid_of(&weights);
        let mut meter = Self {
            weights,
            chunk,
            trapezoid,
            account: EnergyAccount::default(),
            power: power(state, &regions),
            regions,
            last: Totals::default(),
            zones: None,
        };
        meter.last = totals(material, None, state, meter.weights(), meter.chunk);
        meter.account.initial = meter.last.kinetic + meter.last.elastic;
        meter.update_totals();
        meter
    }

    /// The meter of a body with `zones` of material, started from `state`:
    /// the dissipation of a point in a zone is its zone's.
    pub fn with_zones(mut self, material: &Material, state: &State<D>, zones: Arc<Zones>) -> Self {
        self.last = totals(material, Some(&zones), state, self.weights(), self.chunk);
        self.zones = Some(zones);
        self.update_totals();
        self
    }

    /// Adds the step to `state` (time step dt); `failed` are the particles that
    /// failed in it, with their state before; `now` the totals of `state` if
    /// the step took them ([`EnergyMeter::observer`]), else the meter makes
    /// its own pass.
    pub fn step(
        &mut self,
        material: &Material,
        state: &State<D>,
        dt: f64,
        failed: &[Failed<D>],
        now: Option<Totals>,
    ) {
        let zones = self.zones.as_deref();
        let now = now.unwrap_or_else(|| totals(material, zones, state, self.weights(), self.chunk));
        let power = power(state, &self.regions);
        self.account.boundary_work += 0.5 * dt * (self.power + power);
        self.account.dissipated += 0.5 * dt * (self.last.dissipation + now.dissipation);
        let elastic = material.elastic();
        let (e, nu) = (elastic.young_modulus, elastic.poisson());
        for f in failed {
            let d = f.damage_before;
            if d < 1.0 {
                let w = self.weights[f.index];
                self.account.dissipated +=
                    Dim::<D>::weighted_complementary(w, &f.stress_before, nu)
                        / (2.0 * e * (1.0 - d));
            }
        }
        self.power = power;
        self.last = now;
        if self.is_current() {
            self.update_totals();
        }
    }

    /// Counts `taken`, the kinetic energy the hourglass control took out in
    /// the step about to be added ([`EnergyMeter::step`]).
    pub fn damp(&mut self, taken: f64) {
        self.account.hourglass += taken;
    }

    /// Measures the kinetic and stored energies of `state`, the state of the
    /// last step, if that step left them unmeasured: the account is then the
    /// state's, with the bits that a step measuring them would have given
    /// (the same pass, block by block).
    pub fn refresh(&mut self, material: &Material, state: &State<D>) {
        if self.is_current() {
            return;
        }
        let zones = self.zones.as_deref();
        let measured = pass(material, zones, state, self.weights(), false, self.chunk);
        self.last.kinetic = measured.kinetic;
        self.last.elastic = measured.elastic;
        self.last.stored = true;
        self.update_totals();
    }

    /// Whether the account is that of the last state stepped to: false after
    /// a step that left the stored energies unmeasured, until
    /// [`EnergyMeter::refresh`].
    pub fn is_current(&self) -> bool {
        self.last.stored
    }

    /// What a step hands each block of its new state to, for the totals of
    /// [`EnergyMeter::step`]: all of them ([`Measure::with_stored`] leaves
    /// out the kinetic and stored energies).
    pub fn observer<'a>(&'a self, material: &Material) -> Measure<'a> {
        let elastic = material.elastic();
        Measure {
            rho: elastic.density,
            e: elastic.young_modulus,
            nu: elastic.poisson(),
            weights: self.weights(),
            stored: true,
        }
    }

    /// The quadrature weights of the real particles, as the passes read them.
    fn weights(&self) -> Weights<'_> {
        match self.trapezoid {
            Some(dx) => Weights::Trapezoid {
                dx,
                n: self.weights.len(),
            },
            None => Weights::Each(&self.weights),
        }
    }

    /// The account so far: of the last state stepped to where
    /// [`EnergyMeter::is_current`]; else its kinetic and stored energies and
    /// its imbalance are those of the last state measured in full.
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
        let held = a.kinetic + a.elastic + a.dissipated + a.hourglass;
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
pub struct Totals {
    /// ∫ ρ |v|² / 2.
    pub kinetic: f64,
    /// ∫ σ : C⁻¹ : σ / (2 (1 - D)), failed points holding none.
    pub elastic: f64,
    /// The dissipation rate, ∫ σ : ε̇_vp + Ḋ σ : C⁻¹ : σ / (2 (1 - D)²).
    pub dissipation: f64,
    /// The largest damage above 0, at its lowest index.
    pub peak_damage: Option<(usize, f64)>,
    /// Whether `kinetic` and `elastic` were measured (else they are 0).
    pub stored: bool,
}

impl Totals {
    /// The totals of two consecutive parts of the body, `self` first.
    pub fn then(self, next: Totals) -> Totals {
        let peak_damage = match (self.peak_damage, next.peak_damage) {
            (Some(a), Some(b)) => Some(if b.1 > a.1 { b } else { a }),
            (a, b) => a.or(b),
        };
        Totals {
            kinetic: self.kinetic + next.kinetic,
            elastic: self.elastic + next.elastic,
            dissipation: self.dissipation + next.dissipation,
            peak_damage,
            stored: self.stored & next.stored,
        }
    }
}

/// The quadrature weights of the real particles, as the passes read them.
#[derive(Debug, Clone, Copy)]
enum Weights<'a> {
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

/// The energy account's observer of a step: the totals of each block.
#[derive(Debug, Clone, Copy)]
pub struct Measure<'a> {
    rho: f64,
    e: f64,
    nu: f64,
    weights: Weights<'a>,
    /// Whether the kinetic and stored energies are measured.
    stored: bool,
}

impl Measure<'_> {
    /// This measure, taking the kinetic and stored energies only if `stored`;
    /// the dissipation and the peak damage, which the account integrates and
    /// the records follow step by step, always. A run needs the stored
    /// energies only of the states it ends at.
    pub fn with_stored(self, stored: bool) -> Self {
        Measure { stored, ..self }
    }
}

impl<const D: usize> Observer<D> for Measure<'_>
where
    Dim<D>: Dimension<D>,
{
    type Summary = Totals;

    fn block(&self, view: &BlockView<'_, D>) -> Totals {
        part_totals(self, view)
    }

    fn then(first: Totals, next: Totals) -> Totals {
        first.then(next)
    }
}

/// The totals of `state` with the quadrature `weights`, in fixed chunks of
/// `chunk` particles of the body combined in order (deterministic), the chunks
/// in parallel for large bodies; the dissipation from the material's rates,
/// called where a point is neither at rest nor failed.
fn totals<const D: usize>(
    material: &Material,
    zones: Option<&Zones>,
    state: &State<D>,
    weights: Weights<'_>,
    chunk: usize,
) -> Totals
where
    Dim<D>: Dimension<D>,
{
    pass(material, zones, state, weights, true, chunk)
}

/// [`totals`], with the dissipation rate (and the model's rates it needs)
/// only if `dissipating`: else it is 0, and the pass reads the fields alone.
fn pass<const D: usize>(
    material: &Material,
    zones: Option<&Zones>,
    state: &State<D>,
    weights: Weights<'_>,
    dissipating: bool,
    len: usize,
) -> Totals
where
    Dim<D>: Dimension<D>,
{
    let elastic = material.elastic();
    let measure = Measure {
        rho: elastic.density,
        e: elastic.young_modulus,
        nu: elastic.poisson(),
        weights,
        stored: true,
    };
    let moduli = (measure.e, measure.nu);
    let n = state.len();
    // Particles per partial sum: fixed, so that the sums do not depend on the
    // number of threads, and those of the step's blocks, so that a step can
    // take the sums of its blocks while their values are in cache, with the
    // same bits.
    let chunk = |c: usize| {
        let range = c * len..((c + 1) * len).min(n);
        let flowing = if dissipating { range.clone() } else { 0..0 };
        let dissipation: Vec<f64> = flowing
            .clone()
            .map(|i| {
                let point = state.point(i);
                let model = Zones::real_of(zones, material, i);
                if state.failed[i] || model.at_rest(&point) {
                    0.0
                } else {
                    model
                        .rates(&point)
                        .dissipation(&point.stress, point.damage, moduli)
                }
            })
            .collect();
        let view = BlockView {
            start: range.start,
            inelastic: material.is_inelastic(),
            velocity: std::array::from_fn(|a| &state.velocity[a][range.clone()]),
            stress: <Dim<D> as Dimension<D>>::PerStress::<&[f64]>::from_fn(|c| {
                &state.stress[c][range.clone()]
            }),
            kappa: &state.kappa[range.clone()],
            damage: &state.damage[range.clone()],
            failed: &state.failed[range.clone()],
            dissipation: &dissipation,
            flowing: 0..dissipation.len(),
        };
        part_totals(&measure, &view)
    };
    let chunks = n.div_ceil(len);
    let combine = |a: Totals, b: Totals| a.then(b);
    if n >= PARALLEL_MIN {
        let partial: Vec<Totals> = (0..chunks).into_par_iter().map(chunk).collect();
        partial.into_iter().reduce(combine).unwrap_or_default()
    } else {
        (0..chunks).map(chunk).reduce(combine).unwrap_or_default()
    }
}

/// The totals of the block of consecutive particles `view` with the measure's
/// weights.
fn part_totals<const D: usize>(measure: &Measure<'_>, view: &BlockView<'_, D>) -> Totals
where
    Dim<D>: Dimension<D>,
{
    let start = view.start;
    let len = view.damage.len();
    let points = start..start + len;
    let sums = |range: std::ops::Range<usize>, weights: Option<&[f64]>| {
        let part = Part {
            velocity: std::array::from_fn(|a| &view.velocity[a][range.clone()]),
            stress: <Dim<D> as Dimension<D>>::PerStress::<&[f64]>::from_fn(|c| {
                &view.stress[c][range.clone()]
            }),
            damage: &view.damage[range.clone()],
            failed: &view.failed[range.clone()],
            dissipation: if view.inelastic {
                view.dissipation
            } else {
                &[]
            },
            flowing: view
                .flowing
                .start
                .max(range.start)
                .saturating_sub(range.start)
                ..view.flowing.end.min(range.end).saturating_sub(range.start),
            offset: range.start,
        };
        let moduli = (measure.rho, measure.e, measure.nu);
        match (view.inelastic, weights, measure.stored) {
            (true, Some(w), true) => energies::<D, true, true, true>(moduli, w, &part),
            (true, None, true) => energies::<D, true, false, true>(moduli, &[], &part),
            (false, Some(w), true) => energies::<D, false, true, true>(moduli, w, &part),
            (false, None, true) => energies::<D, false, false, true>(moduli, &[], &part),
            (true, Some(w), false) => energies::<D, true, true, false>(moduli, w, &part),
            (true, None, false) => energies::<D, true, false, false>(moduli, &[], &part),
            // An elastic body neither dissipates nor damages.
            (false, _, false) => [0.0; 4],
        }
    };
    let [kinetic, elastic, dissipation, peak] = match measure.weights {
        Weights::Each(w) => sums(0..len, Some(&w[points])),
        Weights::Trapezoid { dx, n } => {
            let mut total = sums(0..len, None);
            // n >= 2: two ends.
            for end in [0, n - 1] {
                if points.contains(&end) {
                    let terms = point_terms(measure, view, end - start);
                    for (sum, term) in total.iter_mut().zip(terms) {
                        *sum -= 0.5 * term;
                    }
                }
            }
            [dx * total[0], dx * total[1], dx * total[2], total[3]]
        }
    };
    let peak_damage = (peak > 0.0)
        .then(|| view.damage.iter().position(|&d| d == peak))
        .flatten()
        .map(|i| (start + i, peak));
    Totals {
        kinetic,
        elastic,
        dissipation,
        peak_damage,
        stored: measure.stored,
    }
}

/// The kinetic, stored and dissipated terms of the one point `k` of `view`,
/// unweighted: what [`energies`] gives for the part of that point alone, the
/// same operations in the same order (so the same bits), without a pass.
fn point_terms<const D: usize>(measure: &Measure<'_>, view: &BlockView<'_, D>, k: usize) -> [f64; 3]
where
    Dim<D>: Dimension<D>,
{
    let mut terms = [0.0; 3];
    if measure.stored {
        // A lane of `energies` starts at 0 and the other lanes add nothing.
        let (mut kinetic, mut elastic) = (0.0, 0.0);
        let velocity = std::array::from_fn(|a| view.velocity[a][k]);
        let sigma = Tensor::<D>::from_fn(|c| view.stress[c][k]);
        let sums = (&mut kinetic, &mut elastic);
        if view.inelastic {
            let point = (view.damage[k], view.failed[k]);
            add_point::<D, true>(sums, 1.0, velocity, &sigma, measure.nu, point);
        } else {
            add_point::<D, false>(sums, 1.0, velocity, &sigma, measure.nu, (0.0, false));
        }
        terms[0] = 0.5 * measure.rho * kinetic;
        terms[1] = elastic / (2.0 * measure.e);
    }
    if view.inelastic && view.flowing.contains(&k) {
        terms[2] = 0.0 + view.dissipation[k];
    }
    terms
}

/// The power through the boundaries, sum over their particles of w (σ · n) · v,
/// w the measure of the boundary each represents: σ(L) v(L) - σ(0) v(0) in a
/// bar (w = 1, which changes no bit).
fn power<const D: usize>(state: &State<D>, regions: &[Region<D>]) -> f64
where
    Dim<D>: Dimension<D>,
{
    // The terms added in order, the first as it is (no 0 + before it).
    let mut sum: Option<f64> = None;
    for r in regions {
        for (&i, &w) in r.particles.iter().zip(&r.weights) {
            // outward = ±1: (outward σ) v is outward (σ v) to the bit.
            let traction = r.traction(state, i);
            for (t, v) in traction.iter().zip(&state.velocity) {
                let term = w * (t * v[i]);
                sum = Some(sum.map_or(term, |s| s + term));
            }
        }
    }
    sum.unwrap_or(0.0)
}

#[cfg(test)]
mod tests;
