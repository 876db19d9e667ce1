//! The Taylor step written like the equations: every particle, one after the
//! other, through eq. 19, 23, 33 and 34, with each point's own model (the
//! body's, or its zone's) called at every point: the source explicit, or by
//! backward Euler (eq. I1) where it is stiff; the damage of eq. 9 and the
//! failure within the step; the prescribed fields of the boundaries, their
//! values centred in the gradients, and the velocity gradient normal to a
//! traction boundary taken from the rate of its traction, less the source
//! and the change of stiffness, over 1 - D. It is slow and plain on purpose:
//! the fused block step of [`super::TaylorScheme`] must give its bits
//! (`tests/integration/fused_step.rs`).

use super::step::{field_value, impose, Problem};
use crate::balance::{Balance, HalfStepTerms};
use crate::boundary::Field;
use crate::dimension::{Components, Dim, Dimension, Strain, Tensor};
use crate::material::{fails_within, Material, Model, Point, Rates};
use crate::operators::Stencils;
use crate::state::State;

/// The value and the gradient of `field` at target `i` of `stencils` (eq. 27,
/// 31), its self-value in the gradient along the axes of `self_value` (value,
/// bit a for axis a) where given, else the interpolated value.
fn gather<const D: usize>(
    stencils: &Stencils<D>,
    i: usize,
    field: &[f64],
    self_value: Option<(f64, u8)>,
) -> (f64, [f64; D]) {
    let (mut value, mut sums) = (0.0, [0.0; D]);
    let s = stencils.for_each_neighbour(i, |j, w, g| {
        value += w * field[j];
        for (sum, g) in sums.iter_mut().zip(g) {
            *sum += g * field[j];
        }
    });
    let at = |b: usize| match self_value {
        Some((v, axes)) if axes >> b & 1 == 1 => v,
        _ => value,
    };
    (value, std::array::from_fn(|b| sums[b] + s[b] * at(b)))
}

/// The interpolated value of `field` at target `i` of `stencils` (eq. 27).
fn value<const D: usize>(stencils: &Stencils<D>, i: usize, field: &[f64]) -> f64 {
    gather(stencils, i, field, None).0
}

/// The model of each point: the body's material, or its zone's.
fn model_real<const D: usize>(problem: &Problem<D>, i: usize) -> &Material
where
    Dim<D>: Dimension<D>,
{
    problem
        .zones
        .as_ref()
        .map_or(&problem.material, |z| &z.materials[usize::from(z.real[i])])
}

/// The model of virtual particle `k`.
fn model_virtual<const D: usize>(problem: &Problem<D>, k: usize) -> &Material
where
    Dim<D>: Dimension<D>,
{
    problem.zones.as_ref().map_or(&problem.material, |z| {
        &z.materials[usize::from(z.virtuals[k])]
    })
}

/// The fields at the virtual particles after the first step, and what the
/// second step reads of them besides: ∇v^n (for the A^n - A^{n+1/2} term),
/// the damage and the rates at the half step.
struct Half {
    stress: Vec<Vec<f64>>,
    velocity: Vec<Vec<f64>>,
    grad_v_now: Vec<Vec<f64>>,
    damage: Vec<f64>,
    source: Vec<Vec<f64>>,
    kappa_rate: Vec<f64>,
}

/// One step of `problem` from `now`, particle by particle, with the stencils
/// from the real to the virtual particles and back.
pub fn reference_step<const D: usize>(
    problem: &Problem<D>,
    (real_to_virtual, virtual_to_real): (&Stencils<D>, &Stencils<D>),
    now: &State<D>,
) -> State<D>
where
    Dim<D>: Dimension<D>,
{
    let half = first_step(problem, real_to_virtual, now);
    second_step(problem, virtual_to_real, now, &half)
}

