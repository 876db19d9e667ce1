//! The two-step Taylor scheme of the paper (eq. 16-23) with the corrected SPH
//! space discretisation (eq. 33-34), for the 1D bar
//!
//!   sigma_t - E (1 - D) v_x = S_sigma,   v_t - sigma_x / rho = 0   (eq. 12-14).
//!
//! First step (eq. 19, 33), at the virtual particles:
//!   U^{n+1/2} = U^n + dt/2 (S - A U_x)^n,
//! with U^n, S^n and U_x^n interpolated from the real particles (eq. 27, 31).
//!
//! Second step (eq. 23, 34), at the real particles:
//!   U^{n+1} = U^n + dt (S^{n+1/2} + A^n U_x^n - A^{n+1/2} U_x^n - A^n U_x^{n+1/2}),
//! with the half-step fields interpolated from the virtual particles.
//!
//! Only the row of sigma carries a varying coefficient, -E (1 - D); the row of v
//! has the constant -1/rho, so its A^n - A^{n+1/2} term vanishes. The internal
//! variables follow the same two steps: kappa^{n+1/2} = kappa^n + dt/2 kappa_dot^n
//! and kappa^{n+1} = kappa^n + dt kappa_dot^{n+1/2}, eps likewise with v_x; the
//! damage is D(kappa) (eq. 9) at each stage.

use crate::boundary::{Boundary, Prescribed};
use crate::material::Material;
use crate::operators::Stencils;
use crate::state::BarState;
use rayon::prelude::*;
use thiserror::Error;

/// Below this many particles a pass runs on the calling thread: the work of a
/// step is then shorter than handing it to other threads.
const PARALLEL_MIN: usize = 1 << 15;
/// Particles per parallel task.
const CHUNK: usize = 1 << 12;

/// What one step did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepInfo {
    /// Steps taken after this one.
    pub step: u64,
    /// Time reached (s).
    pub time: f64,
    /// Real particles that failed during this step.
    pub failed: Vec<Failed>,
}

/// A real particle that failed in a step, with its stress and damage before it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failed {
    pub index: usize,
    pub sigma_before: f64,
    pub damage_before: f64,
}

impl Failed {
    /// Particle `index` of `before`, the state before the step in which it failed.
    pub fn of(before: &BarState, index: usize) -> Self {
        Self {
            index,
            sigma_before: before.sigma[index],
            damage_before: before.damage[index],
        }
    }
}

/// Why a step failed. The state passed to [`TaylorScheme::step`] is left as it
/// was before the step: the last good state.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SchemeError {
    /// A value became non-finite or ran away (beyond `bound`).
    #[error(
        "the solution diverged at step {step} (t = {time:.6e} s): {quantity} = {value:.6e} at x = {x:.6e} m \
         exceeds {bound:.3e}; the last finite state is at t = {last_time:.6e} s"
    )]
    Diverged {
        step: u64,
        time: f64,
        last_time: f64,
        x: f64,
        quantity: &'static str,
        value: f64,
        bound: f64,
    },
}

/// The scheme for one bar: operators, parameters and work arrays. It holds no
/// state of the bar between steps.
#[derive(Debug, Clone)]
pub struct TaylorScheme {
    dt: f64,
    material: Material,
    left: Boundary,
    right: Boundary,
    positions: Vec<f64>,
    real_to_virtual: Stencils<1>,
    virtual_to_real: Stencils<1>,
    /// Largest |sigma| and |v| that count as finite results.
    bounds: (f64, f64),
    work: Work,
}

/// The half-step fields of one virtual particle (eq. 33), kept together: the
/// second step gathers them from its neighbours.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Half {
    sigma: f64,
    v: f64,
    damage: f64,
    source: f64,
    kappa_rate: f64,
    /// v_x at t^n, for the A^n - A^{n+1/2} term.
    dv: f64,
}

/// The half-step fields at the virtual particles (structure of arrays).
#[derive(Debug, Clone, Default)]
struct HalfFields {
    sigma: Vec<f64>,
    v: Vec<f64>,
    damage: Vec<f64>,
    source: Vec<f64>,
    kappa_rate: Vec<f64>,
    dv: Vec<f64>,
}

