//! The keys of a scenario file, as serde reads and writes them
//! ([`ScenarioDoc`]), and how they become the typed [`Scenario`] of their
//! dimension. One form for every dimension (`docs/scenario.md`): `[body]`
//! with `size` and `particles`, `[[boundary]]` entries on faces, `[[initial]]`
//! entries on boxes; and the spellings that read into it: a bar's `[bar]`,
//! `[left]`, `[right]` and intervals (`from`, `to`, `velocity`, `stress`), and
//! a 2D edge's `edge` and `segment`.

use super::{InputError, KernelSpec, TimeSpec};
use crate::boundary::History;
use crate::formula::Value;
use crate::geometry::AXES;
use crate::material::Material;
use crate::scheme::SchemeKind;
use serde::{Deserialize, Deserializer, Serialize};

mod faces;
mod fields;
mod read;
mod shapes;
mod write;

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
pub(super) fn invalid(key: impl Into<String>, message: impl Into<String>) -> InputError {
    InputError::Invalid {
        key: key.into(),
        message: message.into(),
    }
}

/// The names of the axes of `d` dimensions, for messages: "x, y".
pub(super) fn axes(d: usize) -> String {
    AXES[..d].join(", ")
}

/// The face names in the order of [`Face::all`].
pub(super) const FACE_NAMES: [FaceName; 6] = [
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
    use crate::boundary::FaceCondition;
    use crate::initial::Faces;
    use crate::scenario::AnyScenario;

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
