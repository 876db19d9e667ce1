//! A validated scenario ready to run: particles, operators, scheme and state,
//! with the records a run produces.

use crate::boundary::Prescribed;
use crate::energy::{EnergyAccount, EnergyMeter};
use crate::exact::ElasticBarExact;
use crate::initial::initial_state;
use crate::kernel::CubicBSpline;
use crate::material::Material;
use crate::norms::{relative_energy, relative_l2};
use crate::operators::Stencils;
use crate::particles::BarParticles;
use crate::scenario::{first_step_at_or_after, load_scale, InputError, Plan, Scenario};
use crate::scheme::{
    CollocatedScheme, Failed, RungeKutta, Scheme, SchemeError, SchemeKind, TaylorScheme,
};
use crate::state::BarState;
use std::ops::ControlFlow;

/// Results beyond this multiple of the largest load count as runaway.
const RUNAWAY_FACTOR: f64 = 1e6;

/// One recorded point: time, position and the unknowns there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time of the state (s).
    pub t: f64,
    /// Position of the real particle (m).
    pub x: f64,
    /// Stress (Pa).
    pub sigma: f64,
    /// Velocity (m/s).
    pub v: f64,
    /// Total strain.
    pub eps: f64,
    /// Accumulated viscoplastic strain.
    pub kappa: f64,
    /// Damage.
    pub damage: f64,
}

/// Relative errors against the exact solution (eq. 35, 36).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// Relative L2 error of the velocity; `None` where the exact velocity vanishes.
    pub l2_velocity: Option<f64>,
    /// Relative energy-norm error of the stress; `None` where the exact stress vanishes.
    pub energy: Option<f64>,
}

/// All real particles at one requested time.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The time asked for (s).
    pub requested: f64,
    /// The step recorded: the first at or after `requested`.
    pub step: u64,
    /// Its actual time (s).
    pub time: f64,
    /// One sample per real particle.
    pub samples: Vec<Sample>,
    /// Errors against the exact solution where it applies.
    pub errors: Option<Errors>,
}

/// Where and when something happened on the bar.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Event {
    /// Time (s).
    pub t: f64,
    /// Position of the real particle (m).
    pub x: f64,
    /// The value (the damage, for the peak damage).
    pub value: f64,
}

/// What a run recorded.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Records {
    /// Probe histories: for each step from 0, one sample per probe.
    pub probes: Vec<Sample>,
    /// The snapshots reached, in time order.
    pub snapshots: Vec<Snapshot>,
    /// The largest damage reached at a real particle not failed before, with the
    /// first time and place it was reached; `None` where no damage occurred.
    pub peak_damage: Option<Event>,
    /// The first particle to fail (value 1).
    pub first_failure: Option<Event>,
    /// The energy account at the last state.
    pub energy: EnergyAccount,
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The scheme diverged.
    #[error(transparent)]
    Diverged(#[from] SchemeError),
    /// The caller asked to stop.
    #[error("interrupted at step {step} of {steps} (t = {time:.6e} s)")]
    Interrupted { step: u64, steps: u64, time: f64 },
}

/// A run that stopped early: why, and what it had recorded up to the last good
/// state (still held by the [`Simulation`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{error}")]
pub struct RunFailure {
    pub error: RunError,
    pub records: Box<Records>,
}

/// A bar ready to run.
#[derive(Debug, Clone)]
pub struct Simulation {
    scenario: Scenario,
    plan: Plan,
    particles: BarParticles,
    scheme: Scheme,
    state: BarState,
    probes: Vec<usize>,
}

