//! Classical collocated corrected SPH, the baseline Taylor-SPH is measured
//! against: the real particles only (no virtual particles), the same corrected
//! gradient (eq. 31-32) from the real particles onto themselves, and the
//! semi-discrete balance laws of [`crate::balance`],
//!
//!   ∂σ/∂t = (1 - D) C : sym(∇v) + S,  ∂v/∂t = div σ / ρ,
//!   ∂ε/∂t = sym(∇v),  ∂κ/∂t = κ̇,  D = D(κ),
//!
//! integrated by a standard Runge-Kutta method: classical RK4, or Heun's
//! second-order method (RK2). The prescribed fields are imposed at every stage
//! time. This is the "SPH with standard time integrators" of the paper's
//! introduction and of Idder, Mabssout & Herreros (2015), which compares
//! against corrected SPH with RK4.

use super::step::{end_step, impose, Failed, Problem, SchemeError, StepInfo};
use crate::dimension::{Components, Dim, Dimension};
use crate::material::fails_within;
use crate::material::Model;
use crate::operators::Stencils;
use crate::state::State;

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
    velocity: Vec<Vec<f64>>,
    stress: Vec<Vec<f64>>,
    strain: Vec<Vec<f64>>,
    kappa: Vec<f64>,
}

impl Rates {
    fn like<const D: usize>(state: &State<D>) -> Self {
        let zeros = |arrays: &[Vec<f64>]| arrays.iter().map(|a| vec![0.0; a.len()]).collect();
        Self {
            velocity: zeros(&state.velocity),
            stress: zeros(&state.stress),
            strain: zeros(&state.strain),
            kappa: vec![0.0; state.len()],
        }
    }

    /// The fields with their rates: (integrated field, rate) pairs.
    fn pairs<'a, const D: usize>(
        &'a self,
        state: &'a mut State<D>,
    ) -> impl Iterator<Item = (&'a mut Vec<f64>, &'a Vec<f64>)> {
        state
            .velocity
            .iter_mut()
            .zip(&self.velocity)
            .chain(state.stress.iter_mut().zip(&self.stress))
            .chain(state.strain.iter_mut().zip(&self.strain))
            .chain(std::iter::once((&mut state.kappa, &self.kappa)))
    }
}

/// Collocated corrected SPH with a Runge-Kutta integrator.
#[derive(Debug, Clone)]
pub struct CollocatedScheme<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    problem: Problem<D>,
    method: RungeKutta,
    real_to_real: Stencils<D>,
    stage: State<D>,
    rates: Vec<Rates>,
    next: State<D>,
}

