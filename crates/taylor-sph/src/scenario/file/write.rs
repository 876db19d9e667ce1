//! A typed scenario written back in the one form of every dimension.

use super::{
    BallDoc, BodyDoc, BoundaryDoc, ConditionDoc, CylinderDoc, FacesDoc, InitialDoc, OutputDoc,
    Probe, RangesDoc, ScenarioDoc, ShapeDoc, ZoneDoc, FACE_NAMES,
};
use crate::boundary::{traction_key, FaceBoundary, FaceCondition, History};
use crate::dimension::{Dim, Dimension};
use crate::formula::Value;
use crate::geometry::{Shape, AXES};
use crate::initial::{Faces, InitialRegion};
use crate::material::ZoneSpec;
use crate::scenario::Scenario;

impl<const D: usize> From<&Scenario<D>> for ScenarioDoc
where
    Dim<D>: Dimension<D>,
{
    /// The scenario in the one form of every dimension (a bar's probes as
    /// numbers).
    fn from(s: &Scenario<D>) -> Self {
        let probes = s.output.probes.iter().map(|p| {
            if D == 1 {
                Probe::X(p[0])
            } else {
                Probe::Point(p.to_vec())
            }
        });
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
            zone: s.zone.iter().map(zone).collect(),
            time: s.time.clone(),
            initial: s.initial.iter().map(initial).collect(),
            left: None,
            right: None,
            boundary: s.boundary.iter().map(boundary).collect(),
            output: OutputDoc {
                probes: probes.collect(),
                snapshots: s.output.snapshots.clone(),
            },
        }
    }
}

/// The ranges `r` by axis, less the axis `skip` (a patch's face's normal).
fn ranges<const D: usize>(r: &[[f64; 2]; D], skip: Option<usize>) -> RangesDoc {
    let at = |a: usize| (a < D && Some(a) != skip).then(|| r[a]);
    RangesDoc {
        x: at(0),
        y: at(1),
        z: at(2),
    }
}

/// A shape by the name of its dimension: a box is a rectangle in 2D, a ball a
/// circle in 2D and a sphere in 3D.
fn shape<const D: usize>(shape: &Shape<D>) -> ShapeDoc {
    match shape {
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
    }
}

fn zone<const D: usize>(z: &ZoneSpec<D>) -> ZoneDoc {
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
}

/// An initial region, its fields that are not zero by name.
fn initial<const D: usize>(e: &InitialRegion<D>) -> InitialDoc
where
    Dim<D>: Dimension<D>,
{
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
}

/// A boundary entry on a face, or a patch of one.
fn boundary<const D: usize>(b: &FaceBoundary<D>) -> BoundaryDoc {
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
}
