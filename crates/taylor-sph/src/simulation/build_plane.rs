//! Where a scenario of a body in plane strain becomes a simulation: the
//! checks of its values, the lattice and its edges, the boundary regions and
//! what holds where they meet, the operators, the initial state and the
//! scheme.

use super::build::{after_start, scheme, Checks, RUNAWAY_FACTOR};
use super::Simulation;
use crate::boundary::{Condition, EdgeRegions, Field, Overlap, Prescribed};
use crate::dimension::{Dim, Dimension};
use crate::exact::{Exact, UniaxialStrainExact};
use crate::initial::initial_fields;
use crate::material::{Material, Model, ZoneSpec, Zones};
use crate::particles::{Body, Cutout, Lattice};
use crate::scenario::{check_relaxation, InputError, Plan, PlaneScenario, Stability};
use crate::scheme::Problem;
use crate::stability::{free_corner_limit, SlowGrowth};
use crate::state::State;
use std::collections::BTreeSet;
use std::sync::Arc;

impl TryFrom<&PlaneScenario> for Simulation<2> {
    type Error = InputError;

    /// The simulation of a body, with the default [`Checks`].
    fn try_from(scenario: &PlaneScenario) -> Result<Self, InputError> {
        Self::build_plane(scenario, &Checks::default())
    }
}

