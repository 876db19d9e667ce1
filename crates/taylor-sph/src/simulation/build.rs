//! The one place where a scenario becomes a simulation, for a body of any
//! dimension: every check of its values, of the stability and of the
//! memory, then the lattice and its faces, the boundary regions and what
//! holds where they meet, the kernel and the operators, the initial state
//! and the scheme.

use super::Simulation;
use crate::boundary::{Condition, FaceRegions, Field, Overlap, Prescribed};
use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::formula::Value;
use crate::geometry::{Lattice, AXES};
use crate::initial::initial_fields;
use crate::kernel::CubicBSpline;
use crate::material::{Material, Model, Zones};
use crate::operators::{OperatorError, Stencils};
use crate::particles::{Body, ParticleSet};
use crate::scenario::{check_relaxation, InputError, KernelSpec, Plan, Scenario, Stability};
use crate::scheme::{
    block_len, CollocatedScheme, HourglassControl, Problem, RungeKutta, Scheme, SchemeKind,
    TaylorScheme,
};
use crate::stability::{boundary_cautions, free_corner_limit_of};
use crate::state::State;
use std::collections::BTreeSet;
use std::sync::Arc;

/// Results beyond this multiple of the largest load count as runaway.
const RUNAWAY_FACTOR: f64 = 1e6;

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
    pub fn plan<const D: usize>(&self, scenario: &Scenario<D>) -> Result<Plan, InputError>
    where
        Dim<D>: Dimension<D>,
    {
        self.unspelled_plan(scenario)
            .map_err(|e| e.spelled(&scenario.spelling))
    }

    /// [`Checks::plan`], its errors naming the canonical keys.
    fn unspelled_plan<const D: usize>(&self, s: &Scenario<D>) -> Result<Plan, InputError>
    where
        Dim<D>: Dimension<D>,
    {
        let plan = s.checked_plan(self.stability)?;
        if let Some(memory) = self.memory {
            s.refuse_beyond_memory(&plan, memory.available, memory.runs)?;
        }
        Ok(plan)
    }
}

impl<const D: usize> TryFrom<&Scenario<D>> for Simulation<D>
where
    Dim<D>: Dimension<D>,
{
    type Error = InputError;

    /// The simulation of a body, with the default [`Checks`]: a Courant
    /// number above the stability limit is refused.
    fn try_from(scenario: &Scenario<D>) -> Result<Self, InputError> {
        Self::build(scenario, &Checks::default())
    }
}

impl<const D: usize> Simulation<D>
where
    Dim<D>: Dimension<D>,
{
    /// Validates `scenario` against `checks` and builds its particles,
    /// boundary regions, operators and initial state. Errors name their keys
    /// as the scenario's file spelled them.
    pub fn build(scenario: &Scenario<D>, checks: &Checks) -> Result<Self, InputError> {
        Self::assemble(scenario, checks).map_err(|e| e.spelled(&scenario.spelling))
    }

    fn assemble(s: &Scenario<D>, checks: &Checks) -> Result<Self, InputError> {
        let mut plan = checks.unspelled_plan(s)?;
        let (body, lattice) = s.lattice()?;
        let regions = regions(s, &body, &lattice)?;
        let probes = probe_particles(s, &body)?;
        let prescribed = regions.prescribed();
        let moved = moved(&prescribed);
        let nu = s.material.elastic().poisson();
        let cautions = boundary_cautions(&lattice, &moved, s.kernel.h_over_dx);
        plan.slow_growth = cautions.slow_growth;
        if let Some(corner) = cautions.free_corner {
            plan.courant_limit = free_corner_limit_of(D, nu, s.body.shorter_side());
            check_free_corner(s, &plan, checks.stability, body.real.positions[corner])?;
        }
        let material = s.material.clone();
        let zones = zones(s, &body)?;
        let state = initial_state(s, &body, &lattice, &regions);
        let load = load_scale(s, &state, plan.t_end);
        let materials = zones
            .as_ref()
            .map_or(std::slice::from_ref(&material), |z| &z.materials);
        plan.relaxation_rate = materials
            .iter()
            .map(|m| m.relaxation_rate::<D>(2.0 * load))
            .fold(0.0, f64::max);
        plan.residual_relaxation_rate = materials
            .iter()
            .filter_map(Material::at_residual)
            .map(|m| m.relaxation_rate::<D>(2.0 * load))
            .fold(0.0, f64::max);
        if s.time.explicit_source(s.scheme)? {
            check_relaxation(s.time.key(), plan.dt, plan.relaxation_rate)?;
        }
        let bounds = (RUNAWAY_FACTOR * load, RUNAWAY_FACTOR * load / impedance(s));
        let hourglass = (s.kernel.hourglass > 0.0).then(|| {
            Arc::new(HourglassControl::new(
                &lattice.cells(),
                (&body.weights, material.density(), {
                    let elastic = material.elastic();
                    (elastic.young_modulus, elastic.poisson())
                }),
                held_fields(&prescribed, body.real.len()),
                s.kernel.hourglass * plan.courant,
            ))
        });
        let problem = Problem {
            // A bar's ends keep the one-sided gradient of the paper, whose
            // only reader there is the end particle's strain (`NOTES.md`).
            traction_rates: D > 1,
            zones,
            source: s.time.source,
            block_len: block_len(lattice.counts),
            hourglass,
            ..Problem::new(
                plan.dt,
                material.clone(),
                prescribed,
                body.real.positions.clone(),
                bounds,
            )
        };
        let scheme = scheme(s.scheme, problem, &body, &s.kernel)?;
        Ok(Self {
            plan,
            body,
            lattice,
            material,
            regions: regions.regions,
            scheme,
            state,
            probes,
            snapshots: s.output.snapshots.clone(),
            exact: crate::exact::of(s),
            fingerprint: format!("{s:?}").into(),
            recorder: None,
            waiting: Default::default(),
        })
    }
}

