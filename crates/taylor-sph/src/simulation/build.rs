//! The one place where a scenario becomes a simulation: every check of its
//! values, of the stability and of the memory, then the particles, the
//! kernel, the operators, the boundary regions, the initial state and the
//! scheme.

use super::Simulation;
use crate::boundary::{Boundary, Region};
use crate::dimension::{Dim, Dimension};
use crate::exact::{ElasticBarExact, Exact};
use crate::initial::initial_state;
use crate::kernel::CubicBSpline;
use crate::material::Material;
use crate::operators::{OperatorError, Stencils};
use crate::particles::{Body, ParticleSet};
use crate::scenario::{load_scale, InputError, KernelSpec, Plan, Scenario, Stability};
use crate::scheme::{CollocatedScheme, Problem, RungeKutta, Scheme, SchemeKind, TaylorScheme};
use crate::state::State;
use std::sync::Arc;

/// Results beyond this multiple of the largest load count as runaway.
pub(super) const RUNAWAY_FACTOR: f64 = 1e6;

/// What a scenario is checked against besides its own values: the stability
/// limit, and the memory the machine has.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Checks {
    /// Whether a Courant number above the limit is refused (the default).
    pub stability: Stability,
    /// The memory available, if known: a run that cannot fit is refused.
    pub memory: Option<MemoryLimit>,
}

/// The memory that runs share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryLimit {
    /// Bytes available.
    pub available: f64,
    /// Runs that hold their memory at once.
    pub runs: usize,
}

impl Checks {
    /// Checks every value of `scenario`, its stability and its memory, and
    /// derives dx, dt, C and the number of steps; nothing is allocated.
    pub fn plan(&self, scenario: &Scenario) -> Result<Plan, InputError> {
        let plan = scenario.plan(self.stability)?;
        if let Some(memory) = self.memory {
            scenario.check_memory(&plan, memory.available, memory.runs)?;
        }
        Ok(plan)
    }
}

impl TryFrom<&Scenario> for Simulation<1> {
    type Error = InputError;

    /// The simulation of a bar, with the default [`Checks`]: a Courant number
    /// above the stability limit is refused.
    fn try_from(scenario: &Scenario) -> Result<Self, InputError> {
        Self::build(scenario, &Checks::default())
    }
}

impl Simulation<1> {
    /// Validates the bar of `scenario` against `checks` and builds its
    /// particles, operators, boundary regions and initial state.
    pub fn build(scenario: &Scenario, checks: &Checks) -> Result<Self, InputError> {
        let s = scenario;
        let plan = checks.plan(s)?;
        let body = Body::bar(s.bar.length, s.bar.particles);
        let n = body.real.len();
        let regions = vec![
            end(&s.left, "left", 0, -1.0),
            end(&s.right, "right", n - 1, 1.0),
        ];
        let material = s.material.clone();
        let z = material.impedance();
        let load = load_scale(s, z);
        let bounds = (RUNAWAY_FACTOR * load, RUNAWAY_FACTOR * load / z);
        let prescribed = regions.iter().flat_map(|r| r.prescribed()).collect();
        let problem = Problem {
            source: s.time.source,
            ..Problem::new(
                plan.dt,
                material.clone(),
                prescribed,
                body.real.positions.clone(),
                bounds,
            )
        };
        let scheme = scheme(s.scheme, problem, &body, s.kernel.h_over_dx, &s.kernel)?;
        let positions: Vec<f64> = body.real.positions.iter().map(|p| p[0]).collect();
        let state = bar_state(s, &positions);
        let probes = s
            .output
            .probes
            .iter()
            .map(|&x| nearest(&positions, x))
            .collect();
        let exact: Option<Arc<dyn Exact<1>>> = match &material {
            Material::Elastic(_) => Some(Arc::new(ElasticBarExact::new(
                s.bar.length,
                material.wave_speed(),
                material.impedance(),
                s.initial.clone(),
                s.left.clone(),
                s.right.clone(),
            ))),
            Material::Viscoplastic(_) | Material::ViscoplasticDamage(_) => None,
        };
        Ok(Self {
            plan,
            body,
            material,
            regions,
            scheme,
            state,
            probes,
            snapshots: s.output.snapshots.clone(),
            exact,
            fingerprint: format!("{s:?}").into(),
            recorder: None,
        })
    }
}

