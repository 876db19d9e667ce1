//! The keys of a scenario file, as serde reads and writes them
//! ([`ScenarioDoc`]), and how they become the typed [`Scenario`] of their
//! dimension. One form for every dimension (`docs/scenario.md`): `[body]`
//! with `size` and `particles`, `[[boundary]]` entries on faces, `[[initial]]`
//! entries on boxes; and the spellings that read into it: a bar's `[bar]`,
//! `[left]`, `[right]` and intervals (`from`, `to`, `velocity`, `stress`), and
//! a 2D edge's `edge` and `segment`.

use super::spelling::Spelling;
use super::validate::{finite, out_of_range};
use super::{AnyScenario, BodySpec, InputError, KernelSpec, OutputSpec, Scenario, TimeSpec};
use crate::boundary::{traction_key, FaceBoundary, FaceCondition, History};
use crate::dimension::{Dim, Dimension};
use crate::formula::Value;
use crate::geometry::{Face, Shape, AXES};
use crate::initial::{Faces, InitialRegion};
use crate::material::{Material, ZoneSpec};
use crate::scheme::SchemeKind;
use serde::{Deserialize, Deserializer, Serialize};

/// A scenario file's keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioDoc {
    /// Optional label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The scheme.
    #[serde(default)]
    pub scheme: SchemeKind,
    /// A bar: its length and particles (the spelling of `[body]` in 1D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bar: Option<BarDoc>,
    /// The body: the box, its particles and its cut-outs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<BodyDoc>,
    /// The smoothing kernel.
    pub kernel: KernelSpec,
    /// The material.
    pub material: Material,
    /// Zones of material.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub zone: Vec<ZoneDoc>,
    /// The time step and the end time.
    pub time: TimeSpec,
    /// Initial fields.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub initial: Vec<InitialDoc>,
    /// The end of a bar at x = 0 (the spelling of a `left` face's entry).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub left: Option<BarEnd>,
    /// The end of a bar at x = L.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub right: Option<BarEnd>,
    /// Conditions on faces and patches.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub boundary: Vec<BoundaryDoc>,
    /// What the run records.
    #[serde(default)]
    pub output: OutputDoc,
}

/// `[bar]`: a body of one dimension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarDoc {
    /// Length L (m).
    pub length: f64,
    /// Real particles N >= 3; there are N - 1 virtual particles.
    pub particles: usize,
}

/// `[body]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyDoc {
    /// The size along each axis (m); its length sets the dimension.
    pub size: Vec<f64>,
    /// The real particles along each axis.
    pub particles: Vec<usize>,
    /// Cut-outs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub remove: Vec<ShapeDoc>,
}

/// From, to along each axis (m).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangesDoc {
    /// Along x.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<[f64; 2]>,
    /// Along y.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<[f64; 2]>,
    /// Along z.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<[f64; 2]>,
}

/// A ball: a disc in 2D, a sphere in 3D.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallDoc {
    /// Its centre (m).
    pub centre: Vec<f64>,
    /// Its radius (m).
    pub radius: f64,
}

/// A cylinder through the body (3D).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderDoc {
    /// The axis of its line: `x`, `y` or `z`.
    pub axis: String,
    /// A point of its line (m).
    pub centre: Vec<f64>,
    /// Its radius (m).
    pub radius: f64,
}

/// A cut-out (`[[body.remove]]`): one shape.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum ShapeDoc {
    /// A box in 2D.
    Rectangle(RangesDoc),
    /// A disc (2D).
    Circle(BallDoc),
    /// A box.
    Box(RangesDoc),
    /// A ball (3D).
    Sphere(BallDoc),
    /// A cylinder (3D).
    Cylinder(CylinderDoc),
}

/// A `[[zone]]`: one shape and the inelastic keys that take other values.
/// (Unknown keys are refused by the values, which take every key but the
/// shapes': serde's `flatten` cannot deny them here.)
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ZoneDoc {
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rectangle: Option<RangesDoc>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub circle: Option<BallDoc>,
    #[allow(missing_docs)]
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    pub box_: Option<RangesDoc>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sphere: Option<BallDoc>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<CylinderDoc>,
    /// The inelastic keys of the zone.
    #[serde(flatten)]
    pub values: crate::material::ZoneValues,
}

/// An `[[initial]]` entry: a box and fields on it (`region`, `vx`, `sxx`,
/// ...), or a bar's interval (`from`, `to`, `velocity`, `stress`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialDoc {
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region: Option<RangesDoc>,
    /// `inside` (the default) or `mean`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub faces: Option<FacesDoc>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<f64>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<f64>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<f64>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stress: Option<f64>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vx: Option<Value>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vy: Option<Value>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vz: Option<Value>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sxx: Option<Value>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub syy: Option<Value>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub szz: Option<Value>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sxy: Option<Value>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sxz: Option<Value>,
    #[allow(missing_docs)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub syz: Option<Value>,
}

