//! The checks of a scenario's values, each error naming its dotted key.

use super::{first_step_at_or_after, load_scale, InputError, Plan, Scenario, TimeSpec};
use crate::boundary::History;
use crate::material::{Material, Model};
use crate::scheme::{SchemeKind, SourceIntegration};

/// Whether a Courant number beyond the stability limit is refused.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Stability {
    /// Refused (the default): the scheme would diverge.
    #[default]
    Enforce,
    /// Accepted, to watch the scheme diverge (`--allow-unstable`).
    AllowUnstable,
}

pub(super) fn out_of_range(key: &str, value: f64, accepted: &str) -> InputError {
    InputError::OutOfRange {
        key: key.to_string(),
        value,
        accepted: accepted.to_string(),
    }
}

pub(super) fn positive(key: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(out_of_range(key, value, "must be a finite number > 0"))
    }
}

pub(super) fn finite(key: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(out_of_range(key, value, "must be a finite number"))
    }
}

/// The smallest h/dx whose support 2h reaches past dx/2, the distance between
/// a virtual particle and its nearest real ones.
pub const MIN_H_OVER_DX: f64 = 0.25;
/// The largest h/dx accepted: 2h = 20 dx already holds 41 neighbours.
pub const MAX_H_OVER_DX: f64 = 10.0;

impl TimeSpec {
    /// Whether `scheme` integrates the source explicitly at every point: the
    /// Taylor scheme with `time.source` = "explicit", or a collocated baseline,
    /// which integrates its sources with its Runge-Kutta stages (`auto` means
    /// explicit there, and `implicit` is refused).
    pub fn explicit_source(&self, scheme: SchemeKind) -> Result<bool, InputError> {
        match (scheme, self.source) {
            (SchemeKind::Taylor, source) => Ok(source == SourceIntegration::Explicit),
            (_, SourceIntegration::Implicit) => Err(InputError::Invalid {
                key: "time.source".into(),
                message: format!(
                    "`implicit`: the {} scheme integrates its sources explicitly; \
                     backward Euler needs `scheme` = \"taylor\"",
                    scheme.name()
                ),
            }),
            _ => Ok(true),
        }
    }

    /// The steps of `dt` to the end time: the first step at or after it, at
    /// most 2^32.
    pub(super) fn steps(&self, dt: f64) -> Result<u64, InputError> {
        positive("time.end", self.end)?;
        let steps = first_step_at_or_after(self.end, dt);
        if steps > u32::MAX as u64 {
            return Err(out_of_range(
                "time.end",
                self.end,
                &format!("needs {steps} steps of {dt:.3e} s: at most 2^32 steps"),
            ));
        }
        Ok(steps)
    }

    /// The key that sets the time step.
    pub(crate) fn key(&self) -> &'static str {
        if self.courant.is_some() {
            "time.courant"
        } else {
            "time.dt"
        }
    }

    /// The time step and the Courant number c dt / dx at spacing `dx` and
    /// wave speed `c`: given as one or the other, within the stability limit
    /// C <= 1 unless `stability` allows more.
    pub(super) fn step(
        &self,
        dx: f64,
        c: f64,
        stability: Stability,
    ) -> Result<(f64, f64), InputError> {
        let (dt, key) = match (self.courant, self.dt) {
            (Some(courant), None) => {
                positive("time.courant", courant)?;
                (courant * dx / c, "time.courant")
            }
            (None, Some(dt)) => {
                positive("time.dt", dt)?;
                (dt, "time.dt")
            }
            _ => {
                return Err(InputError::Invalid {
                    key: "time".into(),
                    message: "give exactly one of `courant` (C = c dt / dx) and `dt` (s)".into(),
                })
            }
        };
        let courant = c * dt / dx;
        if courant > 1.0 + 1e-12 && stability == Stability::Enforce {
            return Err(InputError::Unstable {
                key: key.into(),
                courant,
                dt_max: dx / c,
            });
        }
        Ok((dt, courant))
    }
}

