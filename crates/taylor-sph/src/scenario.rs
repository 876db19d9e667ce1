//! The description of a run: bar, kernel, material, time, initial and end
//! conditions, and what to record. These types mirror the scenario file key for
//! key (`docs/scenario.md`); they carry no file format of their own.

use crate::boundary::{Boundary, History};
use crate::initial::Interval;
use crate::material::Material;
use crate::operators::Interpolation;
use crate::scheme::SchemeKind;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Everything that defines a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Optional label.
    #[serde(default)]
    pub name: Option<String>,
    /// The scheme: Taylor-SPH (default) or a classical collocated SPH baseline.
    #[serde(default)]
    pub scheme: SchemeKind,
    pub bar: BarSpec,
    pub kernel: KernelSpec,
    pub material: Material,
    pub time: TimeSpec,
    /// Piecewise-constant initial stress and velocity; zero elsewhere.
    #[serde(default)]
    pub initial: Vec<Interval>,
    /// The end at x = 0.
    pub left: Boundary,
    /// The end at x = L.
    pub right: Boundary,
    #[serde(default)]
    pub output: OutputSpec,
}

/// The bar and its real particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarSpec {
    /// Length L (m).
    pub length: f64,
    /// Number of real particles N >= 3; there are N - 1 virtual particles.
    pub particles: usize,
}

/// The smoothing kernel (cubic B-spline, eq. 25).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KernelSpec {
    /// Smoothing length h in units of the real-particle spacing dx; the support is 2h.
    pub h_over_dx: f64,
    /// Correction of the interpolation: Shepard's (eq. 27-28, the paper's) or linear.
    #[serde(default)]
    pub interpolation: Interpolation,
}

/// The time step and the end of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Courant number C = c dt / dx; exactly one of `courant` and `dt`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub courant: Option<f64>,
    /// Time step (s); exactly one of `courant` and `dt`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// End time (s): the run stops at the first step at or after it.
    pub end: f64,
}

/// What the run records.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Positions (m) whose history is recorded at every step, each snapped to the
    /// nearest real particle.
    #[serde(default)]
    pub probes: Vec<f64>,
    /// Times (s) at which all real particles are recorded, at the first step at or
    /// after each.
    #[serde(default)]
    pub snapshots: Vec<f64>,
}

/// A scenario value that cannot be run, with the key it belongs to.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    /// A number outside the range the physics accepts.
    #[error("`{key}` = {value}: {accepted}")]
    OutOfRange {
        key: String,
        value: f64,
        accepted: String,
    },
    /// Anything else wrong with a key.
    #[error("`{key}`: {message}")]
    Invalid { key: String, message: String },
    /// A Courant number above 1: the scheme diverges (paper, section 4.2).
    #[error(
        "`{key}` gives a Courant number C = {courant:.4} > 1: Taylor-SPH diverges for C > 1 \
         (paper, section 4.2); use `time.courant` <= 1 or `time.dt` <= {dt_max:.6e} s"
    )]
    Unstable {
        key: String,
        courant: f64,
        dt_max: f64,
    },
    /// The viscoplastic source relaxes faster than the time step resolves: the
    /// explicit source term would go unstable.
    #[error(
        "`{key}` gives dt = {dt:.6e} s, longer than the shortest viscoplastic relaxation time \
         {relaxation:.6e} s (fluidity, yield stress and damage of the material): the explicit source \
         would go unstable; use dt <= {dt_max:.6e} s (more particles, a smaller `time.courant`), \
         or a smaller `material.fluidity`"
    )]
    StiffSource {
        key: String,
        dt: f64,
        relaxation: f64,
        dt_max: f64,
    },
    /// The kernel cannot build corrected operators on these particles.
    #[error("`kernel.h_over_dx` = {h_over_dx}: {reason}; use h/dx > 0.25 so that every support reaches a particle of the other set")]
    Operators { h_over_dx: f64, reason: String },
}

impl InputError {
    /// The dotted key of the scenario the error belongs to (`initial[1].to`).
    pub fn key(&self) -> &str {
        match self {
            InputError::OutOfRange { key, .. }
            | InputError::Invalid { key, .. }
            | InputError::Unstable { key, .. }
            | InputError::StiffSource { key, .. } => key,
            InputError::Operators { .. } => "kernel.h_over_dx",
        }
    }
}

/// The numbers derived from a valid scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Plan {
    /// Real-particle spacing (m).
    pub dx: f64,
    /// Time step (s).
    pub dt: f64,
    /// Courant number c dt / dx.
    pub courant: f64,
    /// Elastic wave speed sqrt(E / rho) (m/s).
    pub wave_speed: f64,
    /// Number of steps.
    pub steps: u64,
    /// Time of the last step (s).
    pub t_end: f64,
}

/// What a run holds at least, in bytes ([`Scenario::memory_needed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryNeed {
    /// The bar: [`BAR_BYTES_PER_PARTICLE`] per real particle.
    pub bar: f64,
    /// The probe histories: one sample per probe and step, from step 0.
    pub probes: f64,
    /// The snapshots: one sample per real particle each.
    pub snapshots: f64,
}

impl MemoryNeed {
    /// All parts together.
    pub fn total(&self) -> f64 {
        self.bar + self.probes + self.snapshots
    }
}

/// The bytes per real particle that any bar holds at least: the state at t^n
/// and the one being built for t^{n+1}, each five f64 fields and one flag per
/// particle, and the particle's position. (The stencils, the virtual particles
/// and the scratch come on top: `tsph bench` measures 88-122 bytes in all.)
pub const BAR_BYTES_PER_PARTICLE: f64 = {
    use std::mem::size_of;
    (2 * (5 * size_of::<f64>() + size_of::<bool>()) + size_of::<f64>()) as f64
};