impl Simulation {
    /// Validates the scenario and builds particles, operators and the initial
    /// state. A Courant number above 1 is refused unless `allow_unstable`.
    pub fn new(scenario: &Scenario, allow_unstable: bool) -> Result<Self, InputError> {
        let plan = scenario.plan(allow_unstable)?;
        let particles = BarParticles::new(scenario.bar.length, scenario.bar.particles);
        let h_over_dx = scenario.kernel.h_over_dx;
        let h = h_over_dx * particles.dx;
        let interpolation = scenario.kernel.interpolation;
        let operators = |reason: crate::operators::OperatorError| InputError::Operators {
            h_over_dx,
            reason: reason.to_string(),
        };
        let material = &scenario.material;
        let positions: Vec<f64> = particles.real.positions.iter().map(|p| p[0]).collect();
        let state = initial_bar_state(scenario, &positions);
        let z = material.impedance();
        let load = load_scale(scenario, z);
        let bounds = (RUNAWAY_FACTOR * load, RUNAWAY_FACTOR * load / z);
        let ends = (scenario.left.clone(), scenario.right.clone());
        let scheme = match scenario.scheme {
            SchemeKind::Taylor => {
                let real_to_virtual = Stencils::build(
                    &particles.virtual_,
                    &particles.real,
                    CubicBSpline,
                    h,
                    interpolation,
                )
                .map_err(operators)?;
                let virtual_to_real = Stencils::build(
                    &particles.real,
                    &particles.virtual_,
                    CubicBSpline,
                    h,
                    interpolation,
                )
                .map_err(operators)?;
                Scheme::Taylor(Box::new(TaylorScheme::new(
                    plan.dt,
                    material.clone(),
                    ends,
                    positions.clone(),
                    (real_to_virtual, virtual_to_real),
                    bounds,
                )))
            }
            SchemeKind::SphRk4 | SchemeKind::SphRk2 => {
                // The particle itself is in its own support; its gradient weight
                // vanishes. With h/dx <= 0.5 it is alone there: no gradient.
                let real_to_real = Stencils::build(
                    &particles.real,
                    &particles.real,
                    CubicBSpline,
                    h,
                    interpolation,
                )
                .map_err(operators)?;
                let method = if scenario.scheme == SchemeKind::SphRk4 {
                    RungeKutta::Classical4
                } else {
                    RungeKutta::Heun2
                };
                Scheme::Collocated(Box::new(CollocatedScheme::new(
                    plan.dt,
                    method,
                    material.clone(),
                    ends,
                    positions.clone(),
                    real_to_real,
                    bounds,
                )))
            }
        };
        let probes = scenario
            .output
            .probes
            .iter()
            .map(|&x| nearest(&positions, x))
            .collect();
        Ok(Self {
            scenario: scenario.clone(),
            plan,
            particles,
            scheme,
            state,
            probes,
        })
    }

    /// The scenario as given.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The derived numbers: dx, dt, C, c, steps.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The particle sets.
    pub fn particles(&self) -> &BarParticles {
        &self.particles
    }

    /// The scheme with its operators.
    pub fn scheme(&self) -> &Scheme {
        &self.scheme
    }

    /// The current state (the last good one after a failure).
    pub fn state(&self) -> &BarState {
        &self.state
    }

    /// The real-particle indices of the probes.
    pub fn probe_indices(&self) -> &[usize] {
        &self.probes
    }

    /// Bytes held on the heap by the solver: stencils, state and work arrays
    /// (records of probes and snapshots not included).
    pub fn solver_bytes(&self) -> usize {
        let nr = self.particles.real.len();
        let nv = self.particles.virtual_.len();
        // sigma, v, eps, kappa, damage and the failed flag.
        let state = nr * (5 * std::mem::size_of::<f64>() + 1);
        let stencils: usize = self
            .scheme
            .stencils()
            .iter()
            .map(|(_, s)| s.heap_bytes())
            .sum();
        // Positions and volumes of both sets, and the scheme's copy of the positions.
        let particles = (2 * (nr + nv) + nr) * std::mem::size_of::<f64>();
        stencils + particles + state + self.scheme.work_bytes()
    }

    /// The exact solution, where the scenario has one (a linear elastic bar).
    pub fn exact(&self) -> Option<ElasticBarExact> {
        let s = &self.scenario;
        match &s.material {
            Material::Elastic(_) => Some(ElasticBarExact::new(
                s.bar.length,
                s.material.wave_speed(),
                s.material.impedance(),
                s.initial.clone(),
                s.left.clone(),
                s.right.clone(),
            )),
            Material::Viscoplastic(_) | Material::ViscoplasticDamage(_) => None,
        }
    }

    /// Advances one step; returns the particles that failed in it.
    pub fn step(&mut self) -> Result<Vec<Failed>, SchemeError> {
        self.scheme.step(&mut self.state).map(|info| info.failed)
    }

    /// The samples of the real particles `indices` in the current state.
    pub fn samples(&self, indices: impl IntoIterator<Item = usize>) -> Vec<Sample> {
        let s = &self.state;
        indices
            .into_iter()
            .map(|i| Sample {
                t: s.time,
                x: self.particles.real.positions[i][0],
                sigma: s.sigma[i],
                v: s.velocity[i],
                eps: s.eps[i],
                kappa: s.kappa[i],
                damage: s.damage[i],
            })
            .collect()
    }