/// Fills two arrays with f(i), in parallel for long ones.
fn fill2(a: &mut [f64], b: &mut [f64], f: impl Fn(usize) -> (f64, f64) + Sync + Send) {
    let store = |(i, (x, y)): (usize, (&mut f64, &mut f64))| {
        (*x, *y) = f(i);
    };
    if a.len() >= PARALLEL_MIN {
        (a.par_iter_mut(), b.par_iter_mut())
            .into_par_iter()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(store);
    } else {
        a.iter_mut().zip(b.iter_mut()).enumerate().for_each(store);
    }
}

/// The new values of one real particle.
#[derive(Debug, Clone, Copy, Default)]
struct Real {
    sigma: f64,
    v: f64,
    eps: f64,
    kappa: f64,
    damage: f64,
    failed: bool,
}

/// Work arrays of one step, allocated once.
#[derive(Debug, Clone)]
struct Work {
    /// Rates at t^n at the real particles: S_sigma and kappa_dot (inelastic only).
    source_now: Vec<f64>,
    kappa_rate_now: Vec<f64>,
    /// Half-step fields at the virtual particles, one array each (the inelastic
    /// ones empty for an elastic bar).
    half: HalfFields,
    /// The next state at the real particles.
    next: BarState,
}

/// Sets the prescribed unknown of each end of `state` to its history at time t.
pub(crate) fn impose_ends(left: &Boundary, right: &Boundary, state: &mut BarState, t: f64) {
    let last = state.sigma.len() - 1;
    for (end, i) in [(left, 0), (right, last)] {
        let value = end.value(t);
        match end.prescribed() {
            Prescribed::Stress => state.sigma[i] = value,
            Prescribed::Velocity => state.velocity[i] = value,
        }
    }
}

/// The divergence check of a new state `next` at step `step`, time `time` (from
/// the state at `last_time`): the first value that is non-finite or beyond its bound.
pub(crate) fn check_finite(
    next: &BarState,
    positions: &[f64],
    (sigma_bound, v_bound): (f64, f64),
    (step, time): (u64, f64),
    last_time: f64,
) -> Result<(), SchemeError> {
    for (quantity, values, bound) in [
        ("stress", &next.sigma, sigma_bound),
        ("velocity", &next.velocity, v_bound),
        ("strain", &next.eps, f64::MAX),
        ("kappa", &next.kappa, f64::MAX),
    ] {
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
                x: positions[i],
                quantity,
                value: values[i],
                bound,
            });
        }
    }
    Ok(())
}