impl Simulation<2> {
    /// Validates `scenario` against the stability limit of `checks` and builds
    /// its particles, boundary regions, operators and initial state.
    pub fn build_plane(scenario: &PlaneScenario, checks: &Checks) -> Result<Self, InputError> {
        let s = scenario;
        let mut plan = s.plan(checks.stability)?;
        if let Some(memory) = checks.memory {
            s.check_memory(&plan, memory.available, memory.runs)?;
        }
        let (body, lattice) = s.lattice()?;
        let edges = lattice.edges(s.body.size, &body);
        let faces = lattice.hole_faces();
        let regions = EdgeRegions::new(&s.boundary, &edges, &faces).map_err(|Overlap(a, b)| {
            InputError::Invalid {
                key: format!("boundary[{b}].segment"),
                message: format!(
                    "overlaps boundary[{a}] on the {} edge: segments of one edge may touch but not \
                     overlap",
                    s.boundary[b].edge.name()
                ),
            }
        })?;
        let probes = probe_particles(s, &body)?;
        let prescribed = regions.prescribed();
        let moved = moved(&prescribed);
        plan.slow_growth = slow_growth(s, &lattice, &moved);
        if let Some(corner) = free_corner(&lattice, &moved) {
            plan.courant_limit =
                free_corner_limit(s.material.elastic().poisson(), s.body.shorter_side());
            check_free_corner(s, &plan, checks.stability, body.real.positions[corner])?;
        }
        let material = s.material.clone();
        let zones = zones(s, &body)?;
        let state = plane_state(s, &body, &regions);
        let load = load_scale(s, &state, plan.t_end);
        let materials = zones
            .as_ref()
            .map_or(std::slice::from_ref(&material), |z| &z.materials);
        plan.relaxation_rate = materials
            .iter()
            .map(|m| m.relaxation_rate::<2>(2.0 * load))
            .fold(0.0, f64::max);
        plan.residual_relaxation_rate = materials
            .iter()
            .filter_map(Material::at_residual)
            .map(|m| m.relaxation_rate::<2>(2.0 * load))
            .fold(0.0, f64::max);
        if s.time.explicit_source(s.scheme)? {
            check_relaxation(s.time.key(), plan.dt, plan.relaxation_rate)?;
        }
        let bounds = (RUNAWAY_FACTOR * load, RUNAWAY_FACTOR * load / impedance(s));
        let problem = Problem {
            traction_rates: true,
            zones,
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
        Ok(Self {
            plan,
            body,
            material,
            regions: regions.regions,
            scheme,
            state,
            probes,
            snapshots: s.output.snapshots.clone(),
            exact: UniaxialStrainExact::of(s).map(|e| Arc::new(e) as Arc<dyn Exact<2>>),
            fingerprint: format!("{s:?}").into(),
            recorder: None,
        })
    }
}

/// The zones of material of the body, if it has any: the material of each
/// real and virtual particle is that of the last zone holding it. Refused
/// where a zone holds no real particle.
fn zones(s: &PlaneScenario, body: &Body<2>) -> Result<Option<Arc<Zones>>, InputError> {
    if s.zone.is_empty() {
        return Ok(None);
    }
    let mut materials = vec![s.material.clone()];
    let shapes: Vec<Cutout> = s.zone.iter().filter_map(ZoneSpec::shape).collect();
    for zone in &s.zone {
        // Checked by the plan.
        materials.push(
            zone.material(&s.material)
                .unwrap_or_else(|_| s.material.clone()),
        );
    }
    let zone_of = |p: &[f64; 2]| {
        shapes
            .iter()
            .rposition(|shape| shape.contains(*p))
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

/// The first free corner of a body: a real particle with one cell (at a
/// convex corner of the rectangle or of a hole's staircase) where no velocity
/// component is prescribed.
fn free_corner(lattice: &Lattice, moved: &BTreeSet<usize>) -> Option<usize> {
    (0..lattice.around.len()).find(|&i| lattice.around[i].count_ones() == 1 && !moved.contains(&i))
}

/// The boundary mode of the body that grows at every Courant number, if it
/// has one: a cut-out, or a boundary particle (fewer than four cells) with no
/// velocity prescribed (not in `moved`) read by stencils wider than the
/// nearest neighbours.
fn slow_growth(
    s: &PlaneScenario,
    lattice: &Lattice,
    moved: &BTreeSet<usize>,
) -> Option<SlowGrowth> {
    if !s.body.remove.is_empty() {
        return Some(SlowGrowth::Cutout);
    }
    let free_edge = (0..lattice.around.len())
        .any(|i| lattice.around[i].count_ones() < 4 && !moved.contains(&i));
    (free_edge && s.kernel.h_over_dx > NEAREST_NEIGHBOURS)
        .then_some(SlowGrowth::FreeEdgeWithWideStencils)
}

/// The largest h/dx whose stencils on a square lattice are the nearest
/// neighbours (a virtual particle reads its 4 corners; docs/plane-strain.md).
const NEAREST_NEIGHBOURS: f64 = 0.8;

/// Refuses a Courant number above the limit of a body with free corners
/// ([`free_corner_limit`]), unless `stability` allows it; `corner` is where
/// the first free corner is (m).
fn check_free_corner(
    s: &PlaneScenario,
    plan: &Plan,
    stability: Stability,
    [x, y]: [f64; 2],
) -> Result<(), InputError> {
    let limit = plan.courant_limit;
    if plan.courant <= limit + 1e-12 || stability == Stability::AllowUnstable {
        return Ok(());
    }
    let key = if s.time.courant.is_some() {
        "time.courant"
    } else {
        "time.dt"
    };
    Err(InputError::Invalid {
        key: key.into(),
        message: format!(
            "gives C = {:.4}, above {limit:.4}, the limit of a body with free corners at nu = {} \
             and {} particles across (corners where no velocity is prescribed, the first at ({x}, \
             {y}) m): a mode of the edges grows there (docs/plane-strain.md, Stability); use \
             `time.courant` <= {limit:.4} or `time.dt` <= {:.6e} s, or --allow-unstable",
            plan.courant,
            s.material.elastic().poisson(),
            s.body.shorter_side(),
            limit * plan.dt / plan.courant
        ),
    })
}

/// The real particle of each probe: the nearest to its point, which must lie
/// within a cell's diagonal of it (not in a hole).
fn probe_particles(s: &PlaneScenario, body: &Body<2>) -> Result<Vec<usize>, InputError> {
    let [dx, dy] = s.spacing();
    let reach = dx.hypot(dy);
    let positions = &body.real.positions;
    s.output
        .probes
        .iter()
        .enumerate()
        .map(|(k, &p)| {
            let i = body.real.nearest(p);
            let [x, y] = positions[i];
            if (x - p[0]).hypot(y - p[1]) > reach {
                return Err(InputError::Invalid {
                    key: format!("output.probes[{k}]"),
                    message: format!(
                        "({}, {}) m is not in the body: it lies in what `body.remove` takes \
                         away, the nearest particle is at ({x}, {y}) m",
                        p[0], p[1]
                    ),
                });
            }
            Ok(i)
        })
        .collect()
}

/// The P-wave impedance ρ c_p (Pa s/m).
fn impedance(s: &PlaneScenario) -> f64 {
    s.material.density() * s.p_wave_speed()
}

/// The largest stress the initial state and the loads produce, ρ c_p |v| for
/// a velocity, at least 1 Pa. A million times it counts as a runaway
/// (and ρ c_p |v| of that for a velocity).
fn load_scale(s: &PlaneScenario, state: &State<2>, t_end: f64) -> f64 {
    let z = impedance(s);
    let largest = |fields: &[Vec<f64>]| {
        fields
            .iter()
            .flatten()
            .fold(0.0, |m: f64, v| m.max(v.abs()))
    };
    let mut scale = largest(state.stress()).max(z * largest(state.velocity()));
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
/// takes, in each direction, the mean of two states, as the ends of a bar do
/// ([`super::build`]): the initial data, and the state its condition makes of
/// it just after t = 0, the pair (v_d, σ_ad) across the wave that carries it
/// (P along the normal, S across it); a jump of the normal stress σ_aa carries
/// λ / (λ + 2μ) of itself into the other normal stresses, as a P wave does.
/// The total strain is the elastic strain of the initial stress.
fn plane_state(s: &PlaneScenario, body: &Body<2>, regions: &EdgeRegions) -> State<2> {
    let n = body.real.len();
    let mut state = State::<2>::zeros(n);
    let elastic = *s.material.elastic();
    let stiffness = elastic.stiffness::<2>();
    let (lambda, mu, rho) = (stiffness.lambda, stiffness.mu, elastic.density);
    let modulus = Dim::<2>::p_wave_modulus(&stiffness);
    let f = state.fields_mut();
    for (i, &p) in body.real.positions.iter().enumerate() {
        let values = initial_fields(&s.initial, s.body.size, p);
        for (v, &value) in f.velocity.iter_mut().zip(&values[..2]) {
            v[i] = value;
        }
        for (s, &value) in f.stress.iter_mut().zip(&values[2..]) {
            s[i] = value;
        }
    }
    for (region, holds) in regions.regions.iter().zip(&regions.holds) {
        let (a, sign) = (region.axis, -region.outward);
        for (d, particles) in holds.iter().enumerate() {
            let normal = d == a;
            let m = if normal { modulus } else { mu };
            let z = rho * (m / rho).sqrt();
            let c = Dim::<2>::component(a, d);
            let condition = &region.conditions[d];
            let g = condition.history().value_after(0.0);
            let velocity_prescribed = matches!(condition, Condition::Velocity(_));
            for &i in particles {
                let (sigma, v) = (f.stress[c][i], f.velocity[d][i]);
                let (sigma_end, v_end) = after_start(sign, z, (sigma, v), g, velocity_prescribed);
                let new = 0.5 * (sigma + sigma_end);
                f.stress[c][i] = new;
                f.velocity[d][i] = 0.5 * (v + v_end);
                if normal {
                    let carried = lambda / modulus * (new - sigma);
                    f.stress[Dim::<2>::component(1 - a, 1 - a)][i] += carried;
                    f.stress[3][i] += carried;
                }
            }
        }
    }
    // Plane-strain compliance: ε = ((1 + ν) / E) (σ - ν (σxx + σyy) I) in the plane.
    let (e, nu) = (elastic.young_modulus, elastic.poisson());
    for i in 0..n {
        let (sxx, syy, sxy) = (f.stress[0][i], f.stress[1][i], f.stress[2][i]);
        let trace = nu * (sxx + syy);
        f.strain[0][i] = (1.0 + nu) / e * (sxx - trace);
        f.strain[1][i] = (1.0 + nu) / e * (syy - trace);
        f.strain[2][i] = (1.0 + nu) / e * sxy;
    }
    state
}