/// For each of `n` real particles, bit a set where its velocity component
/// a is prescribed, bit 8 + c where its stress component c is.
fn held_fields(prescribed: &[Prescribed], n: usize) -> Vec<u16> {
    let mut held = vec![0u16; n];
    for p in prescribed {
        let bit = match p.field {
            Field::Velocity(a) => a,
            Field::Stress(c) => 8 + c,
        };
        for &i in &p.particles {
            held[i] |= 1 << bit;
        }
    }
    held
}

/// The boundary regions of the body's faces, the holes' faces free.
fn regions<const D: usize>(
    s: &Scenario<D>,
    body: &Body<D>,
    lattice: &Lattice<D>,
) -> Result<FaceRegions<D>, InputError>
where
    Dim<D>: Dimension<D>,
{
    let faces = lattice.faces(s.body.size, body);
    let openings = lattice.openings();
    let keyed: Vec<_> = s
        .boundary
        .iter()
        .enumerate()
        .map(|(k, b)| (s.spelling.key(&format!("boundary[{k}]")), b))
        .collect();
    FaceRegions::new(&keyed, &faces, &openings).map_err(|Overlap(a, b)| {
        let face = s.boundary[b].face;
        let plane: Vec<usize> = (0..D).filter(|&x| x != face.axis).collect();
        let key = match plane[..] {
            [along] => format!("boundary[{b}].patch.{}", AXES[along]),
            _ => format!("boundary[{b}].patch"),
        };
        InputError::Invalid {
            key,
            message: format!(
                "overlaps {} on the {} face: patches of one face may touch but not overlap",
                s.spelling.key(&format!("boundary[{a}]")),
                face.name()
            ),
        }
    })
}

/// The zones of material of the body, if it has any: the material of each
/// real and virtual particle is that of the last zone holding it. Refused
/// where a zone holds no real particle.
fn zones<const D: usize>(
    s: &Scenario<D>,
    body: &Body<D>,
) -> Result<Option<Arc<Zones>>, InputError> {
    if s.zone.is_empty() {
        return Ok(None);
    }
    let mut materials = vec![s.material.clone()];
    for zone in &s.zone {
        // Checked by the plan.
        materials.push(
            zone.values
                .material(&s.material)
                .unwrap_or_else(|_| s.material.clone()),
        );
    }
    let zone_of = |p: &[f64; D]| {
        s.zone
            .iter()
            .rposition(|zone| zone.shape.contains(*p))
            .map_or(0, |k| k as u8 + 1)
    };
    let real: Vec<u8> = body.real.positions.iter().map(zone_of).collect();
    for k in 0..s.zone.len() {
        if !real.contains(&(k as u8 + 1)) {
            return Err(InputError::Invalid {
                key: format!("zone[{k}]"),
                message: "holds no real particle of its own (it is too small for the spacing, \
                          or later zones cover it)"
                    .into(),
            });
        }
    }
    let virtuals = body.virtual_.positions.iter().map(zone_of).collect();
    Ok(Some(Arc::new(Zones {
        materials,
        real,
        virtuals,
    })))
}

/// The particles where a velocity component is prescribed.
fn moved(prescribed: &[Prescribed]) -> BTreeSet<usize> {
    prescribed
        .iter()
        .filter(|p| matches!(p.field, Field::Velocity(_)))
        .flat_map(|p| p.particles.iter().copied())
        .collect()
}