impl TaylorScheme {
    /// A scheme of time step `dt` for a bar of real-particle `positions` and
    /// `material`, with ends `left` and `right` and the corrected stencils between
    /// the sets; results beyond `bounds` (|sigma|, |v|) count as divergence.
    pub fn new(
        dt: f64,
        material: Material,
        (left, right): (Boundary, Boundary),
        positions: Vec<f64>,
        (real_to_virtual, virtual_to_real): (Stencils<1>, Stencils<1>),
        bounds: (f64, f64),
    ) -> Self {
        let nv = real_to_virtual.len();
        let nr = virtual_to_real.len();
        let inelastic = !matches!(material, Material::Elastic(_));
        let rates = if inelastic { nr } else { 0 };
        let work = Work {
            source_now: vec![0.0; rates],
            kappa_rate_now: vec![0.0; rates],
            half: HalfFields {
                sigma: vec![0.0; nv],
                v: vec![0.0; nv],
                damage: vec![0.0; if inelastic { nv } else { 0 }],
                source: vec![0.0; if inelastic { nv } else { 0 }],
                kappa_rate: vec![0.0; if inelastic { nv } else { 0 }],
                dv: vec![0.0; if inelastic { nv } else { 0 }],
            },
            next: BarState::zeros(nr),
        };
        Self {
            dt,
            material,
            left,
            right,
            positions,
            real_to_virtual,
            virtual_to_real,
            bounds,
            work,
        }
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The stencils from the real to the virtual particles.
    pub fn real_to_virtual(&self) -> &Stencils<1> {
        &self.real_to_virtual
    }

    /// The stencils from the virtual to the real particles.
    pub fn virtual_to_real(&self) -> &Stencils<1> {
        &self.virtual_to_real
    }

    /// Bytes of the work arrays.
    pub fn work_bytes(&self) -> usize {
        let w = &self.work;
        (w.source_now.capacity() + w.kappa_rate_now.capacity()) * 8
            + [
                &w.half.sigma,
                &w.half.v,
                &w.half.damage,
                &w.half.source,
                &w.half.kappa_rate,
                &w.half.dv,
            ]
            .iter()
            .map(|a| a.capacity() * 8)
            .sum::<usize>()
            + w.next.sigma.capacity() * (5 * 8 + 1)
    }

    /// Advances `state` by one step, or leaves it untouched and says why not.
    pub fn step(&mut self, state: &mut BarState) -> Result<StepInfo, SchemeError> {
        if matches!(self.material, Material::Elastic(_)) {
            self.step_with::<false>(state)
        } else {
            self.step_with::<true>(state)
        }
    }

    /// One step; `INELASTIC = false` leaves out the source, the damage and the
    /// internal variables, which vanish for the elastic material: the arithmetic
    /// of the rest is the same, so an inelastic bar below its yield stress gives
    /// the elastic bits.
    fn step_with<const INELASTIC: bool>(
        &mut self,
        state: &mut BarState,
    ) -> Result<StepInfo, SchemeError> {
        let dt = self.dt;
        let material = &self.material;
        let inv_rho = 1.0 / material.density();
        let e = material.young_modulus();
        let t_next = (state.step + 1) as f64 * dt;
        let Work {
            source_now,
            kappa_rate_now,
            half,
            next,
        } = &mut self.work;

        // Rates at t^n at the real particles (zero where failed).
        if INELASTIC {
            fill2(source_now, kappa_rate_now, |i| {
                if state.failed[i] {
                    (0.0, 0.0)
                } else {
                    let r = material.rates(state.sigma[i], state.kappa[i], state.damage[i]);
                    (r.sigma, r.kappa)
                }
            });
        }
        let (source_now, kappa_rate_now) = (&*source_now, &*kappa_rate_now);

        // First step, eq. 19 and 33: U^{n+1/2} at the virtual particles.
        let rv = &self.real_to_virtual;
        let virtual_at = |k: usize| -> Half {
            let (mut sigma, mut v, mut dsigma, mut dv) = (0.0, 0.0, 0.0, 0.0);
            let (mut damage, mut kappa, mut source, mut kappa_rate) = (0.0, 0.0, 0.0, 0.0);
            let self_weight = if let Some((start, ws, gs, sw)) = rv.window(k) {
                // The interior: a window of consecutive real particles.
                let end = start + ws.len();
                let (ss, vs) = (&state.sigma[start..end], &state.velocity[start..end]);
                for (((&w, &g), &sj), &vj) in ws.iter().zip(gs).zip(ss).zip(vs) {
                    sigma += w * sj;
                    v += w * vj;
                    dsigma += g * sj;
                    dv += g * vj;
                }
                if INELASTIC {
                    let (ds, ks) = (&state.damage[start..end], &state.kappa[start..end]);
                    let (sn, kn) = (&source_now[start..end], &kappa_rate_now[start..end]);
                    for ((((&w, &dj), &kj), &sj), &rj) in ws.iter().zip(ds).zip(ks).zip(sn).zip(kn)
                    {
                        damage += w * dj;
                        kappa += w * kj;
                        source += w * sj;
                        kappa_rate += w * rj;
                    }
                }
                sw
            } else {
                rv.for_each_neighbour(k, |j, w, g| {
                    let (sj, vj) = (state.sigma[j], state.velocity[j]);
                    sigma += w * sj;
                    v += w * vj;
                    dsigma += g[0] * sj;
                    dv += g[0] * vj;
                    if INELASTIC {
                        damage += w * state.damage[j];
                        kappa += w * state.kappa[j];
                        source += w * source_now[j];
                        kappa_rate += w * kappa_rate_now[j];
                    }
                })[0]
            };
            dsigma += self_weight * sigma;
            dv += self_weight * v;
            let v_half = v + 0.5 * dt * inv_rho * dsigma;
            if !INELASTIC {
                return Half {
                    sigma: sigma + 0.5 * dt * (e * dv),
                    v: v_half,
                    ..Default::default()
                };
            }
            let sigma_half = sigma + 0.5 * dt * (source + e * (1.0 - damage) * dv);
            let kappa_half = kappa + 0.5 * dt * kappa_rate;
            let damage_half = material.damage(kappa_half).max(damage).min(1.0);
            let r = if material.has_failed(kappa_half, damage_half) {
                Default::default()
            } else {
                material.rates(sigma_half, kappa_half, damage_half)
            };
            Half {
                sigma: sigma_half,
                v: v_half,
                damage: damage_half,
                source: r.sigma,
                kappa_rate: r.kappa,
                dv,
            }
        };
        if INELASTIC {
            let out = &mut *half;
            let nv = out.sigma.len();
            let all = (
                &mut out.sigma[..],
                &mut out.v[..],
                &mut out.damage[..],
                &mut out.source[..],
                &mut out.kappa_rate[..],
                &mut out.dv[..],
            );
            let store = |(k, (a, b, c, d, e2, f)): (
                usize,
                (&mut f64, &mut f64, &mut f64, &mut f64, &mut f64, &mut f64),
            )| {
                let h = virtual_at(k);
                (*a, *b, *c, *d, *e2, *f) = (h.sigma, h.v, h.damage, h.source, h.kappa_rate, h.dv);
            };
            if nv >= PARALLEL_MIN {
                (
                    all.0.par_iter_mut(),
                    all.1.par_iter_mut(),
                    all.2.par_iter_mut(),
                    all.3.par_iter_mut(),
                    all.4.par_iter_mut(),
                    all.5.par_iter_mut(),
                )
                    .into_par_iter()
                    .with_min_len(CHUNK)
                    .enumerate()
                    .for_each(store);
            } else {
                all.0
                    .iter_mut()
                    .zip(all.1.iter_mut())
                    .zip(all.2.iter_mut())
                    .zip(all.3.iter_mut())
                    .zip(all.4.iter_mut())
                    .zip(all.5.iter_mut())
                    .map(|(((((a, b), c), d), e2), f)| (a, b, c, d, e2, f))
                    .enumerate()
                    .for_each(store);
            }
        } else {
            fill2(&mut half.sigma, &mut half.v, |k| {
                let h = virtual_at(k);
                (h.sigma, h.v)
            });
        }
        let half = &*half;

        // Boundary values over the step: the prescribed unknown of each end,
        // centred in time between t^n and t^{n+1} (exact at C = 1, NOTES.md).
        let last = state.sigma.len() - 1;
        let centred = |end: &Boundary, i: usize| {
            let now = match end.prescribed() {
                Prescribed::Stress => state.sigma[i],
                Prescribed::Velocity => state.velocity[i],
            };
            (end.prescribed(), 0.5 * (now + end.value(t_next)))
        };
        let ends = [
            (0, centred(&self.left, 0)),
            (last, centred(&self.right, last)),
        ];

        // Second step, eq. 23 and 34: U^{n+1} at the real particles.
        let vr = &self.virtual_to_real;
        let real = |i: usize| -> Real {
            let (mut sigma_self, mut v_self, mut dsigma_half, mut dv_half) = (0.0, 0.0, 0.0, 0.0);
            let (mut dv_now, mut damage_half, mut source_half, mut kappa_rate_half) =
                (0.0, 0.0, 0.0, 0.0);
            let self_weight = if let Some((start, ws, gs, sw)) = vr.window(i) {
                let end = start + ws.len();
                let (hs, hv) = (&half.sigma[start..end], &half.v[start..end]);
                for (((&w, &g), &sj), &vj) in ws.iter().zip(gs).zip(hs).zip(hv) {
                    sigma_self += w * sj;
                    v_self += w * vj;
                    dsigma_half += g * sj;
                    dv_half += g * vj;
                }
                if INELASTIC {
                    let (hd, hdam) = (&half.dv[start..end], &half.damage[start..end]);
                    let (hsrc, hk) = (&half.source[start..end], &half.kappa_rate[start..end]);
                    for ((((&w, &a), &b), &c), &d) in ws.iter().zip(hd).zip(hdam).zip(hsrc).zip(hk)
                    {
                        dv_now += w * a;
                        damage_half += w * b;
                        source_half += w * c;
                        kappa_rate_half += w * d;
                    }
                }
                sw
            } else {
                vr.for_each_neighbour(i, |j, w, g| {
                    let (sj, vj) = (half.sigma[j], half.v[j]);
                    sigma_self += w * sj;
                    v_self += w * vj;
                    dsigma_half += g[0] * sj;
                    dv_half += g[0] * vj;
                    if INELASTIC {
                        dv_now += w * half.dv[j];
                        damage_half += w * half.damage[j];
                        source_half += w * half.source[j];
                        kappa_rate_half += w * half.kappa_rate[j];
                    }
                })[0]
            };
            if i == 0 || i == last {
                for &(j, (which, value)) in &ends {
                    if i == j {
                        match which {
                            Prescribed::Stress => sigma_self = value,
                            Prescribed::Velocity => v_self = value,
                        }
                    }
                }
            }
            dsigma_half += self_weight * sigma_self;
            dv_half += self_weight * v_self;
            let v = state.velocity[i] + dt * inv_rho * dsigma_half;
            if !INELASTIC {
                return Real {
                    sigma: state.sigma[i] + dt * (e * dv_half),
                    v,
                    eps: state.eps[i] + dt * dv_half,
                    ..Default::default()
                };
            }
            if state.failed[i] {
                return Real {
                    sigma: 0.0,
                    v,
                    eps: state.eps[i],
                    kappa: state.kappa[i],
                    damage: 1.0,
                    failed: true,
                };
            }
            let modulus_now = e * (1.0 - state.damage[i]);
            let modulus_half = e * (1.0 - damage_half);
            let sigma = state.sigma[i]
                + dt * (source_half
                    + (modulus_half - modulus_now) * dv_now
                    + modulus_now * dv_half);
            let kappa = state.kappa[i] + dt * kappa_rate_half;
            let damage = material.damage(kappa).max(state.damage[i]);
            let failed = material.fails_within(sigma, kappa, damage, dt);
            Real {
                sigma: if failed { 0.0 } else { sigma },
                v,
                eps: state.eps[i] + dt * dv_half,
                kappa,
                damage: if failed { 1.0 } else { damage },
                failed,
            }
        };
        let n = state.sigma.len();
        let store = |i: usize,
                     (s, v, e, k, d, f): (
            &mut f64,
            &mut f64,
            &mut f64,
            &mut f64,
            &mut f64,
            &mut bool,
        )| {
            let r = real(i);
            *s = r.sigma;
            *v = r.v;
            *e = r.eps;
            if INELASTIC {
                *k = r.kappa;
                *d = r.damage;
                *f = r.failed;
            }
        };
        let fields = (
            &mut next.sigma[..],
            &mut next.velocity[..],
            &mut next.eps[..],
            &mut next.kappa[..],
            &mut next.damage[..],
            &mut next.failed[..],
        );
        if n >= PARALLEL_MIN {
            (
                fields.0.par_iter_mut(),
                fields.1.par_iter_mut(),
                fields.2.par_iter_mut(),
                fields.3.par_iter_mut(),
                fields.4.par_iter_mut(),
                fields.5.par_iter_mut(),
            )
                .into_par_iter()
                .with_min_len(CHUNK)
                .enumerate()
                .for_each(|(i, x)| store(i, x));
        } else {
            for (i, x) in fields
                .0
                .iter_mut()
                .zip(fields.1.iter_mut())
                .zip(fields.2.iter_mut())
                .zip(fields.3.iter_mut())
                .zip(fields.4.iter_mut())
                .zip(fields.5.iter_mut())
                .map(|(((((s, v), e), k), d), f)| (s, v, e, k, d, f))
                .enumerate()
            {
                store(i, x);
            }
        }

        // Essential conditions at t^{n+1}.
        impose_ends(&self.left, &self.right, next, t_next);

        let step = state.step + 1;
        check_finite(
            next,
            &self.positions,
            self.bounds,
            (step, t_next),
            state.time,
        )?;
        let newly_failed = if INELASTIC {
            (0..n)
                .filter(|&i| next.failed[i] && !state.failed[i])
                .map(|i| Failed::of(state, i))
                .collect()
        } else {
            Vec::new()
        };
        next.step = step;
        next.time = t_next;
        std::mem::swap(state, next);
        Ok(StepInfo {
            step,
            time: t_next,
            failed: newly_failed,
        })
    }
}
