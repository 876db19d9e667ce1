//! What every scheme shares: what a step reads of the problem, what it
//! returns, why it fails, and how it ends (the prescribed fields at t^{n+1},
//! the divergence check).

use super::hourglass::HourglassControl;
use crate::balance::Balance;
use crate::boundary::{Field, Prescribed};
use crate::dimension::{Components, Dim, Dimension, Tensor};
use crate::material::SourceIntegration;
use crate::material::{Material, Model, Zones};
use crate::state::State;
use rayon::prelude::*;
use std::sync::Arc;
use thiserror::Error;

/// Below this many real particles a step runs on the calling thread: its work
/// is then shorter than handing it to other threads. From 2^14 particles two
/// threads take a step 1.5-1.7 times as fast as one, at 2^13 1.1-1.4 times
/// (`docs/performance.md`).
pub(crate) const PARALLEL_MIN: usize = 1 << 14;
/// Particles per parallel task of the divergence check.
const CHUNK: usize = 1 << 12;

/// What a scheme reads of the problem, whatever the scheme: the time step,
/// the material and its balance laws, the prescribed fields, where the real
/// particles are, and the bounds beyond which a result counts as divergence.
#[derive(Debug, Clone)]
pub struct Problem<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// The time step (s).
    pub dt: f64,
    /// The material.
    pub material: Material,
    /// Zones of the body with other inelastic keys of the material, if any
    /// (the Taylor scheme reads them; the elastic part is the material's).
    pub zones: Option<Arc<Zones>>,
    /// Its balance laws.
    pub balance: Balance<D>,
    /// The prescribed fields of the boundaries.
    pub prescribed: Vec<Prescribed>,
    /// The positions of the real particles (m).
    pub positions: Vec<[f64; D]>,
    /// The largest |σ| and |v| that count as finite results (Pa, m/s).
    pub bounds: (f64, f64),
    /// Whether the second step takes the velocity gradient normal to a
    /// traction edge from the rate of the traction
    /// ([`Dimension::traction_gradient`]) instead of the stencil. A body's
    /// edges do; a bar's ends keep the one-sided gradient of the paper, whose
    /// only reader there is the end particle's strain (`NOTES.md`).
    pub traction_rates: bool,
    /// How the Taylor scheme integrates the source (the collocated baselines
    /// integrate theirs explicitly).
    pub source: SourceIntegration,
    /// Real particles per block of the Taylor scheme's fused step, and per
    /// partial sum of the energy account
    /// ([`crate::scheme::block_len`] of the body's lattice).
    pub block_len: usize,
    /// The damping of the hourglass velocities after each step, if the
    /// scenario asks for it (`kernel.hourglass`).
    pub hourglass: Option<Arc<HourglassControl>>,
}

impl<const D: usize> Problem<D>
where
    Dim<D>: Dimension<D>,
{
    /// The problem of `material` with time step `dt`, prescribed fields and
    /// positions; results beyond `bounds` (|σ|, |v|) count as divergence.
    pub fn new(
        dt: f64,
        material: Material,
        prescribed: Vec<Prescribed>,
        positions: Vec<[f64; D]>,
        bounds: (f64, f64),
    ) -> Self {
        let balance = Balance::new(material.density(), material.elastic().stiffness::<D>());
        Self {
            dt,
            material,
            zones: None,
            balance,
            prescribed,
            positions,
            // Finite, so that |x| <= bound also rejects the infinities.
            bounds: (bounds.0.min(f64::MAX), bounds.1.min(f64::MAX)),
            traction_rates: false,
            source: SourceIntegration::default(),
            // Of a lattice whose planes are not known: runs of 4096 in 3D.
            block_len: super::block_len::<D>([0; D]),
            hourglass: None,
        }
    }
}

/// What one step did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepInfo<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// Steps taken after this one.
    pub step: u64,
    /// Time reached (s).
    pub time: f64,
    /// Real particles that failed during this step.
    pub failed: Vec<Failed<D>>,
    /// The kinetic and elastic energy the hourglass control took out in it
    /// (J per unit of the dimensions left out).
    pub damped: f64,
}

/// A real particle that failed in a step, with its stress and damage before it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failed<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    /// The real particle.
    pub index: usize,
    /// Its stress before the step (Pa).
    pub stress_before: Tensor<D>,
    /// Its damage before the step.
    pub damage_before: f64,
}

impl<const D: usize> Failed<D>
where
    Dim<D>: Dimension<D>,
{
    /// Particle `index` of `before`, the state before the step in which it failed.
    pub fn of(before: &State<D>, index: usize) -> Self {
        Self {
            index,
            stress_before: Tensor::<D>::from_fn(|c| before.stress[c][index]),
            damage_before: before.damage[index],
        }
    }

    /// The particles of `next` that failed in the step from `before`.
    pub(crate) fn newly(before: &State<D>, next: &State<D>) -> Vec<Self> {
        (0..next.len())
            .filter(|&i| next.failed[i] && !before.failed[i])
            .map(|i| Self::of(before, i))
            .collect()
    }
}

