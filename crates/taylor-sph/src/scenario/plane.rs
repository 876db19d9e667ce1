//! The description of a run of a rectangular body in plane strain (a
//! `[body]` table where a bar has `[bar]`), and the checks of its values,
//! each error naming its dotted key.

use super::validate::{
    check_history, check_inelastic, check_snapshots, finite, out_of_range, positive,
};
use super::{InputError, KernelSpec, Plan, Stability, TimeSpec};
use super::{MAX_H_OVER_DX, MIN_H_OVER_DX};
use crate::boundary::{EdgeBoundary, EdgeCondition};
use crate::dimension::{Dim, Dimension};
use crate::initial::InitialRegion;
use crate::material::{Material, Model, ZoneSpec};
use crate::particles::{Body, Cutout, Lattice, Pinch};
use crate::scheme::SchemeKind;
use serde::{Deserialize, Serialize};

/// Everything that defines a run of a body in plane strain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneScenario {
    /// Optional label.
    #[serde(default)]
    pub name: Option<String>,
    /// The scheme: Taylor-SPH (default) or a classical collocated SPH
    /// baseline on the real particles.
    #[serde(default)]
    pub scheme: SchemeKind,
    /// The rectangle and its particles.
    pub body: BodySpec,
    /// The smoothing kernel; h = `h_over_dx` min(dx, dy).
    pub kernel: KernelSpec,
    /// The material, with `poisson_ratio`.
    pub material: Material,
    /// Zones of the body with other inelastic keys of the material (a weak
    /// zone); a later zone overrides an earlier one where they overlap.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub zone: Vec<ZoneSpec>,
    /// The time step (C = c_p dt / min(dx, dy)) and the end time.
    pub time: TimeSpec,
    /// Initial fields; zero where no entry holds.
    #[serde(default)]
    pub initial: Vec<InitialRegion>,
    /// Conditions on edges and segments of edges; an edge without one is free.
    #[serde(default)]
    pub boundary: Vec<EdgeBoundary>,
    /// What the run records.
    #[serde(default)]
    pub output: PlaneOutputSpec,
}

/// A rectangle [0, Lx] x [0, Ly], its real particles, and the shapes
/// removed from it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Lx, Ly (m).
    pub size: [f64; 2],
    /// Real particles along x and y, nx, ny >= 2: dx = Lx / (nx - 1),
    /// dy = Ly / (ny - 1).
    pub particles: [usize; 2],
    /// Holes and notches: the cells whose centres they hold are removed
    /// ([`Body::lattice`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub remove: Vec<Cutout>,
}

impl BodySpec {
    /// The real particles along the body's shorter side, min(nx, ny), on which
    /// the limit of a body with free corners depends
    /// ([`crate::stability::free_corner_limit`]).
    pub fn shorter_side(&self) -> usize {
        self.particles[0].min(self.particles[1])
    }
}

/// What a run of a body records.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneOutputSpec {
    /// Points (m) whose history is recorded at every step, each snapped to
    /// the nearest real particle.
    #[serde(default)]
    pub probes: Vec<[f64; 2]>,
    /// Times (s) at which all real particles are recorded, at the first step
    /// at or after each.
    #[serde(default)]
    pub snapshots: Vec<f64>,
}

/// The most real particles a body may have.
const MAX_PARTICLES: usize = u32::MAX as usize;

impl PlaneScenario {
    /// The spacings dx, dy (m).
    pub fn spacing(&self) -> [f64; 2] {
        let [lx, ly] = self.body.size;
        let [nx, ny] = self.body.particles;
        [lx / (nx - 1) as f64, ly / (ny - 1) as f64]
    }

    /// The body's particles and its lattice; refused where the cut-outs
    /// leave a particle joined by two diagonal cells only, or no cell at all.
    pub fn lattice(&self) -> Result<(Body<2>, Lattice), InputError> {
        let (body, lattice) = Body::lattice(self.body.size, self.body.particles, &self.body.remove)
            .map_err(|Pinch([x, y])| InputError::Invalid {
                key: "body.remove".into(),
                message: format!(
                    "leaves the particle at ({x}, {y}) m joined to the body by two diagonal \
                     cells only, where no gradient can be taken; move or resize the cut-outs"
                ),
            })?;
        if body.virtual_.is_empty() {
            return Err(InputError::Invalid {
                key: "body.remove".into(),
                message: "removes every cell of the body".into(),
            });
        }
        Ok((body, lattice))
    }

