//! The boundary conditions of a file: faces and patches, a 2D body's edges
//! and segments, a bar's ends.

use super::shapes::ranges;
use super::{invalid, BarEnd, BoundaryDoc, ConditionDoc, ScenarioDoc};
use crate::boundary::{traction_key, FaceBoundary, FaceCondition, History};
use crate::geometry::{Face, AXES};
use crate::scenario::spelling::Spelling;
use crate::scenario::InputError;

/// The boundary entries: a bar's `left` and `right` first, then the
/// `[[boundary]]` entries.
pub(super) fn boundary<const D: usize>(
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
pub(super) fn face_entry<const D: usize>(
    key: &str,
    b: &BoundaryDoc,
    size: [f64; D],
    spelling: &mut Spelling,
    index: usize,
) -> Result<FaceBoundary<D>, InputError> {
    let canonical = format!("boundary[{index}]");
    let face = entry_face::<D>(key, b, &canonical, spelling)?;
    let patch = entry_patch::<D>(key, b, face, &canonical, spelling)?;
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

/// The face of entry `b`: its `face`, or a 2D body's `edge`.
fn entry_face<const D: usize>(
    key: &str,
    b: &BoundaryDoc,
    canonical: &str,
    spelling: &mut Spelling,
) -> Result<Face, InputError> {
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
    Face::named(named.name(), D).ok_or_else(|| {
        invalid(
            format!("{key}.{field}"),
            format!(
                "`{}` is not a face of a body of {D} dimension{}: its faces are {}",
                named.name(),
                if D == 1 { "" } else { "s" },
                Face::names(D).join(", ")
            ),
        )
    })
}

/// The ranges along `face` of entry `b`'s part of it, as given (its `patch`,
/// or a 2D body's `segment`); none for the whole face.
fn entry_patch<const D: usize>(
    key: &str,
    b: &BoundaryDoc,
    face: Face,
    canonical: &str,
    spelling: &mut Spelling,
) -> Result<Option<[Option<[f64; 2]>; D]>, InputError> {
    match (&b.patch, b.segment) {
        (Some(_), Some(_)) => Err(invalid(
            format!("{key}.segment"),
            "give `patch` or `segment`, not both",
        )),
        (Some(p), None) => {
            let given = ranges::<D>(&format!("{key}.patch"), p, |_| None)?;
            if given[face.axis].is_some() {
                let along: Vec<&str> = (0..D)
                    .filter(|&b| b != face.axis)
                    .map(|b| AXES[b])
                    .collect();
                return Err(invalid(
                    format!("{key}.patch.{}", AXES[face.axis]),
                    format!(
                        "the {} face lies across {}: a patch gives ranges along the face ({})",
                        face.name(),
                        AXES[face.axis],
                        along.join(", ")
                    ),
                ));
            }
            Ok(Some(given))
        }
        (None, Some(segment)) if D == 2 => {
            let along = 1 - face.axis;
            spelling.note(
                format!("{canonical}.patch.{}", AXES[along]),
                format!("{key}.segment"),
            );
            Ok(Some(std::array::from_fn(|a| {
                (a == along).then_some(segment)
            })))
        }
        (None, Some(_)) => Err(invalid(
            format!("{key}.segment"),
            "`segment` is part of an edge in 2D; give `patch = { x = [..], y = [..], z = [..] }`",
        )),
        (None, None) => Ok(None),
    }
}

/// The condition of an entry on `face`, its components by direction.
pub(super) fn condition<const D: usize>(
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