/// The rates S^n and κ̇^n at every real particle (none where failed), each
/// by its own model.
fn rates_now<const D: usize>(problem: &Problem<D>, now: &State<D>) -> (Vec<Vec<f64>>, Vec<f64>)
where
    Dim<D>: Dimension<D>,
{
    let rates: Vec<Rates<D>> = (0..now.len())
        .map(|j| {
            if now.failed[j] {
                Rates::default()
            } else {
                model_real(problem, j).rates(&now.point(j))
            }
        })
        .collect();
    let source = (0..Dim::<D>::STRESS.len())
        .map(|c| rates.iter().map(|r| r.source[c]).collect())
        .collect();
    (source, rates.iter().map(|r| r.kappa).collect())
}

/// The first step, eq. 19 and 33, at every virtual particle k:
/// U^{n+1/2} = U^n + dt/2 (S - A U_x)^n, and κ^{n+1/2} = κ^n + dt/2 κ̇^n, or
/// backward Euler over dt/2 where the source is stiff; then D(κ^{n+1/2}) and
/// the rates there.
fn first_step<const D: usize>(problem: &Problem<D>, rv: &Stencils<D>, now: &State<D>) -> Half
where
    Dim<D>: Dimension<D>,
{
    let (balance, half_dt) = (&problem.balance, 0.5 * problem.dt);
    let horizon = problem.source.horizon(problem.dt);
    let (source_now, kappa_rate_now) = rates_now(problem, now);
    let nv = rv.len();
    let arrays = |count: usize| vec![vec![0.0; nv]; count];
    let stresses = Dim::<D>::STRESS.len();
    let mut h = Half {
        stress: arrays(stresses),
        velocity: arrays(D),
        grad_v_now: arrays(D * D),
        damage: vec![0.0; nv],
        source: arrays(stresses),
        kappa_rate: vec![0.0; nv],
    };
    for k in 0..nv {
        let material = model_virtual(problem, k);
        let gathered: Vec<(f64, [f64; D])> =
            now.stress.iter().map(|f| gather(rv, k, f, None)).collect();
        let sigma = Tensor::<D>::from_fn(|c| gathered[c].0);
        let grad_stress =
            <Dim<D> as Dimension<D>>::PerStress::<[f64; D]>::from_fn(|c| gathered[c].1);
        let velocity: [(f64, [f64; D]); D] =
            std::array::from_fn(|a| gather(rv, k, &now.velocity[a], None));
        let grad_v: [[f64; D]; D] = velocity.map(|v| v.1);
        let damage = value(rv, k, &now.damage);
        let kappa_now = value(rv, k, &now.kappa);
        let stiffness = balance.damaged(damage);
        let (stress, kappa) = if material.stiff::<D>(kappa_now, horizon) {
            let predictor = Point {
                stress: Balance::<D>::half_step_stress(half_dt, &sigma, None, &stiffness, &grad_v),
                kappa: kappa_now,
                damage,
            };
            let relaxed = material.relax(&predictor, half_dt);
            (relaxed.stress, relaxed.kappa)
        } else {
            let s_n = Tensor::<D>::from_fn(|c| value(rv, k, &source_now[c]));
            let stress =
                Balance::<D>::half_step_stress(half_dt, &sigma, Some(&s_n), &stiffness, &grad_v);
            (stress, kappa_now + half_dt * value(rv, k, &kappa_rate_now))
        };
        let v = balance.velocity(
            half_dt,
            &velocity.map(|v| v.0),
            &Dim::<D>::divergence(&grad_stress),
        );
        let d = material.damage(kappa).max(damage).min(1.0);
        let r = if material.has_failed(kappa, d) {
            Rates::default()
        } else {
            material.rates(&Point {
                stress,
                kappa,
                damage: d,
            })
        };
        for c in 0..stresses {
            h.stress[c][k] = stress[c];
            h.source[c][k] = r.source[c];
        }
        for (a, (v, row)) in v.iter().zip(&grad_v).enumerate() {
            h.velocity[a][k] = *v;
            for (b, g) in row.iter().enumerate() {
                h.grad_v_now[a * D + b][k] = *g;
            }
        }
        (h.damage[k], h.kappa_rate[k]) = (d, r.kappa);
    }
    h
}