/// What a particle on an initial entry's faces takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FacesDoc {
    /// The entry's values.
    Inside,
    /// The mean of both sides.
    Mean,
}

/// The name of a face.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[allow(missing_docs)]
pub enum FaceName {
    Left,
    Right,
    Bottom,
    Top,
    Back,
    Front,
}

impl FaceName {
    fn name(self) -> &'static str {
        ["left", "right", "bottom", "top", "back", "front"][self as usize]
    }
}

/// A `[[boundary]]` entry. (Unknown keys are refused by the condition, which
/// takes every key but `face`, `edge`, `patch` and `segment`: serde's
/// `flatten` cannot deny them here.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoundaryDoc {
    /// The face.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face: Option<FaceName>,
    /// The face of a body in 2D, as its edges are called.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<FaceName>,
    /// Part of the face: from, to along each axis of its plane (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub patch: Option<RangesDoc>,
    /// Part of an edge in 2D: from, to along it (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segment: Option<[f64; 2]>,
    /// What it prescribes.
    #[serde(flatten)]
    pub condition: ConditionDoc,
}

/// What a face prescribes (the key `type`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
#[allow(missing_docs)]
pub enum ConditionDoc {
    // Empty struct variants, not unit ones: serde then refuses a key they do
    // not take (`vx` under a free face).
    Free {},
    Fixed {},
    Roller {},
    Velocity {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        vx: Option<History>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        vy: Option<History>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        vz: Option<History>,
    },
    Traction {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        normal: Option<History>,
        /// The shear stress of a 2D edge.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        shear: Option<History>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        shear_x: Option<History>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        shear_y: Option<History>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        shear_z: Option<History>,
    },
}

/// The condition at one end of a bar (scenario keys `[left]` and `[right]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum BarEnd {
    /// A free end: stress 0. (Braced, so that `deny_unknown_fields` refuses
    /// a key that only a loaded end has, as it would be silently ignored.)
    Free {},
    /// A fixed end: velocity 0.
    Fixed {},
    /// Prescribed velocity (m/s).
    Velocity {
        /// The velocity as a function of time.
        history: History,
    },
    /// Prescribed stress (Pa, tension positive).
    Stress {
        /// The stress as a function of time.
        history: History,
    },
}

/// `[output]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputDoc {
    /// The probes: points, or numbers x on a bar.
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// The snapshot times (s).
    #[serde(default)]
    pub snapshots: Vec<f64>,
}

/// A probe: a point, or a number x on a bar.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Probe {
    /// x (m) on a bar.
    X(f64),
    /// A point (m).
    Point(Vec<f64>),
}