    /// Relative errors of the current state against `exact` (eq. 35, 36).
    pub fn errors(&self, exact: &ElasticBarExact) -> Errors {
        let weights = self.particles.quadrature_weights();
        let t = self.state.time;
        let (sigma, v): (Vec<f64>, Vec<f64>) = self
            .particles
            .real
            .positions
            .iter()
            .map(|p| exact.state(p[0], t))
            .unzip();
        Errors {
            l2_velocity: relative_l2(&v, &self.state.velocity, &weights),
            energy: relative_energy(&sigma, &self.state.sigma, &weights),
        }
    }

    /// Runs to the end, recording probes at every step, the snapshots, the peak
    /// damage, the first failure and the energy account; `progress(step, steps)`
    /// is called after every step.
    pub fn run(
        &mut self,
        mut progress: impl FnMut(u64, u64) + Send,
    ) -> Result<Records, RunFailure> {
        self.run_until(|step, steps| {
            progress(step, steps);
            ControlFlow::Continue(())
        })
    }

    /// Whether this bar is long enough (2^14 real particles or more) for its
    /// steps to run in parallel, on a caller's rayon pool of two threads or more;
    /// a run of such steps keeps the pool's workers awake
    /// ([`crate::parallel::with_workers_awake`]).
    pub fn steps_in_parallel(&self) -> bool {
        self.state.sigma.len() >= crate::scheme::PARALLEL_MIN
    }

    /// As [`Simulation::run`], but `progress` may stop the run after any step by
    /// returning `ControlFlow::Break`: the run then fails with
    /// [`RunError::Interrupted`] and the last state is kept.
    ///
    /// A bar long enough for parallel steps runs on a worker of the caller's
    /// rayon pool (the global pool when called from outside one) and keeps the
    /// other workers awake for the whole run
    /// ([`crate::parallel::with_workers_awake`]).
    pub fn run_until(
        &mut self,
        progress: impl FnMut(u64, u64) -> ControlFlow<()> + Send,
    ) -> Result<Records, RunFailure> {
        crate::parallel::with_workers_awake_if(self.steps_in_parallel(), || {
            self.run_steps(progress)
        })
    }

    /// The loop of [`Simulation::run_until`].
    fn run_steps(
        &mut self,
        mut progress: impl FnMut(u64, u64) -> ControlFlow<()>,
    ) -> Result<Records, RunFailure> {
        let mut records = Records::default();
        let exact = self.exact();
        let mut pending: Vec<(f64, u64)> = self
            .scenario
            .output
            .snapshots
            .iter()
            .map(|&t| (t, first_step_at_or_after(t, self.plan.dt)))
            .collect();
        pending.sort_by(|a, b| a.1.cmp(&b.1).then(a.0.total_cmp(&b.0)));
        let mut next_snapshot = 0;
        let steps = self.plan.steps;
        let material = self.scenario.material.clone();
        let mut meter =
            EnergyMeter::new(&material, &self.state, self.particles.quadrature_weights());
        let can_damage = matches!(material, Material::ViscoplasticDamage(_));
        loop {
            records
                .probes
                .extend(self.samples(self.probes.iter().copied()));
            if can_damage {
                self.note_damage(meter.peak_damage(), &mut records);
            }
            while next_snapshot < pending.len() && pending[next_snapshot].1 <= self.state.step {
                let requested = pending[next_snapshot].0;
                records.snapshots.push(Snapshot {
                    requested,
                    step: self.state.step,
                    time: self.state.time,
                    samples: self.samples(0..self.state.sigma.len()),
                    errors: exact.as_ref().map(|e| self.errors(e)),
                });
                next_snapshot += 1;
            }
            records.energy = meter.account();
            if self.state.step >= steps {
                return Ok(records);
            }
            let step = self.scheme.step_measured(&mut self.state, meter.weights());
            let (failed, totals) = match step {
                Ok((info, totals)) => (info.failed, totals),
                Err(error) => {
                    return Err(RunFailure {
                        error: error.into(),
                        records: Box::new(records),
                    })
                }
            };
            if let (None, Some(f)) = (records.first_failure, failed.first()) {
                records.first_failure = Some(Event {
                    t: self.state.time,
                    x: self.particles.real.positions[f.index][0],
                    value: 1.0,
                });
            }
            meter.step_with_totals(&material, &self.state, self.plan.dt, &failed, totals);
            records.energy = meter.account();
            if progress(self.state.step, steps).is_break() {
                return Err(RunFailure {
                    error: RunError::Interrupted {
                        step: self.state.step,
                        steps,
                        time: self.state.time,
                    },
                    records: Box::new(records),
                });
            }
        }
    }