/// A field prescribed at a particle: its value at t^n and at t^{n+1}, and
/// the axes of the boundaries through the particle that prescribe it.
struct PrescribedAt {
    now: f64,
    next: f64,
    axes: u8,
}

/// The field `field` prescribed at real particle `i`, if it is (by the last
/// boundary that prescribes it there).
fn prescribed<const D: usize>(
    problem: &Problem<D>,
    now: &State<D>,
    (field, i): (Field, usize),
    t_next: f64,
) -> Option<PrescribedAt>
where
    Dim<D>: Dimension<D>,
{
    problem.prescribed.iter().rev().find_map(|p| {
        let k = p.particles.iter().position(|&j| j == i)?;
        (p.field == field).then(|| PrescribedAt {
            now: field_value(now, field, i),
            next: p.value_at(k, t_next),
            axes: p.axes[k],
        })
    })
}

/// ∇v^{n+1/2} at real particle `i` of a traction boundary, its derivatives
/// normal to the boundary from the rates of the prescribed stresses
/// ([`Dimension::traction_gradient`]). The stress rate of the second step
/// (eq. 23) is S^{n+1/2} + (K^{n+1/2} - K^n) : sym(∇v^n) + K^n : sym(∇v^{n+1/2})
/// with K = (1 - D) C, so a prescribed rate σ̇_c asks of C : sym(∇v^{n+1/2})
/// the rate (σ̇_c - S_c - ((K^{n+1/2} - K^n) : sym(∇v^n))_c) / (1 - D^n); a
/// failed particle, one of no stiffness left, and an elastic body (where S
/// and the change of K vanish) take σ̇_c itself.
fn traction_gradient<const D: usize>(
    problem: &Problem<D>,
    (vr, now, h): (&Stencils<D>, &State<D>, &Half),
    i: usize,
    grad_v: &mut [[f64; D]; D],
    t_next: f64,
) where
    Dim<D>: Dimension<D>,
{
    let balance = &problem.balance;
    let (damage, intact) = (now.damage[i], 1.0 - now.damage[i]);
    let stiffness_change = Dim::<D>::difference(
        &balance.damaged(value(vr, i, &h.damage)),
        &balance.damaged(damage),
    );
    let grad_v_now: [[f64; D]; D] =
        std::array::from_fn(|a| std::array::from_fn(|b| value(vr, i, &h.grad_v_now[a * D + b])));
    let change = Dim::<D>::stress_rate(&stiffness_change, &grad_v_now);
    let tractions = <Dim<D> as Dimension<D>>::PerStress::<(u8, f64)>::from_fn(|c| {
        let Some(p) = prescribed(problem, now, (Field::Stress(c), i), t_next) else {
            return (0, 0.0);
        };
        let rate = (p.next - p.now) / problem.dt;
        if !problem.material.is_inelastic() || now.failed[i] || intact <= 0.0 {
            return (p.axes, rate);
        }
        let source = value(vr, i, &h.source[c]);
        (p.axes, (rate - source - change[c]) / intact)
    });
    Dim::<D>::traction_gradient(balance.stiffness(), grad_v, &tractions);
}

