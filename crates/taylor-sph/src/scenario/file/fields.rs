//! The initial fields of a file: boxes with fields, and a bar's intervals.

use super::shapes::ranges;
use super::{invalid, FacesDoc, InitialDoc};
use crate::dimension::{Dim, Dimension};
use crate::formula::Value;
use crate::initial::{Faces, InitialRegion};
use crate::scenario::validate::{finite, out_of_range};
use crate::scenario::InputError;

/// The initial entries: a bar's intervals (checked here, with their own
/// keys), or boxes with fields.
pub(super) fn initial<const D: usize>(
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
pub(super) fn interval_entry<const D: usize>(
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