/// The region of one end of a bar: its particle, the sign of its outward
/// normal, and what it prescribes along the bar.
fn end(boundary: &Boundary, key: &str, particle: usize, outward: f64) -> Region<1> {
    Region {
        key: key.to_string(),
        particles: vec![particle],
        weights: vec![1.0],
        axis: 0,
        outward,
        conditions: [boundary.condition()],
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

/// The initial state at the real particles of a bar.
///
/// Interior particles take the initial intervals. An end particle takes the mean
/// of two states: the initial data there, and the state that the end condition
/// makes of it just after t = 0 (the prescribed unknown from the history, the
/// other from the invariant leaving the bar). Where the two agree this is the
/// initial data; where they differ the end is a jump, and the mean is what keeps
/// the scheme exact at C = 1 and matches the exact solution's convention.
fn bar_state(s: &Scenario, positions: &[f64]) -> State<1> {
    let n = positions.len();
    let mut state = State::<1>::zeros(n);
    let fields = state.fields_mut();
    let (sigma, velocity, eps) = (
        &mut fields.stress[0],
        &mut fields.velocity[0],
        &mut fields.strain[0],
    );
    for (i, &x) in positions.iter().enumerate() {
        (sigma[i], velocity[i]) = initial_state(&s.initial, s.bar.length, x);
    }
    let z = s.material.impedance();
    for (end, i, at_left) in [(&s.left, 0, true), (&s.right, n - 1, false)] {
        let (sigma_i, v) = (sigma[i], velocity[i]);
        let sign = if at_left { 1.0 } else { -1.0 };
        let g = end.value_after(0.0);
        let (sigma_end, v_end) = after_start(sign, z, (sigma_i, v), g, end.prescribes_velocity());
        sigma[i] = 0.5 * (sigma_i + sigma_end);
        velocity[i] = 0.5 * (v + v_end);
    }
    // The initial total strain is the elastic strain of the initial stress.
    let e = s.material.young_modulus();
    for (eps, sigma) in eps.iter_mut().zip(sigma.iter()) {
        *eps = sigma / e;
    }
    state
}

/// The (σ, v) that a boundary condition makes of the state (σ, v) of a
/// boundary particle just after t = 0: the prescribed one of the pair from its
/// history's value `g` there, the other from the invariant leaving the body
/// along the boundary's normal, σ + sign Z v (sign = 1 where the normal points
/// to -x, as at x = 0 of a bar; -1 where it points to +x). `z` is the
/// impedance of the wave that carries the pair.
pub(super) fn after_start(
    sign: f64,
    z: f64,
    (sigma, v): (f64, f64),
    g: f64,
    velocity_prescribed: bool,
) -> (f64, f64) {
    let leaving = sigma + sign * z * v;
    if velocity_prescribed {
        (leaving - sign * z * g, g)
    } else {
        (g, sign * (leaving - g) / z)
    }
}

/// The scheme `kind` for `problem` on `body`, with its corrected operators
/// (h = `h_over_dx` times the body's spacing): Taylor-SPH's two between the
/// real and the virtual particles, or a collocated baseline's one among the
/// real particles.
pub(super) fn scheme<const D: usize>(
    kind: SchemeKind,
    problem: Problem<D>,
    body: &Body<D>,
    h_over_dx: f64,
    kernel: &KernelSpec,
) -> Result<Scheme<D>, InputError>
where
    Dim<D>: Dimension<D>,
{
    let h = h_over_dx * body.spacing;
    let stencils =
        |targets: &ParticleSet<D>, sources: &ParticleSet<D>| stencils(targets, sources, h, kernel);
    Ok(match kind {
        SchemeKind::Taylor => Scheme::Taylor(Box::new(TaylorScheme::new(
            problem,
            (
                stencils(&body.virtual_, &body.real)?,
                stencils(&body.real, &body.virtual_)?,
            ),
        ))),
        // The particle itself is in its own support; its gradient weight
        // vanishes. With h/dx <= 0.5 it is alone there: no gradient.
        SchemeKind::SphRk4 | SchemeKind::SphRk2 => {
            let method = if kind == SchemeKind::SphRk4 {
                RungeKutta::Classical4
            } else {
                RungeKutta::Heun2
            };
            let real_to_real = stencils(&body.real, &body.real)?;
            Scheme::Collocated(Box::new(CollocatedScheme::new(
                problem,
                method,
                real_to_real,
            )))
        }
    })
}

/// The corrected stencils from `sources` to `targets` with smoothing length
/// `h` and the interpolation of `kernel`; the kernel of every operator of a
/// run is the cubic B-spline (eq. 25).
pub(super) fn stencils<const D: usize>(
    targets: &ParticleSet<D>,
    sources: &ParticleSet<D>,
    h: f64,
    kernel: &KernelSpec,
) -> Result<Stencils<D>, InputError> {
    Stencils::build(targets, sources, CubicBSpline, h, kernel.interpolation).map_err(
        |reason: OperatorError| InputError::Operators {
            h_over_dx: kernel.h_over_dx,
            reason: reason.to_string(),
        },
    )
}