/// The second step, eq. 23 and 34, at every real particle i:
/// U^{n+1} = U^n + dt (S^{n+1/2} + A^n U_x^n - A^{n+1/2} U_x^n - A^n U_x^{n+1/2}),
/// κ^{n+1} = κ^n + dt κ̇^{n+1/2}, or backward Euler over dt where the source
/// is stiff; then D(κ^{n+1}), and the failure of a point that fails within
/// the next step. The prescribed fields are imposed at t^{n+1}.
fn second_step<const D: usize>(
    problem: &Problem<D>,
    vr: &Stencils<D>,
    now: &State<D>,
    h: &Half,
) -> State<D>
where
    Dim<D>: Dimension<D>,
{
    let (balance, dt) = (&problem.balance, problem.dt);
    let t_next = (now.step + 1) as f64 * dt;
    let centred = |field: Field, i: usize| {
        prescribed(problem, now, (field, i), t_next).map(|p| (0.5 * (p.now + p.next), p.axes))
    };
    let mut next = now.clone();
    for i in 0..now.len() {
        let grad_stress = <Dim<D> as Dimension<D>>::PerStress::<[f64; D]>::from_fn(|c| {
            gather(vr, i, &h.stress[c], centred(Field::Stress(c), i)).1
        });
        let mut grad_v: [[f64; D]; D] = std::array::from_fn(|a| {
            gather(vr, i, &h.velocity[a], centred(Field::Velocity(a), i)).1
        });
        if problem.traction_rates {
            traction_gradient(problem, (vr, now, h), i, &mut grad_v, t_next);
        }
        let velocity: [f64; D] = std::array::from_fn(|a| now.velocity[a][i]);
        let v = balance.velocity(dt, &velocity, &Dim::<D>::divergence(&grad_stress));
        for (velocity, v) in next.velocity.iter_mut().zip(v) {
            velocity[i] = v;
        }
        if now.failed[i] {
            // A failed particle's material state, its strain with it, is frozen.
            next.stress.iter_mut().for_each(|s| s[i] = 0.0);
            next.damage[i] = 1.0;
            continue;
        }
        let strain = Strain::<D>::from_fn(|c| now.strain[c][i]);
        let e = Balance::<D>::strain(dt, &strain, &grad_v);
        for c in 0..Dim::<D>::STRAIN.len() {
            next.strain[c][i] = e[c];
        }
        let (stress, kappa) = full_step_stress(problem, (vr, now, h), i, &grad_v);
        let material = model_real(problem, i);
        let point = Point {
            stress,
            kappa,
            damage: material.damage(kappa).max(now.damage[i]),
        };
        let failed = fails_within(material, &point, &material.rates(&point), dt);
        for c in 0..Dim::<D>::STRESS.len() {
            next.stress[c][i] = if failed { 0.0 } else { stress[c] };
        }
        next.kappa[i] = kappa;
        next.damage[i] = if failed { 1.0 } else { point.damage };
        next.failed[i] = failed;
    }
    impose(&problem.prescribed, &mut next, t_next);
    next.step = now.step + 1;
    next.time = t_next;
    next
}

/// σ^{n+1} and κ^{n+1} at real particle `i` of a point not failed, with
/// ∇v^{n+1/2} `grad_v`: eq. 23 with the source and the half-step stiffness
/// interpolated from the virtual particles, or backward Euler over dt where
/// the point's source is stiff.
fn full_step_stress<const D: usize>(
    problem: &Problem<D>,
    (vr, now, h): (&Stencils<D>, &State<D>, &Half),
    i: usize,
    grad_v: &[[f64; D]; D],
) -> (Tensor<D>, f64)
where
    Dim<D>: Dimension<D>,
{
    let (balance, dt) = (&problem.balance, problem.dt);
    let material = model_real(problem, i);
    let sigma = Tensor::<D>::from_fn(|c| now.stress[c][i]);
    let stiffness = balance.damaged(now.damage[i]);
    if material.stiff::<D>(now.kappa[i], problem.source.horizon(dt)) {
        let predictor = Point {
            stress: Balance::<D>::full_step_stress(dt, &sigma, None, &stiffness, grad_v),
            kappa: now.kappa[i],
            damage: now.damage[i],
        };
        let relaxed = material.relax(&predictor, dt);
        return (relaxed.stress, relaxed.kappa);
    }
    let grad_v_now: [[f64; D]; D] =
        std::array::from_fn(|a| std::array::from_fn(|b| value(vr, i, &h.grad_v_now[a * D + b])));
    let source = Tensor::<D>::from_fn(|c| value(vr, i, &h.source[c]));
    let stress = Balance::<D>::full_step_stress(
        dt,
        &sigma,
        Some(HalfStepTerms {
            source: &source,
            stiffness: &balance.damaged(value(vr, i, &h.damage)),
            grad_v: &grad_v_now,
        }),
        &stiffness,
        grad_v,
    );
    (stress, now.kappa[i] + dt * value(vr, i, &h.kappa_rate))
}