/// Why a step failed. The state passed to the step is left as it was before
/// the step: the last good state.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SchemeError {
    /// A value became non-finite or ran away (beyond `bound`).
    #[error(
        "the solution diverged at step {step} (t = {time:.6e} s): {quantity} = {value:.6e} at {place} \
         exceeds {bound:.3e}; the last finite state is at t = {last_time:.6e} s"
    )]
    Diverged {
        /// The step that diverged.
        step: u64,
        /// Its time (s).
        time: f64,
        /// The time of the last finite state (s).
        last_time: f64,
        /// Where: `x = ... m`, `(x, y) = (..., ...) m`.
        place: String,
        /// Which field.
        quantity: String,
        /// Its value there.
        value: f64,
        /// The bound it exceeds.
        bound: f64,
    },
}

/// `x = 8.000000e-2 m` in 1D, `(x, y) = (..., ...) m` in more dimensions.
fn place<const D: usize>(x: &[f64; D]) -> String {
    const AXES: [&str; 3] = ["x", "y", "z"];
    if D == 1 {
        return format!("x = {:.6e} m", x[0]);
    }
    let names: Vec<&str> = AXES[..D].to_vec();
    let values: Vec<String> = x.iter().map(|v| format!("{v:.6e}")).collect();
    format!("({}) = ({}) m", names.join(", "), values.join(", "))
}

/// The value of a prescribed field at particle `i` of `state`.
pub(crate) fn field_value<const D: usize>(state: &State<D>, field: Field, i: usize) -> f64 {
    match field {
        Field::Velocity(d) => state.velocity[d][i],
        Field::Stress(c) => state.stress[c][i],
    }
}

/// Sets every prescribed field of `state` to its history at time t.
pub(crate) fn impose<const D: usize>(prescribed: &[Prescribed], state: &mut State<D>, t: f64) {
    for p in prescribed {
        let value = p.history.value(t);
        let field = match p.field {
            Field::Velocity(d) => &mut state.velocity[d],
            Field::Stress(c) => &mut state.stress[c],
        };
        for (&i, scale) in p.particles.iter().zip(&p.scale) {
            field[i] = value * scale;
        }
    }
}

/// Ends a step from `state` to `next`, whose fields hold the scheme's results
/// for time `t_next`: sets the prescribed fields there, damps the hourglass
/// velocities where the problem asks for it, checks for divergence
/// where `suspect` (a scheme that has not checked its values itself passes
/// `true`), and makes `next` the state. On divergence `state` is left as it
/// was.
pub(crate) fn end_step<const D: usize>(
    problem: &Problem<D>,
    (state, next, t_next): (&mut State<D>, &mut State<D>, f64),
    suspect: bool,
    failed: Vec<Failed<D>>,
) -> Result<StepInfo<D>, SchemeError>
where
    Dim<D>: Dimension<D>,
{
    impose(&problem.prescribed, next, t_next);
    let damped = problem.hourglass.as_ref().map_or(0.0, |h| h.apply(next));
    let step = state.step + 1;
    if suspect {
        check_finite(problem, next, (step, t_next), state.time)?;
    }
    next.step = step;
    next.time = t_next;
    next.revision = crate::state::new_revision();
    std::mem::swap(state, next);
    Ok(StepInfo {
        step,
        time: t_next,
        failed,
        damped,
    })
}

/// The divergence check of a new state `next` at step `step`, time `time` (from
/// the state at `last_time`): the first value that is non-finite or beyond its
/// bound, field by field: the stress, the velocity, the strain, κ.
pub(crate) fn check_finite<const D: usize>(
    problem: &Problem<D>,
    next: &State<D>,
    (step, time): (u64, f64),
    last_time: f64,
) -> Result<(), SchemeError>
where
    Dim<D>: Dimension<D>,
{
    let (sigma_bound, v_bound) = problem.bounds;
    let named = |what: &str, names: &[&str], c: usize| {
        if names.len() == 1 {
            what.to_string()
        } else {
            format!("{what} {}", names[c])
        }
    };
    const VELOCITY: [&str; 3] = ["vx", "vy", "vz"];
    let fields = next
        .stress
        .iter()
        .enumerate()
        .map(|(c, f)| (named("stress", Dim::<D>::STRESS, c), f, sigma_bound))
        .chain(
            next.velocity
                .iter()
                .enumerate()
                .map(|(a, f)| (named("velocity", &VELOCITY[..D], a), f, v_bound)),
        )
        .chain(
            next.strain
                .iter()
                .enumerate()
                .map(|(c, f)| (named("strain", Dim::<D>::STRAIN, c), f, f64::MAX)),
        )
        .chain(std::iter::once((
            "kappa".to_string(),
            &next.kappa,
            f64::MAX,
        )));
    for (quantity, values, bound) in fields {
        let bad = |x: &f64| !x.is_finite() || x.abs() > bound;
        let any = if values.len() >= PARALLEL_MIN {
            values.par_iter().with_min_len(CHUNK).any(bad)
        } else {
            values.iter().any(bad)
        };
        if any {
            let i = values.iter().position(bad).unwrap_or(0);
            return Err(SchemeError::Diverged {
                step,
                time,
                last_time,
                place: place(&problem.positions[i]),
                quantity,
                value: values[i],
                bound,
            });
        }
    }
    Ok(())
}