/// Refuses a Courant number above the limit of a body with free corners
/// ([`free_corner_limit_of`]), unless `stability` allows it; `corner` is where
/// the first free corner is (m).
fn check_free_corner<const D: usize>(
    s: &Scenario<D>,
    plan: &Plan,
    stability: Stability,
    corner: [f64; D],
) -> Result<(), InputError> {
    let limit = plan.courant_limit;
    if plan.courant <= limit + 1e-12 || stability == Stability::AllowUnstable {
        return Ok(());
    }
    let at: Vec<String> = corner.iter().map(|x| x.to_string()).collect();
    Err(InputError::Invalid {
        key: s.time.key().into(),
        message: format!(
            "gives C = {:.4}, above {limit:.4}, the limit of a body with free corners at nu = {} \
             and {} particles across (corners where no velocity is prescribed, the first at ({}) \
             m): a mode of the edges grows there ({}, Stability); use `time.courant` <= \
             {limit:.4} or `time.dt` <= {:.6e} s, or --allow-unstable",
            plan.courant,
            s.material.elastic().poisson(),
            s.body.shorter_side(),
            at.join(", "),
            crate::stability::stability_doc(D),
            limit * plan.dt / plan.courant
        ),
    })
}

/// The real particle of each probe: the nearest to its point, which must lie
/// within a cell's diagonal of it (not in a hole).
fn probe_particles<const D: usize>(
    s: &Scenario<D>,
    body: &Body<D>,
) -> Result<Vec<usize>, InputError> {
    let reach = s.body.spacing().iter().fold(0.0f64, |d, &h| d.hypot(h));
    let positions = &body.real.positions;
    let show = |p: &[f64; D]| {
        let at: Vec<String> = p.iter().map(|x| x.to_string()).collect();
        format!("({})", at.join(", "))
    };
    s.output
        .probes
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let i = body.real.nearest(*p);
            let q = positions[i];
            let distance = (0..D).fold(0.0f64, |d, a| d.hypot(q[a] - p[a]));
            if distance > reach {
                return Err(InputError::Invalid {
                    key: format!("output.probes[{k}]"),
                    message: format!(
                        "{} m is not in the body: it lies in what `body.remove` takes away, the \
                         nearest particle is at {} m",
                        show(p),
                        show(&q)
                    ),
                });
            }
            Ok(i)
        })
        .collect()
}

/// The P-wave modulus M of the body's material: E in a bar, λ + 2μ in plane
/// strain.
fn p_wave_modulus<const D: usize>(s: &Scenario<D>) -> f64
where
    Dim<D>: Dimension<D>,
{
    Dim::<D>::p_wave_modulus(&s.material.elastic().stiffness::<D>())
}

/// The P-wave impedance ρ c_p (Pa s/m).
fn impedance<const D: usize>(s: &Scenario<D>) -> f64
where
    Dim<D>: Dimension<D>,
{
    Dim::<D>::impedance(s.material.density(), p_wave_modulus(s))
}

/// The largest stress the initial state, the initial entries' numbers and
/// the loads produce, ρ c_p |v| for a velocity, at least 1 Pa. A million
/// times it counts as a runaway (and ρ c_p |v| of that for a velocity).
fn load_scale<const D: usize>(s: &Scenario<D>, state: &State<D>, t_end: f64) -> f64
where
    Dim<D>: Dimension<D>,
{
    let z = impedance(s);
    let largest = |fields: &[Vec<f64>]| {
        fields
            .iter()
            .flatten()
            .fold(0.0, |m: f64, v| m.max(v.abs()))
    };
    let mut scale = largest(state.stress()).max(z * largest(state.velocity()));
    let number = |v: &Value| match v {
        Value::Number(x) => x.abs(),
        Value::Formula(_) => 0.0,
    };
    for e in &s.initial {
        for v in &e.velocity {
            scale = scale.max(z * number(v));
        }
        for v in &e.stress {
            scale = scale.max(number(v));
        }
    }
    for b in &s.boundary {
        let factor = if b.condition.prescribes_velocity() {
            z
        } else {
            1.0
        };
        for (_, h) in b.condition.histories() {
            scale = scale.max(factor * h.max_abs(t_end));
        }
    }
    scale.max(1.0)
}