impl Scenario {
    /// Checks every value and derives dx, dt, C and the number of steps. A
    /// Courant number above 1 is refused unless `allow_unstable`.
    pub fn plan(&self, stability: Stability) -> Result<Plan, InputError> {
        self.check_bar_and_kernel()?;
        self.check_material()?;
        let dx = self.bar.length / (self.bar.particles - 1) as f64;
        let (dt, courant, relaxation_rate) = self.time_step(dx, stability)?;
        let steps = self.time.steps(dt)?;
        self.check_initial()?;
        for (key, end) in [("left", &self.left), ("right", &self.right)] {
            if let Some(history) = end.history() {
                check_history(&format!("{key}.history"), history)?;
            }
        }
        self.check_output()?;
        Ok(Plan {
            dx,
            dt,
            courant,
            wave_speed: self.material.wave_speed(),
            steps,
            t_end: steps as f64 * dt,
            courant_limit: 1.0,
            slow_growth: None,
            relaxation_rate,
            residual_relaxation_rate: self.material.at_residual().map_or(0.0, |m| {
                m.relaxation_rate::<1>(2.0 * load_scale(self, self.material.impedance()))
            }),
        })
    }

    fn check_bar_and_kernel(&self) -> Result<(), InputError> {
        positive("bar.length", self.bar.length)?;
        if self.bar.particles < 3 {
            return Err(out_of_range(
                "bar.particles",
                self.bar.particles as f64,
                "must be at least 3 real particles",
            ));
        }
        if self.bar.particles > u32::MAX as usize {
            return Err(out_of_range(
                "bar.particles",
                self.bar.particles as f64,
                "must be below 2^32",
            ));
        }
        let h = self.kernel.h_over_dx;
        if !(h > MIN_H_OVER_DX && h <= MAX_H_OVER_DX) {
            return Err(out_of_range(
                "kernel.h_over_dx",
                h,
                &format!(
                    "must be in ({MIN_H_OVER_DX}, {MAX_H_OVER_DX}]: the support 2h must reach \
                     past dx/2, where the nearest particles of the other set are"
                ),
            ));
        }
        Ok(())
    }

    /// The time step, the Courant number at spacing `dx` and the fastest
    /// relaxation rate of the source: the step given as one or the other,
    /// within the stability limit unless `stability` allows it, and resolving
    /// the fastest viscoplastic relaxation.
    fn time_step(&self, dx: f64, stability: Stability) -> Result<(f64, f64, f64), InputError> {
        let (dt, courant) = self.time.step(dx, self.material.wave_speed(), stability)?;
        let relaxation_rate = self
            .material
            .relaxation_rate::<1>(2.0 * load_scale(self, self.material.impedance()));
        if self.time.explicit_source(self.scheme)? {
            check_relaxation(self.time.key(), dt, relaxation_rate)?;
        }
        Ok((dt, courant, relaxation_rate))
    }

    fn check_output(&self) -> Result<(), InputError> {
        let length = self.bar.length;
        for (k, &x) in self.output.probes.iter().enumerate() {
            if !(x >= 0.0 && x <= length) {
                return Err(out_of_range(
                    &format!("output.probes[{k}]"),
                    x,
                    &format!("must lie on the bar, in [0, {length}] m"),
                ));
            }
        }
        check_snapshots(&self.output.snapshots, self.time.end)
    }

    fn check_material(&self) -> Result<(), InputError> {
        let key = |k: &str| format!("material.{k}");
        positive(&key("density"), self.material.density())?;
        positive(&key("young_modulus"), self.material.young_modulus())?;
        if let Some(nu) = self.material.elastic().poisson_ratio {
            return Err(out_of_range(
                &key("poisson_ratio"),
                nu,
                "a bar is in uniaxial stress, where Poisson's ratio has no effect: remove the key \
                 (it is read for bodies in two dimensions)",
            ));
        }
        check_inelastic("material", &self.material)
    }

    fn check_initial(&self) -> Result<(), InputError> {
        let length = self.bar.length;
        for (k, iv) in self.initial.iter().enumerate() {
            let key = |f: &str| format!("initial[{k}].{f}");
            finite(&key("velocity"), iv.velocity)?;
            finite(&key("stress"), iv.stress)?;
            if !(iv.from >= 0.0 && iv.from < length) {
                return Err(out_of_range(
                    &key("from"),
                    iv.from,
                    &format!("must lie in [0, {length}) m"),
                ));
            }
            if !(iv.to > iv.from && iv.to <= length) {
                return Err(out_of_range(
                    &key("to"),
                    iv.to,
                    &format!("must lie in (from = {}, {length}] m", iv.from),
                ));
            }
            for (m, other) in self.initial.iter().enumerate().take(k) {
                if iv.from < other.to && other.from < iv.to {
                    return Err(InputError::Invalid {
                        key: key("from"),
                        message: format!(
                            "[{}, {}] overlaps initial[{m}] = [{}, {}]; intervals may touch but not overlap",
                            iv.from, iv.to, other.from, other.to
                        ),
                    });
                }
            }
        }
        Ok(())
    }
}

