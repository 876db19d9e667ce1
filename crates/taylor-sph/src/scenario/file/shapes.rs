//! Boxes, balls and cylinders of a file, and its zones.

use super::{axes, invalid, RangesDoc, ShapeDoc, ZoneDoc};
use crate::geometry::{Shape, AXES};
use crate::material::ZoneSpec;
use crate::scenario::InputError;

/// The ranges of `given` along the axes of D dimensions, each defaulting to
/// `whole`; refused beyond D, naming `key.z`.
pub(super) fn ranges<const D: usize>(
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
pub(super) fn centre<const D: usize>(key: &str, given: &[f64]) -> Result<[f64; D], InputError> {
    <[f64; D]>::try_from(given).map_err(|_| {
        invalid(
            format!("{key}.centre"),
            format!("has {} coordinates: give {D} ({})", given.len(), axes(D)),
        )
    })
}

/// The shape `given` at `key` in D dimensions.
pub(super) fn shape<const D: usize>(key: &str, given: &ShapeDoc) -> Result<Shape<D>, InputError> {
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
pub(super) fn zone<const D: usize>(k: usize, z: &ZoneDoc) -> Result<ZoneSpec<D>, InputError> {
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