/// The initial state at the real particles of a body.
///
/// Every particle takes the `[[initial]]` entries. A boundary particle then
/// takes, in each direction, the mean of two states: the initial data, and
/// the state its condition makes of it just after t = 0, the pair (v_d, σ_ad)
/// across the wave that carries it (P along the normal, S across it). Where
/// the two agree this is the initial data; where they differ the boundary is
/// a jump, and the mean is what keeps the scheme exact at C = 1 and matches
/// the exact solution's convention. A jump of the normal stress σ_aa carries
/// λ / (λ + 2μ) of itself into the other normal stresses, as a P wave does.
/// The total strain is the elastic strain of the initial stress.
fn initial_state<const D: usize>(
    s: &Scenario<D>,
    body: &Body<D>,
    lattice: &Lattice<D>,
    regions: &FaceRegions<D>,
) -> State<D>
where
    Dim<D>: Dimension<D>,
{
    let n = body.real.len();
    let components = Dim::<D>::STRESS.len();
    let mut state = State::<D>::zeros(n);
    let elastic = *s.material.elastic();
    let stiffness = elastic.stiffness::<D>();
    let rho = elastic.density;
    let modulus = Dim::<D>::p_wave_modulus(&stiffness);
    let mu = shear_modulus::<D>(&stiffness);
    let f = state.fields_mut();
    for (i, &p) in body.real.positions.iter().enumerate() {
        let values = initial_fields(
            &s.initial,
            s.body.size,
            p,
            lattice.around[i],
            D + components,
        );
        for (v, &value) in f.velocity.iter_mut().zip(&values[..D]) {
            v[i] = value;
        }
        for (s, &value) in f.stress.iter_mut().zip(&values[D..]) {
            s[i] = value;
        }
    }
    for ((region, holds), scales) in regions
        .regions
        .iter()
        .zip(&regions.holds)
        .zip(&regions.scales)
    {
        let (a, sign) = (region.axis, -region.outward);
        let along: [[f64; D]; D] = std::array::from_fn(|x| {
            std::array::from_fn(|y| if x == a && y == a { 1.0 } else { 0.0 })
        });
        let rate = Dim::<D>::stress_rate(&stiffness, &along);
        let normal_c = Dim::<D>::component(a, a);
        let lateral: Vec<usize> = Dim::<D>::NORMALS
            .iter()
            .copied()
            .filter(|&c| c != normal_c)
            .collect();
        for (d, particles) in holds.iter().enumerate() {
            let normal = d == a;
            let m = if normal { modulus } else { mu };
            let z = Dim::<D>::impedance(rho, m);
            let c = Dim::<D>::component(a, d);
            let condition = &region.conditions[d];
            let g = condition.history().value_after(0.0);
            let velocity_prescribed = matches!(condition, Condition::Velocity(_));
            for (&i, scale) in particles.iter().zip(&scales[d]) {
                let g = g * scale;
                let (sigma, v) = (f.stress[c][i], f.velocity[d][i]);
                let (sigma_end, v_end) = after_start(sign, z, (sigma, v), g, velocity_prescribed);
                let new = 0.5 * (sigma + sigma_end);
                f.stress[c][i] = new;
                f.velocity[d][i] = 0.5 * (v + v_end);
                if normal {
                    for &l in &lateral {
                        f.stress[l][i] += rate[l] / rate[normal_c] * (new - sigma);
                    }
                }
            }
        }
    }
    let (e, nu) = (elastic.young_modulus, elastic.poisson());
    for i in 0..n {
        let stress = Tensor::<D>::from_fn(|c| f.stress[c][i]);
        let strain = Dim::<D>::elastic_strain(e, nu, &stress);
        for (component, value) in f.strain.iter_mut().zip(strain) {
            component[i] = value;
        }
    }
    state
}

/// The shear modulus μ of a stiffness, σ̇xy / (∂vx/∂y) of a simple shear (0
/// in a bar, which carries no shear wave).
fn shear_modulus<const D: usize>(stiffness: &<Dim<D> as Dimension<D>>::Stiffness) -> f64
where
    Dim<D>: Dimension<D>,
{
    if D < 2 {
        return 0.0;
    }
    let shear: [[f64; D]; D] =
        std::array::from_fn(|a| std::array::from_fn(|b| if a == 0 && b == 1 { 1.0 } else { 0.0 }));
    Dim::<D>::stress_rate(stiffness, &shear)[Dim::<D>::component(0, 1)]
}

/// The (σ, v) that a boundary condition makes of the state (σ, v) of a
/// boundary particle just after t = 0: the prescribed one of the pair from its
/// history's value `g` there, the other from the invariant leaving the body
/// along the boundary's normal, σ + sign Z v (sign = 1 where the normal points
/// to -x, as at x = 0 of a bar; -1 where it points to +x). `z` is the
/// impedance of the wave that carries the pair.
fn after_start(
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
fn scheme<const D: usize>(
    kind: SchemeKind,
    problem: Problem<D>,
    body: &Body<D>,
    kernel: &KernelSpec,
) -> Result<Scheme<D>, InputError>
where
    Dim<D>: Dimension<D>,
{
    let h = kernel.h_over_dx * body.spacing;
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
fn stencils<const D: usize>(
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