impl<'de> Deserialize<'de> for Probe {
    fn deserialize<De: Deserializer<'de>>(deserializer: De) -> Result<Self, De::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Probe;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a point [x, y] (m), or a number x on a bar")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Probe, E> {
                Ok(Probe::X(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Probe, E> {
                Ok(Probe::X(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Probe, E> {
                Ok(Probe::X(v as f64))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Probe, A::Error> {
                let mut point = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    point.push(x);
                }
                Ok(Probe::Point(point))
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

/// An error at `key`.
fn invalid(key: impl Into<String>, message: impl Into<String>) -> InputError {
    InputError::Invalid {
        key: key.into(),
        message: message.into(),
    }
}

/// The names of the axes of `d` dimensions, for messages: "x, y".
fn axes(d: usize) -> String {
    AXES[..d].join(", ")
}

impl TryFrom<ScenarioDoc> for AnyScenario {
    type Error = InputError;

    /// The scenario of the dimension its body gives (the length of
    /// `body.size`; 1 for a `[bar]`), every spelling read into the one form.
    fn try_from(doc: ScenarioDoc) -> Result<Self, InputError> {
        let mut spelling = Spelling::default();
        let (size, particles) = match (&doc.bar, &doc.body) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "bar",
                    "a scenario has a `[body]` or, for a bar, `[bar]`: not both",
                ))
            }
            (None, None) => {
                return Err(invalid(
                    "body",
                    "missing: give `[body]` with `size` and `particles` (one entry per axis), \
                     or, for a bar, `[bar]` with `length` and `particles`",
                ))
            }
            (Some(bar), None) => {
                spelling.note("body.size[0]", "bar.length");
                spelling.note("body.size", "bar.length");
                spelling.note("body.particles", "bar.particles");
                spelling.note("body.particles[0]", "bar.particles");
                (vec![bar.length], vec![bar.particles])
            }
            (None, Some(body)) => (body.size.clone(), body.particles.clone()),
        };
        if particles.len() != size.len() {
            return Err(invalid(
                "body.particles",
                format!(
                    "has {} entries and `body.size` {}: give one count of particles per axis of the body",
                    particles.len(),
                    size.len()
                ),
            ));
        }
        match size.len() {
            1 => typed::<1>(doc, [size[0]], [particles[0]], spelling).map(AnyScenario::One),
            2 => typed::<2>(
                doc,
                [size[0], size[1]],
                [particles[0], particles[1]],
                spelling,
            )
            .map(AnyScenario::Two),
            n => Err(invalid(
                "body.size",
                format!(
                    "has {n} entries: a body of 1 (a bar) or 2 dimensions (plane strain) has one \
                     size per axis"
                ),
            )),
        }
    }
}

/// The typed scenario of D dimensions of `doc`.
fn typed<const D: usize>(
    doc: ScenarioDoc,
    size: [f64; D],
    particles: [usize; D],
    mut spelling: Spelling,
) -> Result<Scenario<D>, InputError>
where
    Dim<D>: Dimension<D>,
{
    let remove = match &doc.body {
        Some(body) => body
            .remove
            .iter()
            .enumerate()
            .map(|(k, s)| shape::<D>(&format!("body.remove[{k}]"), s))
            .collect::<Result<_, _>>()?,
        None => Vec::new(),
    };
    let zone = doc
        .zone
        .iter()
        .enumerate()
        .map(|(k, z)| zone::<D>(k, z))
        .collect::<Result<_, _>>()?;
    let initial = initial::<D>(&doc.initial, size)?;
    let boundary = boundary::<D>(&doc, size, &mut spelling)?;
    let probes = doc
        .output
        .probes
        .iter()
        .enumerate()
        .map(|(k, p)| probe::<D>(k, p, &mut spelling))
        .collect::<Result<_, _>>()?;
    Ok(Scenario {
        name: doc.name,
        scheme: doc.scheme,
        body: BodySpec {
            size,
            particles,
            remove,
        },
        kernel: doc.kernel,
        material: doc.material,
        zone,
        time: doc.time,
        initial,
        boundary,
        output: OutputSpec {
            probes,
            snapshots: doc.output.snapshots,
        },
        spelling,
    })
}

/// The ranges of `given` along the axes of D dimensions, each defaulting to
/// `whole`; refused beyond D, naming `key.z`.
fn ranges<const D: usize>(
    key: &str,
    given: &RangesDoc,
    whole: impl Fn(usize) -> Option<[f64; 2]>,
) -> Result<[Option<[f64; 2]>; D], InputError> {
    let all = [given.x, given.y, given.z];
    if let Some(a) = (D..3).find(|&a| all[a].is_some()) {
        return Err(invalid(
            format!("{key}.{}", AXES[a]),
            format!(
                "a body of {D} dimension{} has the axes {}",
                if D == 1 { "" } else { "s" },
                axes(D)
            ),
        ));
    }
    Ok(std::array::from_fn(|a| all[a].or_else(|| whole(a))))
}

/// A ball's or a cylinder's centre of D coordinates.
fn centre<const D: usize>(key: &str, given: &[f64]) -> Result<[f64; D], InputError> {
    <[f64; D]>::try_from(given).map_err(|_| {
        invalid(
            format!("{key}.centre"),
            format!("has {} coordinates: give {D} ({})", given.len(), axes(D)),
        )
    })
}

/// The shape `given` at `key` in D dimensions.
fn shape<const D: usize>(key: &str, given: &ShapeDoc) -> Result<Shape<D>, InputError> {
    let only = |name: &str, d: usize, instead: &str| {
        if D == d {
            Ok(())
        } else {
            Err(invalid(
                format!("{key}.{name}"),
                format!("a {name} is a shape of bodies in {d}D; a body of {D} dimensions takes {instead}"),
            ))
        }
    };
    let boxed = |name: &str, r: &RangesDoc| {
        let given = ranges::<D>(&format!("{key}.{name}"), r, |_| None)?;
        let mut out = [[0.0; 2]; D];
        for a in 0..D {
            out[a] = given[a].ok_or_else(|| {
                invalid(
                    format!("{key}.{name}"),
                    format!(
                        "needs `{}`: from, to along each axis ({})",
                        AXES[a],
                        axes(D)
                    ),
                )
            })?;
        }
        Ok(Shape::Box(out))
    };
    let others = if D == 3 {
        "`box`, `sphere` or `cylinder`"
    } else {
        "`rectangle` or `circle`"
    };
    match given {
        ShapeDoc::Rectangle(r) => only("rectangle", 2, others).and_then(|_| boxed("rectangle", r)),
        ShapeDoc::Box(r) => boxed("box", r),
        ShapeDoc::Circle(b) => {
            only("circle", 2, others)?;
            Ok(Shape::Ball {
                centre: centre(&format!("{key}.circle"), &b.centre)?,
                radius: b.radius,
            })
        }
        ShapeDoc::Sphere(b) => {
            only("sphere", 3, others)?;
            Ok(Shape::Ball {
                centre: centre(&format!("{key}.sphere"), &b.centre)?,
                radius: b.radius,
            })
        }
        ShapeDoc::Cylinder(c) => {
            only("cylinder", 3, others)?;
            let axis = AXES[..D].iter().position(|&a| a == c.axis).ok_or_else(|| {
                invalid(
                    format!("{key}.cylinder.axis"),
                    format!("`{}`: give one of {}", c.axis, axes(D)),
                )
            })?;
            Ok(Shape::Cylinder {
                axis,
                centre: centre(&format!("{key}.cylinder"), &c.centre)?,
                radius: c.radius,
            })
        }
    }
}

/// Zone `k`.
fn zone<const D: usize>(k: usize, z: &ZoneDoc) -> Result<ZoneSpec<D>, InputError> {
    let key = format!("zone[{k}]");
    let shapes: Vec<ShapeDoc> = [
        z.rectangle.map(ShapeDoc::Rectangle),
        z.circle.clone().map(ShapeDoc::Circle),
        z.box_.map(ShapeDoc::Box),
        z.sphere.clone().map(ShapeDoc::Sphere),
        z.cylinder.clone().map(ShapeDoc::Cylinder),
    ]
    .into_iter()
    .flatten()
    .collect();
    let [one] = &shapes[..] else {
        return Err(invalid(
            key,
            "needs exactly one shape: `rectangle = { x = [x0, x1], y = [y0, y1] }` or \
             `circle = { centre = [x, y], radius = r }` in 2D, `box`, `sphere` or `cylinder` in 3D",
        ));
    };
    Ok(ZoneSpec {
        shape: shape::<D>(&key, one)?,
        values: z.values.clone(),
    })
}

/// The initial entries: a bar's intervals (checked here, with their own
/// keys), or boxes with fields.
fn initial<const D: usize>(
    entries: &[InitialDoc],
    size: [f64; D],
) -> Result<Vec<InitialRegion<D>>, InputError>
where
    Dim<D>: Dimension<D>,
{
    let mut out = Vec::with_capacity(entries.len());
    for (k, e) in entries.iter().enumerate() {
        let key = |f: &str| format!("initial[{k}].{f}");
        let interval = [e.from, e.to, e.velocity, e.stress]
            .iter()
            .any(Option::is_some);
        if interval {
            out.push(interval_entry::<D>(k, e, size, &entries[..k])?);
            continue;
        }
        let region = match &e.region {
            Some(r) => {
                let given = ranges::<D>(&key("region"), r, |a| Some([0.0, size[a]]))?;
                Some(given.map(|r| r.expect("defaulted")))
            }
            None => None,
        };
        let fields: [(&str, &Option<Value>); 9] = [
            ("vx", &e.vx),
            ("vy", &e.vy),
            ("vz", &e.vz),
            ("sxx", &e.sxx),
            ("syy", &e.syy),
            ("szz", &e.szz),
            ("sxy", &e.sxy),
            ("sxz", &e.sxz),
            ("syz", &e.syz),
        ];
        let velocity_keys = ["vx", "vy", "vz"];
        let allowed: Vec<&str> = velocity_keys[..D]
            .iter()
            .chain(Dim::<D>::STRESS_KEYS)
            .copied()
            .collect();
        if let Some((name, _)) = fields
            .iter()
            .find(|(n, v)| v.is_some() && !allowed.contains(n))
        {
            return Err(invalid(
                key(name),
                format!(
                    "is not a field of a body of {D} dimension{}: its fields are {}",
                    if D == 1 { "" } else { "s" },
                    allowed.join(", ")
                ),
            ));
        }
        let value = |name: &str| {
            fields
                .iter()
                .find(|(n, _)| *n == name)
                .and_then(|(_, v)| (*v).clone())
                .unwrap_or_default()
        };
        out.push(InitialRegion {
            region,
            faces: match e.faces {
                Some(FacesDoc::Mean) => Faces::Mean,
                _ => Faces::Inside,
            },
            velocity: std::array::from_fn(|a| value(velocity_keys[a])),
            stress: Dim::<D>::STRESS_KEYS.iter().map(|n| value(n)).collect(),
        });
    }
    Ok(out)
}

/// A bar's interval `k`: from, to, velocity and stress, checked as a bar's
/// (in the bar, touching the intervals `before` but not overlapping them),
/// with its faces the mean of both sides.
fn interval_entry<const D: usize>(
    k: usize,
    e: &InitialDoc,
    size: [f64; D],
    before: &[InitialDoc],
) -> Result<InitialRegion<D>, InputError>
where
    Dim<D>: Dimension<D>,
{
    let key = |f: &str| format!("initial[{k}].{f}");
    if D != 1 {
        return Err(invalid(
            key("from"),
            "`from`, `to`, `velocity` and `stress` give an interval of a bar; a body's entry \
             gives `region = { x = [x0, x1], y = [y0, y1] }` and its fields (vx, sxx, ...)",
        ));
    }
    if let Some(name) = [
        ("region", e.region.is_some()),
        ("vx", e.vx.is_some()),
        ("sxx", e.sxx.is_some()),
    ]
    .iter()
    .find_map(|(n, given)| given.then_some(*n))
    {
        return Err(invalid(
            key(name),
            "an interval of a bar gives `from`, `to`, `velocity` and `stress`; give those, or \
             `region` with `vx` and `sxx`, not both",
        ));
    }
    let length = size[0];
    let (velocity, stress) = (e.velocity.unwrap_or(0.0), e.stress.unwrap_or(0.0));
    finite(&key("velocity"), velocity)?;
    finite(&key("stress"), stress)?;
    let from = e.from.ok_or_else(|| {
        invalid(
            key("from"),
            "missing: an interval needs `from` and `to` (m)",
        )
    })?;
    let to =
        e.to.ok_or_else(|| invalid(key("to"), "missing: an interval needs `from` and `to` (m)"))?;
    if !(from >= 0.0 && from < length) {
        return Err(out_of_range(
            &key("from"),
            from,
            &format!("must lie in [0, {length}) m"),
        ));
    }
    if !(to > from && to <= length) {
        return Err(out_of_range(
            &key("to"),
            to,
            &format!("must lie in (from = {from}, {length}] m"),
        ));
    }
    for (m, other) in before.iter().enumerate() {
        let (Some(a), Some(b)) = (other.from, other.to) else {
            continue;
        };
        if from < b && a < to {
            return Err(invalid(
                key("from"),
                format!(
                    "[{from}, {to}] overlaps initial[{m}] = [{a}, {b}]; intervals may touch but not overlap"
                ),
            ));
        }
    }
    let mut region = InitialRegion::zero(Dim::<D>::STRESS.len());
    region.region = Some([[from, to]; D]);
    region.faces = Faces::Mean;
    region.velocity[0] = Value::Number(velocity);
    region.stress[0] = Value::Number(stress);
    Ok(region)
}

/// The boundary entries: a bar's `left` and `right` first, then the
/// `[[boundary]]` entries.
fn boundary<const D: usize>(
    doc: &ScenarioDoc,
    size: [f64; D],
    spelling: &mut Spelling,
) -> Result<Vec<FaceBoundary<D>>, InputError> {
    let mut out = Vec::new();
    for (name, end) in [("left", &doc.left), ("right", &doc.right)] {
        let Some(end) = end else { continue };
        let face = Face::named(name, D).expect("every body has a left and a right");
        let k = out.len();
        if D != 1 {
            return Err(invalid(
                name,
                format!(
                    "`[{name}]` gives the end of a bar; a body's faces take `[[boundary]]` \
                     entries with `face = \"{name}\"`"
                ),
            ));
        }
        spelling.note(format!("boundary[{k}]"), name);
        let mut history = |h: &History, component: &str| {
            spelling.note(
                format!("boundary[{k}].{component}"),
                format!("{name}.history"),
            );
            let mut given: [Option<History>; D] = std::array::from_fn(|_| None);
            given[0] = Some(h.clone());
            given
        };
        let condition = match end {
            BarEnd::Free {} => FaceCondition::Free,
            BarEnd::Fixed {} => FaceCondition::Fixed,
            BarEnd::Velocity { history: h } => FaceCondition::Velocity(history(h, "vx")),
            BarEnd::Stress { history: h } => FaceCondition::Traction(history(h, "normal")),
        };
        out.push(FaceBoundary {
            face,
            patch: None,
            condition,
        });
    }
    let shift = out.len();
    for (k, b) in doc.boundary.iter().enumerate() {
        let key = format!("boundary[{k}]");
        if shift > 0 {
            spelling.note(format!("boundary[{}]", k + shift), key.clone());
        }
        out.push(face_entry::<D>(&key, b, size, spelling, k + shift)?);
    }
    Ok(out)
}

/// The `[[boundary]]` entry `b` at `key`, canonical index `index`.
fn face_entry<const D: usize>(
    key: &str,
    b: &BoundaryDoc,
    size: [f64; D],
    spelling: &mut Spelling,
    index: usize,
) -> Result<FaceBoundary<D>, InputError> {
    let canonical = format!("boundary[{index}]");
    let named = match (b.face, b.edge) {
        (Some(_), Some(_)) => {
            return Err(invalid(
                format!("{key}.edge"),
                "give `face` or `edge`, not both",
            ))
        }
        (None, None) => {
            return Err(invalid(
                key,
                format!("missing `face`: one of {}", Face::names(D).join(", ")),
            ))
        }
        (Some(f), None) => f,
        (None, Some(_)) if D != 2 => {
            return Err(invalid(
                format!("{key}.edge"),
                "`edge` names the side of a body in 2D; give `face`",
            ))
        }
        (None, Some(e)) => {
            spelling.note(format!("{canonical}.face"), format!("{key}.edge"));
            e
        }
    };
    let field = if b.face.is_some() { "face" } else { "edge" };
    let face = Face::named(named.name(), D).ok_or_else(|| {
        invalid(
            format!("{key}.{field}"),
            format!(
                "`{}` is not a face of a body of {D} dimension{}: its faces are {}",
                named.name(),
                if D == 1 { "" } else { "s" },
                Face::names(D).join(", ")
            ),
        )
    })?;
    let patch = match (&b.patch, b.segment) {
        (Some(_), Some(_)) => {
            return Err(invalid(
                format!("{key}.segment"),
                "give `patch` or `segment`, not both",
            ))
        }
        (Some(p), None) => {
            let given = ranges::<D>(&format!("{key}.patch"), p, |_| None)?;
            if let Some(a) = given
                .iter()
                .position(Option::is_some)
                .filter(|&a| a == face.axis)
            {
                return Err(invalid(
                    format!("{key}.patch.{}", AXES[a]),
                    format!(
                        "the {} face lies across {}: a patch gives ranges along the face ({})",
                        face.name(),
                        AXES[a],
                        (0..D)
                            .filter(|&b| b != face.axis)
                            .map(|b| AXES[b])
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
            Some(given)
        }
        (None, Some(segment)) if D == 2 => {
            let along = 1 - face.axis;
            spelling.note(
                format!("{canonical}.patch.{}", AXES[along]),
                format!("{key}.segment"),
            );
            Some(std::array::from_fn(|a| (a == along).then_some(segment)))
        }
        (None, Some(_)) => return Err(invalid(
            format!("{key}.segment"),
            "`segment` is part of an edge in 2D; give `patch = { x = [..], y = [..], z = [..] }`",
        )),
        (None, None) => None,
    };
    let patch = patch.map(|given: [Option<[f64; 2]>; D]| {
        std::array::from_fn(|a| given[a].unwrap_or([0.0, size[a]]))
    });
    let condition = condition::<D>(key, &b.condition, face)?;
    Ok(FaceBoundary {
        face,
        patch,
        condition,
    })
}

/// The condition of an entry on `face`, its components by direction.
fn condition<const D: usize>(
    key: &str,
    given: &ConditionDoc,
    face: Face,
) -> Result<FaceCondition<D>, InputError> {
    let components = |named: &[(&str, &Option<History>)],
                      direction: &dyn Fn(&str) -> Option<usize>| {
        let mut out: [Option<History>; D] = std::array::from_fn(|_| None);
        for &(name, h) in named {
            let Some(h) = h else { continue };
            let d = direction(name).ok_or_else(|| {
                invalid(
                    format!("{key}.{name}"),
                    format!(
                        "is not a component on the {} face of a body of {D} dimension{}",
                        face.name(),
                        if D == 1 { "" } else { "s" }
                    ),
                )
            })?;
            if out[d].is_some() {
                return Err(invalid(
                    format!("{key}.{name}"),
                    "gives a component given already",
                ));
            }
            out[d] = Some(h.clone());
        }
        Ok(out)
    };
    Ok(match given {
        ConditionDoc::Free {} => FaceCondition::Free,
        ConditionDoc::Fixed {} => FaceCondition::Fixed,
        ConditionDoc::Roller {} => FaceCondition::Roller,
        ConditionDoc::Velocity { vx, vy, vz } => {
            let axis_of = |name: &str| ["vx", "vy", "vz"][..D].iter().position(|&n| n == name);
            FaceCondition::Velocity(components(&[("vx", vx), ("vy", vy), ("vz", vz)], &axis_of)?)
        }
        ConditionDoc::Traction {
            normal,
            shear,
            shear_x,
            shear_y,
            shear_z,
        } => {
            let direction = |name: &str| {
                (0..D).find(|&d| {
                    traction_key(d, face.axis, D) == name
                        || (d != face.axis && name == format!("shear_{}", AXES[d]))
                })
            };
            let named = [
                ("normal", normal),
                ("shear", shear),
                ("shear_x", shear_x),
                ("shear_y", shear_y),
                ("shear_z", shear_z),
            ];
            FaceCondition::Traction(components(&named, &direction)?)
        }
    })
}

/// Probe `k` as a point of D dimensions.
fn probe<const D: usize>(
    k: usize,
    given: &Probe,
    spelling: &mut Spelling,
) -> Result<[f64; D], InputError> {
    let key = format!("output.probes[{k}]");
    match given {
        Probe::X(x) if D == 1 => {
            spelling.note(format!("{key}[0]"), key);
            Ok([*x; D])
        }
        Probe::X(_) => Err(invalid(
            key,
            format!("give a point of {D} coordinates [{}] (m)", axes(D)),
        )),
        Probe::Point(p) => <[f64; D]>::try_from(&p[..]).map_err(|_| {
            invalid(
                key,
                format!("has {} coordinates: give {D} [{}] (m)", p.len(), axes(D)),
            )
        }),
    }
}

impl<const D: usize> From<&Scenario<D>> for ScenarioDoc
where
    Dim<D>: Dimension<D>,
{
    /// The scenario in the one form of every dimension (a bar's probes as
    /// numbers).
    fn from(s: &Scenario<D>) -> Self {
        let ranges = |r: &[[f64; 2]; D], skip: Option<usize>| {
            let at = |a: usize| (a < D && Some(a) != skip).then(|| r[a]);
            RangesDoc {
                x: at(0),
                y: at(1),
                z: at(2),
            }
        };
        let shape = |shape: &Shape<D>| match shape {
            Shape::Box(r) if D == 2 => ShapeDoc::Rectangle(ranges(r, None)),
            Shape::Box(r) => ShapeDoc::Box(ranges(r, None)),
            Shape::Ball { centre, radius } => {
                let ball = BallDoc {
                    centre: centre.to_vec(),
                    radius: *radius,
                };
                if D == 3 {
                    ShapeDoc::Sphere(ball)
                } else {
                    ShapeDoc::Circle(ball)
                }
            }
            Shape::Cylinder {
                axis,
                centre,
                radius,
            } => ShapeDoc::Cylinder(CylinderDoc {
                axis: AXES[*axis].into(),
                centre: centre.to_vec(),
                radius: *radius,
            }),
        };
        let zone = s
            .zone
            .iter()
            .map(|z| {
                let mut doc = ZoneDoc {
                    values: z.values.clone(),
                    ..Default::default()
                };
                match shape(&z.shape) {
                    ShapeDoc::Rectangle(r) => doc.rectangle = Some(r),
                    ShapeDoc::Circle(b) => doc.circle = Some(b),
                    ShapeDoc::Box(r) => doc.box_ = Some(r),
                    ShapeDoc::Sphere(b) => doc.sphere = Some(b),
                    ShapeDoc::Cylinder(c) => doc.cylinder = Some(c),
                }
                doc
            })
            .collect();
        let initial = s
            .initial
            .iter()
            .map(|e| {
                let given = |v: &Value| (*v != Value::default()).then(|| v.clone());
                let mut doc = InitialDoc {
                    region: e.region.as_ref().map(|r| ranges(r, None)),
                    faces: (e.faces == Faces::Mean).then_some(FacesDoc::Mean),
                    ..Default::default()
                };
                let velocity = [&mut doc.vx, &mut doc.vy, &mut doc.vz];
                for (slot, v) in velocity.into_iter().zip(&e.velocity) {
                    *slot = given(v);
                }
                for (name, v) in Dim::<D>::STRESS_KEYS.iter().zip(&e.stress) {
                    let slot = match *name {
                        "sxx" => &mut doc.sxx,
                        "syy" => &mut doc.syy,
                        "szz" => &mut doc.szz,
                        "sxy" => &mut doc.sxy,
                        "sxz" => &mut doc.sxz,
                        _ => &mut doc.syz,
                    };
                    *slot = given(v);
                }
                doc
            })
            .collect();
        let boundary = s
            .boundary
            .iter()
            .map(|b| {
                let at = |given: &[Option<History>; D], d: usize| given.get(d).cloned().flatten();
                let condition = match &b.condition {
                    FaceCondition::Free => ConditionDoc::Free {},
                    FaceCondition::Fixed => ConditionDoc::Fixed {},
                    FaceCondition::Roller => ConditionDoc::Roller {},
                    FaceCondition::Velocity(v) => ConditionDoc::Velocity {
                        vx: at(v, 0),
                        vy: at(v, 1),
                        vz: at(v, 2),
                    },
                    FaceCondition::Traction(t) => {
                        let named = |name: &str| {
                            (0..D)
                                .find(|&d| traction_key(d, b.face.axis, D) == name)
                                .and_then(|d| at(t, d))
                        };
                        ConditionDoc::Traction {
                            normal: named("normal"),
                            shear: named("shear"),
                            shear_x: named("shear_x"),
                            shear_y: named("shear_y"),
                            shear_z: named("shear_z"),
                        }
                    }
                };
                BoundaryDoc {
                    face: Some(FACE_NAMES[2 * b.face.axis + b.face.side as usize]),
                    edge: None,
                    patch: b.patch.as_ref().map(|p| ranges(p, Some(b.face.axis))),
                    segment: None,
                    condition,
                }
            })
            .collect();
        let probes = s
            .output
            .probes
            .iter()
            .map(|p| {
                if D == 1 {
                    Probe::X(p[0])
                } else {
                    Probe::Point(p.to_vec())
                }
            })
            .collect();
        ScenarioDoc {
            name: s.name.clone(),
            scheme: s.scheme,
            bar: None,
            body: Some(BodyDoc {
                size: s.body.size.to_vec(),
                particles: s.body.particles.to_vec(),
                remove: s.body.remove.iter().map(shape).collect(),
            }),
            kernel: s.kernel.clone(),
            material: s.material.clone(),
            zone,
            time: s.time.clone(),
            initial,
            left: None,
            right: None,
            boundary,
            output: OutputDoc {
                probes,
                snapshots: s.output.snapshots.clone(),
            },
        }
    }
}

/// The face names in the order of [`Face::all`].
const FACE_NAMES: [FaceName; 6] = [
    FaceName::Left,
    FaceName::Right,
    FaceName::Bottom,
    FaceName::Top,
    FaceName::Back,
    FaceName::Front,
];

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<AnyScenario, InputError> {
        let doc: ScenarioDoc = toml::from_str(text).expect("parses");
        AnyScenario::try_from(doc)
    }

    const COMMON: &str = "[kernel]\nh_over_dx = 0.6\n[material]\nmodel = \"elastic\"\n\
                          density = 1.0\nyoung_modulus = 1.0\n[time]\ncourant = 1.0\nend = 1.0\n";

    #[test]
    fn a_bar_reads_into_a_body_of_one_dimension_with_its_spelling() {
        let text = format!(
            "[bar]\nlength = 2.0\nparticles = 21\n{COMMON}[left]\ntype = \"velocity\"\n\
             history = {{ shape = \"constant\", value = 1.0 }}\n[[initial]]\nfrom = 0.5\nto = 1.0\n\
             stress = 3.0\n[output]\nprobes = [1.0]\n"
        );
        let AnyScenario::One(s) = read(&text).unwrap() else {
            panic!("a bar")
        };
        assert_eq!((s.body.size, s.body.particles), ([2.0], [21]));
        assert_eq!(s.boundary[0].face.name(), "left");
        assert_eq!(s.initial[0].faces, Faces::Mean);
        assert_eq!(s.output.probes, [[1.0]]);
        assert_eq!(s.spelling.key("boundary[0].vx.value"), "left.history.value");
        assert_eq!(s.spelling.key("body.particles"), "bar.particles");
        assert_eq!(s.spelling.key("output.probes[0][0]"), "output.probes[0]");
    }

    #[test]
    fn a_body_whose_particles_do_not_match_its_size_is_refused() {
        let text = format!("[body]\nsize = [1.0, 0.1]\nparticles = [101, 11, 5]\n{COMMON}");
        let err = read(&text).unwrap_err();
        assert_eq!(err.key(), "body.particles");
        assert!(err.to_string().contains("3 entries"), "{err}");
    }

    #[test]
    fn keys_of_other_dimensions_are_refused_naming_the_key() {
        let body = format!("[body]\nsize = [1.0, 0.1]\nparticles = [11, 3]\n{COMMON}");
        let cases = [
            ("[[initial]]\nvz = 1.0\n", "initial[0].vz"),
            ("[[initial]]\nregion = { z = [0, 1] }\n", "initial[0].region.z"),
            ("[[boundary]]\nface = \"front\"\ntype = \"fixed\"\n", "boundary[0].face"),
            ("[[boundary]]\nedge = \"top\"\ntype = \"velocity\"\nvz = { shape = \"constant\", value = 1 }\n", "boundary[0].vz"),
            ("[[boundary]]\nedge = \"top\"\ntype = \"traction\"\nshear_z = { shape = \"constant\", value = 1 }\n", "boundary[0].shear_z"),
            ("[[zone]]\nsphere = { centre = [0, 0, 0], radius = 1 }\nyield_stress = 1.0\n", "zone[0].sphere"),
            ("[left]\ntype = \"free\"\n", "left"),
        ];
        for (extra, key) in cases {
            let err = read(&format!("{body}{extra}")).unwrap_err();
            assert_eq!(err.key(), key, "{extra}: {err}");
        }
    }

    #[test]
    fn a_segment_and_an_edge_read_as_a_patch_of_a_face() {
        let text = format!(
            "[body]\nsize = [4.0, 2.0]\nparticles = [41, 21]\n{COMMON}[[boundary]]\nedge = \"top\"\n\
             segment = [1.0, 2.0]\ntype = \"traction\"\nshear = {{ shape = \"constant\", value = 1 }}\n"
        );
        let AnyScenario::Two(s) = read(&text).unwrap() else {
            panic!("a body")
        };
        let b = &s.boundary[0];
        assert_eq!(b.patch.unwrap()[0], [1.0, 2.0]);
        assert!(matches!(
            &b.condition,
            FaceCondition::Traction([Some(_), None])
        ));
        assert_eq!(
            s.spelling.key("boundary[0].patch.x[1]"),
            "boundary[0].segment[1]"
        );
        // Written back in the one form and read again: the same scenario.
        let doc = ScenarioDoc::from(&s);
        let again = read(&toml::to_string(&doc).unwrap()).unwrap();
        let AnyScenario::Two(again) = again else {
            panic!("a body")
        };
        assert_eq!(again.boundary, s.boundary);
    }
}
