//! The checks of a scenario's values, each error naming its dotted key.

use super::{first_step_at_or_after, InputError, Plan, Scenario, TimeSpec};
use crate::boundary::{traction_key, FaceCondition, History};
use crate::dimension::{Dim, Dimension};
use crate::formula::Value;
use crate::geometry::{Lattice, Pinch, Shape, AXES};
use crate::material::{Material, Model, SourceIntegration};
use crate::particles::Body;
use crate::scheme::SchemeKind;

/// Whether a Courant number beyond the stability limit is refused.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Stability {
    /// Refused (the default): the scheme would diverge.
    #[default]
    Enforce,
    /// Accepted, to watch the scheme diverge (`--allow-unstable`).
    AllowUnstable,
}

pub(crate) fn out_of_range(key: &str, value: f64, accepted: &str) -> InputError {
    InputError::OutOfRange {
        key: key.to_string(),
        value,
        accepted: accepted.to_string(),
    }
}

pub(crate) fn positive(key: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(out_of_range(key, value, "must be a finite number > 0"))
    }
}

pub(crate) fn finite(key: &str, value: f64) -> Result<(), InputError> {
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

impl<const D: usize> Scenario<D>
where
    Dim<D>: Dimension<D>,
{
    /// The spacing along each axis (m).
    pub fn spacing(&self) -> [f64; D] {
        self.body.spacing()
    }

    /// The P-wave speed c_p = sqrt(M / ρ) (m/s), M the P-wave modulus: E in
    /// a bar, λ + 2μ in plane strain.
    pub fn p_wave_speed(&self) -> f64 {
        let stiffness = self.material.elastic().stiffness::<D>();
        (Dim::<D>::p_wave_modulus(&stiffness) / self.material.density()).sqrt()
    }

    /// Checks every value and derives dx (the smallest spacing), dt, C and
    /// the number of steps. A Courant number above 1 is refused unless
    /// `stability` allows it. Errors name their keys as the scenario's file
    /// spelled them.
    pub fn plan(&self, stability: Stability) -> Result<Plan, InputError> {
        self.checked_plan(stability)
            .map_err(|e| e.spelled(&self.spelling))
    }

    /// [`Scenario::plan`], its errors naming the canonical keys.
    pub(crate) fn checked_plan(&self, stability: Stability) -> Result<Plan, InputError> {
        self.check_body_and_kernel()?;
        self.check_material()?;
        self.check_zones()?;
        let spacing = self.spacing().iter().fold(f64::INFINITY, |m, &d| m.min(d));
        let c = self.p_wave_speed();
        let (dt, courant) = self.time.step(spacing, c, stability)?;
        let steps = self.time.steps(dt)?;
        self.check_initial()?;
        self.check_boundary()?;
        self.check_output()?;
        Ok(Plan {
            dx: spacing,
            dt,
            courant,
            wave_speed: c,
            steps,
            t_end: steps as f64 * dt,
            courant_limit: 1.0,
            slow_growth: None,
            relaxation_rate: 0.0,
            residual_relaxation_rate: 0.0,
        })
    }

    /// The body's particles and its lattice; refused where the cut-outs
    /// leave a particle joined by an edge or a corner only, or no cell.
    pub fn lattice(&self) -> Result<(Body<D>, Lattice<D>), InputError> {
        let b = &self.body;
        let (body, lattice) =
            Body::lattice(b.size, b.particles, &b.remove).map_err(|Pinch(p)| {
                let at: Vec<String> = p.iter().map(|x| x.to_string()).collect();
                InputError::Invalid {
                    key: "body.remove".into(),
                    message: format!(
                        "leaves the particle at ({}) m joined to the body by cells that meet at \
                         an edge or a corner only, where no gradient can be taken; move or \
                         resize the cut-outs",
                        at.join(", ")
                    ),
                }
            })?;
        if body.virtual_.is_empty() {
            return Err(InputError::Invalid {
                key: "body.remove".into(),
                message: "removes every cell of the body".into(),
            });
        }
        Ok((body, lattice))
    }

    /// The body [0, Lx] x [0, Ly] m, for messages.
    fn extent(&self) -> String {
        let sides: Vec<String> = self.body.size.iter().map(|l| format!("[0, {l}]")).collect();
        format!("{} m", sides.join(" x "))
    }

    fn check_body_and_kernel(&self) -> Result<(), InputError> {
        for (a, (&size, &count)) in self.body.size.iter().zip(&self.body.particles).enumerate() {
            positive(&format!("body.size[{a}]"), size)?;
            if count < 2 {
                return Err(out_of_range(
                    &format!("body.particles[{a}]"),
                    count as f64,
                    &format!("must be at least 2 real particles along {}", AXES[a]),
                ));
            }
        }
        let total = self
            .body
            .particles
            .iter()
            .fold(1usize, |t, &n| t.saturating_mul(n));
        if total < 3 {
            return Err(out_of_range(
                "body.particles",
                total as f64,
                "must be at least 3 real particles",
            ));
        }
        if total > MAX_PARTICLES {
            return Err(out_of_range(
                "body.particles",
                total as f64,
                "must be below 2^32 real particles",
            ));
        }
        for (k, cut) in self.body.remove.iter().enumerate() {
            self.check_shape(&format!("body.remove[{k}]"), cut)?;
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
        self.check_hourglass()
    }

    /// `kernel.hourglass`: in [0, 1], and only where there is a mode to damp
    /// (a body of the Taylor scheme).
    fn check_hourglass(&self) -> Result<(), InputError> {
        let eps = self.kernel.hourglass;
        if !(0.0..=1.0).contains(&eps) {
            return Err(out_of_range(
                "kernel.hourglass",
                eps,
                "must be in [0, 1]: the fraction of the hourglass velocities taken out per \
                 time a P wave takes to cross a cell",
            ));
        }
        let invalid = |message: &str| InputError::Invalid {
            key: "kernel.hourglass".to_string(),
            message: message.to_string(),
        };
        if eps > 0.0 && D == 1 {
            return Err(invalid(
                "a bar has no hourglass mode (a cell has two particles); leave the key out",
            ));
        }
        if eps > 0.0 && self.scheme != SchemeKind::Taylor {
            return Err(invalid(
                "damps the mode of the Taylor scheme's two particle sets; \
                 use `scheme` = \"taylor\" or leave the key out",
            ));
        }
        Ok(())
    }

    /// A shape `prefix` of the body: finite, increasing and meeting the body.
    fn check_shape(&self, prefix: &str, shape: &Shape<D>) -> Result<(), InputError> {
        let name = shape_key::<D>(shape);
        let key = |f: &str| format!("{prefix}.{name}.{f}");
        match shape {
            Shape::Box(ranges) => {
                for (a, range) in ranges.iter().enumerate() {
                    finite(&key(&format!("{}[0]", AXES[a])), range[0])?;
                    finite(&key(&format!("{}[1]", AXES[a])), range[1])?;
                    if range[0] >= range[1] {
                        return Err(InputError::Invalid {
                            key: key(AXES[a]),
                            message: format!("[{}, {}] must be increasing", range[0], range[1]),
                        });
                    }
                }
            }
            Shape::Ball { centre, radius } | Shape::Cylinder { centre, radius, .. } => {
                for (a, c) in centre.iter().enumerate() {
                    finite(&key(&format!("centre[{a}]")), *c)?;
                }
                positive(&key("radius"), *radius)?;
            }
        }
        let bounds = shape.bounds();
        if (0..D).any(|a| bounds[a][1] <= 0.0 || bounds[a][0] >= self.body.size[a]) {
            return Err(InputError::Invalid {
                key: prefix.into(),
                message: format!("lies outside the body {}", self.extent()),
            });
        }
        Ok(())
    }

    /// Each zone: a shape in the body, keys of the body's inelastic model,
    /// valid values; only the Taylor scheme reads zones.
    fn check_zones(&self) -> Result<(), InputError> {
        if self.zone.is_empty() {
            return Ok(());
        }
        if self.scheme != SchemeKind::Taylor {
            return Err(InputError::Invalid {
                key: "scheme".into(),
                message: "zones of material need the `taylor` scheme; the collocated baselines \
                          read one material"
                    .into(),
            });
        }
        if self.zone.len() > usize::from(u8::MAX) {
            return Err(out_of_range(
                "zone",
                self.zone.len() as f64,
                "at most 255 zones",
            ));
        }
        for (k, zone) in self.zone.iter().enumerate() {
            let prefix = format!("zone[{k}]");
            self.check_shape(&prefix, &zone.shape)?;
            let material = zone
                .values
                .material(&self.material)
                .map_err(|(name, model)| InputError::Invalid {
                    key: format!("{prefix}.{name}"),
                    message: format!(
                        "is not a key of the body's `{model}` material: a zone gives other values \
                         to the inelastic keys of the body's model (yield_stress, \
                         hardening_modulus, fluidity, exponent, residual_yield_stress and, with \
                         damage, damage_alpha, damage_threshold, critical_damage)"
                    ),
                })?;
            if material == self.material {
                return Err(InputError::Invalid {
                    key: prefix,
                    message: "gives the body's own material: set at least one inelastic key to \
                              another value"
                        .into(),
                });
            }
            check_inelastic(&prefix, &material)?;
        }
        Ok(())
    }

    fn check_material(&self) -> Result<(), InputError> {
        let key = |k: &str| format!("material.{k}");
        positive(&key("density"), self.material.density())?;
        positive(&key("young_modulus"), self.material.young_modulus())?;
        let given = self.material.elastic().poisson_ratio;
        match given {
            Some(nu) if D == 1 => {
                return Err(out_of_range(
                    &key("poisson_ratio"),
                    nu,
                    "a bar is in uniaxial stress, where Poisson's ratio has no effect: remove the \
                     key (it is read for bodies in two and three dimensions)",
                ))
            }
            None if D > 1 => {
                return Err(InputError::Invalid {
                    key: "material".into(),
                    message: "a body in plane strain or 3D needs `poisson_ratio`, in (-1, 0.5)"
                        .into(),
                })
            }
            Some(nu) if !(nu > -1.0 && nu < 0.5) => {
                return Err(out_of_range(
                    &key("poisson_ratio"),
                    nu,
                    "must lie in (-1, 0.5): at 0.5 the material is incompressible and c_p \
                     infinite",
                ))
            }
            _ => {}
        }
        check_inelastic("material", &self.material)
    }

    fn check_initial(&self) -> Result<(), InputError> {
        let velocity_keys = ["vx", "vy", "vz"];
        for (k, entry) in self.initial.iter().enumerate() {
            let key = |f: &str| format!("initial[{k}].{f}");
            if let Some(r) = &entry.region {
                for (a, &[from, to]) in r.iter().enumerate() {
                    let length = self.body.size[a];
                    finite(&key(&format!("region.{}[0]", AXES[a])), from)?;
                    finite(&key(&format!("region.{}[1]", AXES[a])), to)?;
                    if !(from < to && to > 0.0 && from < length) {
                        return Err(InputError::Invalid {
                            key: key(&format!("region.{}", AXES[a])),
                            message: format!(
                                "[{from}, {to}] must be increasing and overlap the body's [0, {length}] m"
                            ),
                        });
                    }
                }
            }
            let names = velocity_keys[..D].iter().chain(Dim::<D>::STRESS_KEYS);
            let values = entry.velocity.iter().chain(&entry.stress);
            for (name, value) in names.zip(values) {
                match value {
                    Value::Number(v) => finite(&key(name), *v)?,
                    Value::Formula(f) => {
                        f.check_variables(&AXES[..D])
                            .map_err(|message| InputError::Invalid {
                                key: key(name),
                                message,
                            })?
                    }
                }
            }
        }
        Ok(())
    }

    fn check_boundary(&self) -> Result<(), InputError> {
        let velocity_keys = ["vx", "vy", "vz"];
        for (k, b) in self.boundary.iter().enumerate() {
            let face = b.face;
            if let Some(patch) = &b.patch {
                for a in (0..D).filter(|&a| a != face.axis) {
                    let [from, to] = patch[a];
                    let key = format!("boundary[{k}].patch.{}", AXES[a]);
                    let length = self.body.size[a];
                    finite(&format!("{key}[0]"), from)?;
                    finite(&format!("{key}[1]"), to)?;
                    if !(from >= 0.0 && from < to && to <= length) {
                        return Err(InputError::Invalid {
                            key,
                            message: format!(
                                "[{from}, {to}] must be increasing and lie on the {} face, in [0, {length}] m",
                                face.name()
                            ),
                        });
                    }
                }
            }
            for (d, history) in b.condition.histories() {
                let name = match b.condition {
                    FaceCondition::Velocity(_) => velocity_keys[d].to_string(),
                    _ => traction_key(d, face.axis, D),
                };
                check_history(&format!("boundary[{k}].{name}"), history)?;
            }
            if let FaceCondition::Velocity(v) = &b.condition {
                if v.iter().all(Option::is_none) {
                    return Err(InputError::Invalid {
                        key: format!("boundary[{k}]"),
                        message: format!(
                            "a `velocity` boundary needs at least one of {}",
                            velocity_keys[..D].join(", ")
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    fn check_output(&self) -> Result<(), InputError> {
        for (k, p) in self.output.probes.iter().enumerate() {
            for (a, (&x, &length)) in p.iter().zip(&self.body.size).enumerate() {
                if !(x >= 0.0 && x <= length) {
                    let within = if D == 1 { "on the bar" } else { "in the body" };
                    return Err(out_of_range(
                        &format!("output.probes[{k}][{a}]"),
                        x,
                        &format!("must lie {within}, in {}", self.extent()),
                    ));
                }
            }
        }
        check_snapshots(&self.output.snapshots, self.time.end)
    }
}

/// The scenario key of a shape: `rectangle` and `circle` in 2D, `box`,
/// `sphere` and `cylinder` otherwise.
fn shape_key<const D: usize>(shape: &Shape<D>) -> &'static str {
    match shape {
        Shape::Box(_) if D == 2 => "rectangle",
        Shape::Box(_) => "box",
        Shape::Ball { .. } if D == 2 => "circle",
        Shape::Ball { .. } => "sphere",
        Shape::Cylinder { .. } => "cylinder",
    }
}

/// The most real particles a body may have.
const MAX_PARTICLES: usize = u32::MAX as usize;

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