/// Every snapshot time within [0, `end`].
pub(super) fn check_snapshots(snapshots: &[f64], end: f64) -> Result<(), InputError> {
    for (k, &t) in snapshots.iter().enumerate() {
        if !(t >= 0.0 && t <= end) {
            return Err(out_of_range(
                &format!("output.snapshots[{k}]"),
                t,
                &format!("must lie in [0, time.end = {end}] s"),
            ));
        }
    }
    Ok(())
}

pub(crate) fn check_history(key: &str, history: &History) -> Result<(), InputError> {
    match history {
        History::Expression { value } => {
            value
                .check_variables(&["t"])
                .map_err(|message| InputError::Invalid {
                    key: format!("{key}.value"),
                    message,
                })
        }
        History::Constant { value } => finite(&format!("{key}.value"), *value),
        History::Pulse {
            amplitude,
            duration,
        }
        | History::SmoothPulse {
            amplitude,
            duration,
        } => {
            finite(&format!("{key}.amplitude"), *amplitude)?;
            positive(&format!("{key}.duration"), *duration)
        }
        History::Table { times, values } => {
            if times.is_empty() || times.len() != values.len() {
                return Err(InputError::Invalid {
                    key: format!("{key}.values"),
                    message: format!(
                        "`times` has {} entries and `values` {}: give the same number, at least one",
                        times.len(),
                        values.len()
                    ),
                });
            }
            for (k, (&t, &v)) in times.iter().zip(values).enumerate() {
                finite(&format!("{key}.times[{k}]"), t)?;
                finite(&format!("{key}.values[{k}]"), v)?;
                if k > 0 && t <= times[k - 1] {
                    return Err(out_of_range(
                        &format!("{key}.times[{k}]"),
                        t,
                        &format!(
                            "times must increase strictly; the previous is {}",
                            times[k - 1]
                        ),
                    ));
                }
            }
            Ok(())
        }
    }
}

/// Refuses a time step `dt` (set by `key`) longer than the shortest
/// relaxation time 1 / `relaxation_rate` of the source.
pub(crate) fn check_relaxation(key: &str, dt: f64, relaxation_rate: f64) -> Result<(), InputError> {
    if dt * relaxation_rate > 1.0 {
        return Err(InputError::StiffSource {
            key: key.into(),
            dt,
            relaxation: 1.0 / relaxation_rate,
            dt_max: 1.0 / relaxation_rate,
        });
    }
    Ok(())
}

/// The inelastic keys of `material`, each error naming `prefix.key`.
pub(super) fn check_inelastic(prefix: &str, material: &Material) -> Result<(), InputError> {
    let key = |k: &str| format!("{prefix}.{k}");
    let viscoplastic = match material {
        Material::Elastic(_) => return Ok(()),
        Material::Viscoplastic(m) => m,
        Material::ViscoplasticDamage(m) => {
            positive(&key("damage_alpha"), m.damage_alpha)?;
            if !(m.damage_threshold >= 0.0 && m.damage_threshold.is_finite()) {
                return Err(out_of_range(
                    &key("damage_threshold"),
                    m.damage_threshold,
                    "must be a finite number >= 0 (kappa0 of eq. 9)",
                ));
            }
            if !(m.critical_damage > 0.0 && m.critical_damage <= 1.0) {
                return Err(out_of_range(
                    &key("critical_damage"),
                    m.critical_damage,
                    "must lie in (0, 1]",
                ));
            }
            &m.viscoplastic
        }
    };
    let (yield_stress, hardening, fluidity, exponent) = (
        viscoplastic.yield_stress,
        viscoplastic.hardening_modulus,
        viscoplastic.fluidity,
        viscoplastic.exponent,
    );
    positive(&key("yield_stress"), yield_stress)?;
    finite(&key("hardening_modulus"), hardening)?;
    positive(&key("fluidity"), fluidity)?;
    let residual = viscoplastic.residual_yield_stress;
    if !(residual >= 0.0 && residual < yield_stress) {
        return Err(out_of_range(
            &key("residual_yield_stress"),
            residual,
            &format!("must lie in [0, yield_stress = {yield_stress}) Pa"),
        ));
    }
    if !(1.0..=20.0).contains(&exponent) {
        return Err(out_of_range(
            &key("exponent"),
            exponent,
            "must lie in [1, 20]: below 1 the flow function of eq. 4 has an infinite slope at \
             the yield stress, which no explicit scheme integrates",
        ));
    }
    Ok(())
}