impl<const D: usize> CollocatedScheme<D>
where
    Dim<D>: Dimension<D>,
{
    /// What the scheme solves.
    pub fn problem(&self) -> &Problem<D> {
        &self.problem
    }

    /// A scheme of `problem` with `method`, and the corrected stencils of the
    /// real particles onto themselves.
    pub fn new(problem: Problem<D>, method: RungeKutta, real_to_real: Stencils<D>) -> Self {
        let n = problem.positions.len();
        let stages = method.tableau().0.len();
        let state = State::zeros(n);
        Self {
            problem,
            method,
            real_to_real,
            rates: (0..stages).map(|_| Rates::like(&state)).collect(),
            stage: state.clone(),
            next: state,
        }
    }

    /// The stencils of the real particles onto themselves.
    pub fn real_to_real(&self) -> &Stencils<D> {
        &self.real_to_real
    }

    /// Bytes of the work arrays: a stage state, the next state, the stage rates.
    pub fn work_bytes(&self) -> usize {
        let n = self.problem.positions.len();
        let fields = D + Dim::<D>::STRESS.len() + Dim::<D>::STRAIN.len() + 1;
        self.stage.heap_bytes() + self.next.heap_bytes() + self.rates.len() * fields * n * 8
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.problem.dt
    }

    /// The rates of `state` (the semi-discrete right-hand side).
    fn rhs(problem: &Problem<D>, op: &Stencils<D>, state: &State<D>, out: &mut Rates) {
        let (material, balance) = (&problem.material, &problem.balance);
        for i in 0..state.len() {
            let grad_v: [[f64; D]; D] = std::array::from_fn(|a| {
                op.gradient_at(i, &state.velocity[a], state.velocity[a][i])
            });
            let grad_stress = <Dim<D> as Dimension<D>>::PerStress::<[f64; D]>::from_fn(|c| {
                op.gradient_at(i, &state.stress[c], state.stress[c][i])
            });
            let acceleration = balance.acceleration(&Dim::<D>::divergence(&grad_stress));
            for (a, v) in out.velocity.iter_mut().enumerate() {
                v[i] = acceleration[a];
            }
            if state.failed[i] {
                out.stress
                    .iter_mut()
                    .chain(&mut out.strain)
                    .for_each(|f| f[i] = 0.0);
                out.kappa[i] = 0.0;
                continue;
            }
            let point = state.point(i);
            let r = material.rates(&point);
            let stress = balance.stress_rate(&balance.damaged(point.damage), &grad_v, &r.source);
            let strain = Dim::<D>::strain_rate(&grad_v);
            for (c, s) in out.stress.iter_mut().enumerate() {
                s[i] = stress[c];
            }
            for (c, e) in out.strain.iter_mut().enumerate() {
                e[i] = strain[c];
            }
            out.kappa[i] = r.kappa;
        }
    }

    /// Advances `state` by one step, or leaves it untouched and says why not.
    pub fn step(&mut self, state: &mut State<D>) -> Result<StepInfo<D>, SchemeError> {
        let dt = self.problem.dt;
        let t = state.time;
        let material = &self.problem.material;
        let (nodes, a, b) = self.method.tableau();
        for k in 0..nodes.len() {
            self.stage.clone_from(state);
            if k > 0 {
                let prev = &self.rates[k - 1];
                for (field, rate) in prev.pairs(&mut self.stage) {
                    for (u, r) in field.iter_mut().zip(rate) {
                        *u += dt * a[k] * r;
                    }
                }
                let s = &mut self.stage;
                for i in 0..s.len() {
                    if !s.failed[i] {
                        s.damage[i] = material.damage(s.kappa[i]).max(state.damage[i]);
                    }
                }
            }
            impose(&self.problem.prescribed, &mut self.stage, t + nodes[k] * dt);
            Self::rhs(
                &self.problem,
                &self.real_to_real,
                &self.stage,
                &mut self.rates[k],
            );
        }
        let next = &mut self.next;
        next.clone_from(state);
        let mut newly_failed = Vec::new();
        let rates = &self.rates;
        let weighted = |field: fn(&Rates) -> &Vec<Vec<f64>>, c: usize, i: usize| -> f64 {
            rates.iter().zip(b).map(|(r, w)| w * field(r)[c][i]).sum()
        };
        for i in 0..next.len() {
            for (c, v) in next.velocity.iter_mut().enumerate() {
                v[i] += dt * weighted(|r| &r.velocity, c, i);
            }
            if state.failed[i] {
                continue;
            }
            for (c, s) in next.stress.iter_mut().enumerate() {
                s[i] += dt * weighted(|r| &r.stress, c, i);
            }
            for (c, e) in next.strain.iter_mut().enumerate() {
                e[i] += dt * weighted(|r| &r.strain, c, i);
            }
            next.kappa[i] += dt
                * rates
                    .iter()
                    .zip(b)
                    .map(|(r, w)| w * r.kappa[i])
                    .sum::<f64>();
            next.damage[i] = material.damage(next.kappa[i]).max(state.damage[i]);
            let point = next.point(i);
            if fails_within(material, &point, &material.rates(&point), dt) {
                next.failed[i] = true;
                next.stress.iter_mut().for_each(|s| s[i] = 0.0);
                next.damage[i] = 1.0;
                newly_failed.push(Failed::of(state, i));
            }
        }
        let t_next = (state.step + 1) as f64 * dt;
        end_step(&self.problem, (state, next, t_next), true, newly_failed)
    }
}
