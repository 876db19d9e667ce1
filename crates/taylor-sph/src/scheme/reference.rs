//! The Taylor step written like the equations: every particle, one after the
//! other, through eq. 19, 23, 33 and 34, with the model called at every point
//! (backward Euler, eq. I1, at the points whose source is stiff).
//! It is slow and plain on purpose: the fused block step of
//! [`super::TaylorScheme`] must give its bits (`tests/integration/fused_step.rs`).

use super::step::{field_value, impose, Problem};
use crate::balance::{Balance, HalfStepTerms};
use crate::boundary::Field;
use crate::dimension::{Components, Dim, Dimension, Strain, Tensor};
use crate::material::fails_within;
use crate::material::{Model, Point, Rates};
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

/// The fields at the virtual particles after the first step.
struct Half<const D: usize>
where
    Dim<D>: Dimension<D>,
{
    stress: Vec<Vec<f64>>,
    velocity: Vec<Vec<f64>>,
    /// ∇v^n, for the A^n - A^{n+1/2} term of the second step.
    grad_v_now: Vec<Vec<f64>>,
    damage: Vec<f64>,
    source: Vec<Vec<f64>>,
    kappa_rate: Vec<f64>,
    _dimension: std::marker::PhantomData<Dim<D>>,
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

/// The rates of every real particle at t^n (none where failed).
fn rates_now<const D: usize>(problem: &Problem<D>, now: &State<D>) -> Vec<Rates<D>>
where
    Dim<D>: Dimension<D>,
{
    (0..now.len())
        .map(|j| {
            if now.failed[j] {
                Rates::default()
            } else {
                problem.material.rates(&now.point(j))
            }
        })
        .collect()
}

/// The first step, eq. 19 and 33, at every virtual particle.
fn first_step<const D: usize>(problem: &Problem<D>, rv: &Stencils<D>, now: &State<D>) -> Half<D>
where
    Dim<D>: Dimension<D>,
{
    let (material, balance, dt) = (&problem.material, &problem.balance, problem.dt);
    let (half_dt, horizon) = (0.5 * dt, problem.source.horizon(dt));
    let rates = rates_now(problem, now);
    let source: Vec<Vec<f64>> = (0..Dim::<D>::STRESS.len())
        .map(|c| rates.iter().map(|r| r.source[c]).collect())
        .collect();
    let kappa_rate: Vec<f64> = rates.iter().map(|r| r.kappa).collect();
    let nv = rv.len();
    let arrays = |count: usize| vec![vec![0.0; nv]; count];
    let mut h = Half {
        stress: arrays(Dim::<D>::STRESS.len()),
        velocity: arrays(D),
        grad_v_now: arrays(D * D),
        damage: vec![0.0; nv],
        source: arrays(Dim::<D>::STRESS.len()),
        kappa_rate: vec![0.0; nv],
        _dimension: std::marker::PhantomData,
    };
    for k in 0..nv {
        let gathered: Vec<(f64, [f64; D])> =
            now.stress.iter().map(|f| gather(rv, k, f, None)).collect();
        let sigma = Tensor::<D>::from_fn(|c| gathered[c].0);
        let grad_stress =
            <Dim<D> as Dimension<D>>::PerStress::<[f64; D]>::from_fn(|c| gathered[c].1);
        let velocity: [(f64, [f64; D]); D] =
            std::array::from_fn(|a| gather(rv, k, &now.velocity[a], None));
        let grad_v: [[f64; D]; D] = velocity.map(|v| v.1);
        let damage = gather(rv, k, &now.damage, None).0;
        let kappa_now = gather(rv, k, &now.kappa, None).0;
        let (stress, kappa) = if material.stiff::<D>(kappa_now, horizon) {
            let predictor = Point {
                stress: Balance::<D>::half_step_stress(
                    half_dt,
                    &sigma,
                    None,
                    &balance.damaged(damage),
                    &grad_v,
                ),
                kappa: kappa_now,
                damage,
            };
            let relaxed = material.relax(&predictor, half_dt);
            (relaxed.stress, relaxed.kappa)
        } else {
            let s_n = Tensor::<D>::from_fn(|c| gather(rv, k, &source[c], None).0);
            let stress = Balance::<D>::half_step_stress(
                half_dt,
                &sigma,
                Some(&s_n),
                &balance.damaged(damage),
                &grad_v,
            );
            (
                stress,
                kappa_now + half_dt * gather(rv, k, &kappa_rate, None).0,
            )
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
        for c in 0..Dim::<D>::STRESS.len() {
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

/// The second step, eq. 23 and 34, at every real particle.
fn second_step<const D: usize>(
    problem: &Problem<D>,
    vr: &Stencils<D>,
    now: &State<D>,
    h: &Half<D>,
) -> State<D>
where
    Dim<D>: Dimension<D>,
{
    let (material, balance, dt) = (&problem.material, &problem.balance, problem.dt);
    let horizon = problem.source.horizon(dt);
    let t_next = (now.step + 1) as f64 * dt;
    // Each prescribed field at its particles: its value at t^n and t^{n+1}, and
    // its axes.
    let prescribed = |field: Field, i: usize| -> Option<(f64, f64, u8)> {
        problem.prescribed.iter().rev().find_map(|p| {
            let k = p.particles.iter().position(|&j| j == i)?;
            (p.field == field).then(|| {
                (
                    field_value(now, field, i),
                    p.history.value(t_next),
                    p.axes[k],
                )
            })
        })
    };
    let centred = |field: Field, i: usize| {
        prescribed(field, i).map(|(now, next, axes)| (0.5 * (now + next), axes))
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
            let tractions = <Dim<D> as Dimension<D>>::PerStress::<(u8, f64)>::from_fn(|c| {
                prescribed(Field::Stress(c), i)
                    .map_or((0, 0.0), |(now, next, axes)| (axes, (next - now) / dt))
            });
            Dim::<D>::traction_gradient(balance.stiffness(), &mut grad_v, &tractions);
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
        let grad_v_now: [[f64; D]; D] = std::array::from_fn(|a| {
            std::array::from_fn(|b| gather(vr, i, &h.grad_v_now[a * D + b], None).0)
        });
        let sigma = Tensor::<D>::from_fn(|c| now.stress[c][i]);
        let (stress, kappa) = if material.stiff::<D>(now.kappa[i], horizon) {
            let predictor = Point {
                stress: Balance::<D>::full_step_stress(
                    dt,
                    &sigma,
                    None,
                    &balance.damaged(now.damage[i]),
                    &grad_v,
                ),
                kappa: now.kappa[i],
                damage: now.damage[i],
            };
            let relaxed = material.relax(&predictor, dt);
            (relaxed.stress, relaxed.kappa)
        } else {
            let source = Tensor::<D>::from_fn(|c| gather(vr, i, &h.source[c], None).0);
            let damage_half = gather(vr, i, &h.damage, None).0;
            let stress = Balance::<D>::full_step_stress(
                dt,
                &sigma,
                Some(HalfStepTerms {
                    source: &source,
                    stiffness: &balance.damaged(damage_half),
                    grad_v: &grad_v_now,
                }),
                &balance.damaged(now.damage[i]),
                &grad_v,
            );
            (
                stress,
                now.kappa[i] + dt * gather(vr, i, &h.kappa_rate, None).0,
            )
        };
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
    next.rates = Default::default();
    next
}