/// Relative tolerance within which a requested time counts as a step time.
const STEP_TOLERANCE: f64 = 1e-9;

/// The first step whose time n dt is at or after t (within round-off).
pub fn first_step_at_or_after(t: f64, dt: f64) -> u64 {
    let r = t / dt;
    let nearest = r.round();
    if (r - nearest).abs() <= STEP_TOLERANCE * nearest.max(1.0) {
        nearest as u64
    } else {
        r.ceil() as u64
    }
}

fn out_of_range(key: &str, value: f64, accepted: &str) -> InputError {
    InputError::OutOfRange {
        key: key.to_string(),
        value,
        accepted: accepted.to_string(),
    }
}

fn positive(key: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(out_of_range(key, value, "must be a finite number > 0"))
    }
}

fn finite(key: &str, value: f64) -> Result<(), InputError> {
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

impl Scenario {
    /// Checks every value and derives dx, dt, C and the number of steps. A
    /// Courant number above 1 is refused unless `allow_unstable`.
    pub fn plan(&self, allow_unstable: bool) -> Result<Plan, InputError> {
        let length = self.bar.length;
        positive("bar.length", length)?;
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
        self.check_material()?;
        let dx = length / (self.bar.particles - 1) as f64;
        let c = self.material.wave_speed();
        let (dt, key) = match (self.time.courant, self.time.dt) {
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
        if courant > 1.0 + 1e-12 && !allow_unstable {
            return Err(InputError::Unstable {
                key: key.into(),
                courant,
                dt_max: dx / c,
            });
        }
        let relaxation_rate = self
            .material
            .relaxation_rate(2.0 * load_scale(self, self.material.impedance()));
        if dt * relaxation_rate > 1.0 {
            return Err(InputError::StiffSource {
                key: key.into(),
                dt,
                relaxation: 1.0 / relaxation_rate,
                dt_max: 1.0 / relaxation_rate,
            });
        }
        positive("time.end", self.time.end)?;
        let steps = first_step_at_or_after(self.time.end, dt);
        if steps > u32::MAX as u64 {
            return Err(out_of_range(
                "time.end",
                self.time.end,
                &format!("needs {steps} steps of {dt:.3e} s: at most 2^32 steps"),
            ));
        }
        self.check_initial()?;
        for (key, end) in [("left", &self.left), ("right", &self.right)] {
            if let Some(history) = end.history() {
                check_history(&format!("{key}.history"), history)?;
            }
        }
        for (k, &x) in self.output.probes.iter().enumerate() {
            if !(x >= 0.0 && x <= length) {
                return Err(out_of_range(
                    &format!("output.probes[{k}]"),
                    x,
                    &format!("must lie on the bar, in [0, {length}] m"),
                ));
            }
        }
        for (k, &t) in self.output.snapshots.iter().enumerate() {
            if !(t >= 0.0 && t <= self.time.end) {
                return Err(out_of_range(
                    &format!("output.snapshots[{k}]"),
                    t,
                    &format!("must lie in [0, time.end = {}] s", self.time.end),
                ));
            }
        }
        Ok(Plan {
            dx,
            dt,
            courant,
            wave_speed: c,
            steps,
            t_end: steps as f64 * dt,
        })
    }

    /// A lower bound on the memory a run of this scenario with `plan` holds at
    /// once, by part: a caller can refuse a run that cannot fit before it
    /// allocates anything.
    pub fn memory_needed(&self, plan: &Plan) -> MemoryNeed {
        let sample = std::mem::size_of::<crate::simulation::Sample>() as f64;
        let n = self.bar.particles as f64;
        MemoryNeed {
            bar: n * BAR_BYTES_PER_PARTICLE,
            probes: (plan.steps + 1) as f64 * self.output.probes.len() as f64 * sample,
            snapshots: self.output.snapshots.len() as f64 * n * sample,
        }
    }

    fn check_material(&self) -> Result<(), InputError> {
        let key = |k: &str| format!("material.{k}");
        positive(&key("density"), self.material.density())?;
        positive(&key("young_modulus"), self.material.young_modulus())?;
        let (yield_stress, hardening, fluidity, exponent) = match &self.material {
            Material::Elastic(_) => return Ok(()),
            Material::Viscoplastic(m) => {
                (m.yield_stress, m.hardening_modulus, m.fluidity, m.exponent)
            }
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
                (m.yield_stress, m.hardening_modulus, m.fluidity, m.exponent)
            }
        };
        positive(&key("yield_stress"), yield_stress)?;
        finite(&key("hardening_modulus"), hardening)?;
        positive(&key("fluidity"), fluidity)?;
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

/// The largest stress the loads can produce, Z |v| or |sigma|, at least 1 Pa.
pub fn load_scale(s: &Scenario, impedance: f64) -> f64 {
    let mut scale: f64 = 1.0;
    for iv in &s.initial {
        scale = scale
            .max(iv.stress.abs())
            .max(impedance * iv.velocity.abs());
    }
    for end in [&s.left, &s.right] {
        if let Some(h) = end.history() {
            let factor = match end.prescribed() {
                crate::boundary::Prescribed::Stress => 1.0,
                crate::boundary::Prescribed::Velocity => impedance,
            };
            scale = scale.max(factor * h.max_abs());
        }
    }
    scale
}

fn check_history(key: &str, history: &History) -> Result<(), InputError> {
    match history {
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