    /// The P-wave speed c_p = sqrt((λ + 2μ) / ρ) (m/s).
    pub fn p_wave_speed(&self) -> f64 {
        let stiffness = self.material.elastic().stiffness::<2>();
        (Dim::<2>::p_wave_modulus(&stiffness) / self.material.density()).sqrt()
    }

    /// Checks every value and derives dx (the smaller spacing), dt, C and the
    /// number of steps. A Courant number above 1 is refused unless
    /// `stability` allows it.
    pub fn plan(&self, stability: Stability) -> Result<Plan, InputError> {
        self.check_body_and_kernel()?;
        self.check_material()?;
        self.check_zones()?;
        let [dx, dy] = self.spacing();
        let spacing = dx.min(dy);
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

    fn check_body_and_kernel(&self) -> Result<(), InputError> {
        for (a, axis) in ["x", "y"].iter().enumerate() {
            positive(&format!("body.size[{a}]"), self.body.size[a])?;
            if self.body.particles[a] < 2 {
                return Err(out_of_range(
                    &format!("body.particles[{a}]"),
                    self.body.particles[a] as f64,
                    &format!("must be at least 2 real particles along {axis}"),
                ));
            }
        }
        let total = self.body.particles[0].saturating_mul(self.body.particles[1]);
        if total > MAX_PARTICLES {
            return Err(out_of_range(
                "body.particles",
                total as f64,
                "nx ny must be below 2^32",
            ));
        }
        self.check_cutouts()?;
        let h = self.kernel.h_over_dx;
        if !(h > MIN_H_OVER_DX && h <= MAX_H_OVER_DX) {
            return Err(out_of_range(
                "kernel.h_over_dx",
                h,
                &format!(
                    "must be in ({MIN_H_OVER_DX}, {MAX_H_OVER_DX}]: the support 2h must reach \
                     past half the diagonal of a cell"
                ),
            ));
        }
        Ok(())
    }

    fn check_cutouts(&self) -> Result<(), InputError> {
        for (k, cut) in self.body.remove.iter().enumerate() {
            self.check_shape(&format!("body.remove[{k}]"), cut)?;
        }
        Ok(())
    }

    /// A rectangle or circle `prefix` of the body: finite, increasing and
    /// meeting the body.
    fn check_shape(&self, prefix: &str, shape: &Cutout) -> Result<(), InputError> {
        let [lx, ly] = self.body.size;
        let key = |f: &str| format!("{prefix}.{f}");
        let (lo, hi) = match shape {
            Cutout::Rectangle { x, y } => {
                for (axis, range) in [("x", x), ("y", y)] {
                    finite(&key(&format!("rectangle.{axis}[0]")), range[0])?;
                    finite(&key(&format!("rectangle.{axis}[1]")), range[1])?;
                    if range[0] >= range[1] {
                        return Err(InputError::Invalid {
                            key: key(&format!("rectangle.{axis}")),
                            message: format!("[{}, {}] must be increasing", range[0], range[1]),
                        });
                    }
                }
                ([x[0], y[0]], [x[1], y[1]])
            }
            Cutout::Circle { centre, radius } => {
                finite(&key("circle.centre[0]"), centre[0])?;
                finite(&key("circle.centre[1]"), centre[1])?;
                positive(&key("circle.radius"), *radius)?;
                (centre.map(|c| c - radius), centre.map(|c| c + radius))
            }
        };
        if hi[0] <= 0.0 || lo[0] >= lx || hi[1] <= 0.0 || lo[1] >= ly {
            return Err(InputError::Invalid {
                key: prefix.into(),
                message: format!("lies outside the body [0, {lx}] x [0, {ly}] m"),
            });
        }
        Ok(())
    }

    /// Each zone: one shape in the body, keys of the body's inelastic model,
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
            let Some(shape) = zone.shape() else {
                return Err(InputError::Invalid {
                    key: prefix,
                    message: "needs exactly one of `rectangle = { x = [x0, x1], y = [y0, y1] }` \
                              and `circle = { centre = [x, y], radius = r }`"
                        .into(),
                });
            };
            self.check_shape(&prefix, &shape)?;
            let material =
                zone.material(&self.material)
                    .map_err(|(name, model)| InputError::Invalid {
                        key: format!("{prefix}.{name}"),
                        message: format!(
                        "is not a key of the body's `{model}` material: a zone gives other values \
                         to the inelastic keys of the body's model (yield_stress, \
                         hardening_modulus, fluidity, exponent, residual_yield_stress and, with damage, damage_alpha, \
                         damage_threshold, critical_damage)"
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
        let Some(nu) = self.material.elastic().poisson_ratio else {
            return Err(InputError::Invalid {
                key: "material".into(),
                message: "a body in plane strain needs `poisson_ratio`, in (-1, 0.5)".into(),
            });
        };
        if !(nu > -1.0 && nu < 0.5) {
            return Err(out_of_range(
                &key("poisson_ratio"),
                nu,
                "must lie in (-1, 0.5): at 0.5 the material is incompressible and c_p infinite",
            ));
        }
        check_inelastic("material", &self.material)
    }

    fn check_initial(&self) -> Result<(), InputError> {
        let [lx, ly] = self.body.size;
        for (k, entry) in self.initial.iter().enumerate() {
            let key = |f: &str| format!("initial[{k}].{f}");
            if let Some(r) = entry.region {
                for (axis, [from, to], length) in [("x", r.x, lx), ("y", r.y, ly)] {
                    finite(&key(&format!("region.{axis}[0]")), from)?;
                    finite(&key(&format!("region.{axis}[1]")), to)?;
                    if !(from < to && to > 0.0 && from < length) {
                        return Err(InputError::Invalid {
                            key: key(&format!("region.{axis}")),
                            message: format!(
                                "[{from}, {to}] must be increasing and overlap the body's [0, {length}] m"
                            ),
                        });
                    }
                }
            }
            for (name, value) in entry.fields() {
                match value {
                    crate::formula::Value::Number(v) => finite(&key(name), *v)?,
                    crate::formula::Value::Formula(f) => {
                        f.check_variables(&["x", "y"])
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
        for (k, b) in self.boundary.iter().enumerate() {
            let length = self.body.size[1 - b.edge.axis()];
            if let Some([from, to]) = b.segment {
                finite(&format!("boundary[{k}].segment[0]"), from)?;
                finite(&format!("boundary[{k}].segment[1]"), to)?;
                if !(from >= 0.0 && from < to && to <= length) {
                    return Err(InputError::Invalid {
                        key: format!("boundary[{k}].segment"),
                        message: format!(
                            "[{from}, {to}] must be increasing and lie on the {} edge, in [0, {length}] m",
                            b.edge.name()
                        ),
                    });
                }
            }
            for (name, history) in b.condition.histories() {
                check_history(&format!("boundary[{k}].{name}"), history)?;
            }
            if let EdgeCondition::Velocity { vx: None, vy: None } = b.condition {
                return Err(InputError::Invalid {
                    key: format!("boundary[{k}]"),
                    message: "a `velocity` boundary needs `vx`, `vy` or both".into(),
                });
            }
        }
        Ok(())
    }

    fn check_output(&self) -> Result<(), InputError> {
        let [lx, ly] = self.body.size;
        for (k, p) in self.output.probes.iter().enumerate() {
            for (a, length) in [lx, ly].into_iter().enumerate() {
                if !(p[a] >= 0.0 && p[a] <= length) {
                    return Err(out_of_range(
                        &format!("output.probes[{k}][{a}]"),
                        p[a],
                        &format!("must lie in the body, in [0, {lx}] x [0, {ly}] m"),
                    ));
                }
            }
        }
        check_snapshots(&self.output.snapshots, self.time.end)
    }
}