    /// Updates the peak damage with `peak`, the largest damage of the current
    /// state and its particle (failed particles count as reaching D = 1 when
    /// they fail).
    fn note_damage(&self, peak: Option<(usize, f64)>, records: &mut Records) {
        let Some((i, d)) = peak else {
            return;
        };
        if d > 0.0 && records.peak_damage.is_none_or(|p| d > p.value) {
            records.peak_damage = Some(Event {
                t: self.state.time,
                x: self.particles.real.positions[i][0],
                value: d,
            });
        }
    }
}

/// The index of the real particle nearest to x (the lower one on a tie).
fn nearest(positions: &[f64], x: f64) -> usize {
    let mut best = 0;
    for (i, &p) in positions.iter().enumerate() {
        if (p - x).abs() < (positions[best] - x).abs() {
            best = i;
        }
    }
    best
}

/// The initial state at the real particles.
///
/// Interior particles take the initial intervals. An end particle takes the mean
/// of two states: the initial data there, and the state that the end condition
/// makes of it just after t = 0 (the prescribed unknown from the history, the
/// other from the invariant leaving the bar). Where the two agree this is the
/// initial data; where they differ the end is a jump, and the mean is what keeps
/// the scheme exact at C = 1 and matches the exact solution's convention.
fn initial_bar_state(s: &Scenario, positions: &[f64]) -> BarState {
    let n = positions.len();
    let mut state = BarState::zeros(n);
    for (i, &x) in positions.iter().enumerate() {
        let (sigma, v) = initial_state(&s.initial, s.bar.length, x);
        state.sigma[i] = sigma;
        state.velocity[i] = v;
    }
    let z = s.material.impedance();
    for (end, i, at_left) in [(&s.left, 0, true), (&s.right, n - 1, false)] {
        let (sigma, v) = (state.sigma[i], state.velocity[i]);
        // The invariant leaving the bar: w = sigma + Z v at x = 0, z = sigma - Z v at x = L.
        let sign = if at_left { 1.0 } else { -1.0 };
        let leaving = sigma + sign * z * v;
        let g = end.value_after(0.0);
        let (sigma_end, v_end) = match end.prescribed() {
            Prescribed::Velocity => (leaving - sign * z * g, g),
            Prescribed::Stress => (g, sign * (leaving - g) / z),
        };
        state.sigma[i] = 0.5 * (sigma + sigma_end);
        state.velocity[i] = 0.5 * (v + v_end);
    }
    // The initial total strain is the elastic strain of the initial stress.
    let e = s.material.young_modulus();
    for (eps, sigma) in state.eps.iter_mut().zip(&state.sigma) {
        *eps = sigma / e;
    }
    state
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::energy::{totals, Weights};
    use crate::initial::Interval;

    /// Weights that are not the trapezoidal rule, which no bar of the crate has
    /// yet: the totals a step takes block by block are still those of the
    /// meter's pass over the new state, to the bit.
    #[test]
    fn a_step_sums_explicit_weights_as_the_meter_does() {
        let mut s = crate::problems::damage_bar();
        // Three blocks and a part of one; a band that flows and damages
        // across the edge of the first two.
        s.bar.particles = 3_301;
        s.output = Default::default();
        s.initial = vec![Interval {
            from: 0.6,
            to: 0.64,
            velocity: 0.0,
            stress: -3.0e7,
        }];
        if let Material::ViscoplasticDamage(m) = &mut s.material {
            m.fluidity = 100.0;
        }
        let mut sim = Simulation::new(&s, false).unwrap();
        let w: Vec<f64> = (0..3_301).map(|i| 1e-3 * (1.0 + (i % 7) as f64)).collect();
        let (mut flowing, mut damaged) = (false, false);
        for _ in 0..100 {
            let (_, got) = sim
                .scheme
                .step_measured(&mut sim.state, Weights::Each(&w))
                .unwrap();
            let want = totals(&s.material, &sim.state, Weights::Each(&w));
            assert_eq!(got, Some(want));
            flowing |= want.dissipation > 0.0;
            damaged |= want.peak_damage.is_some();
        }
        assert!(flowing && damaged, "the band flows and damages");
    }
}
