//! Initial fields of a body in plane strain: entries over rectangles of it
//! (or all of it), each field a number or a formula of x and y; a later
//! entry overrides an earlier one where they overlap.

use crate::formula::Value;
use serde::{Deserialize, Serialize};

/// Relative tolerance (of the body's size) within which a point counts as on
/// the edge of a rectangle.
const ON_EDGE_TOLERANCE: f64 = 1e-9;

/// An axis-aligned rectangle [x0, x1] x [y0, y1] (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rectangle {
    /// From, to along x (m).
    pub x: [f64; 2],
    /// From, to along y (m).
    pub y: [f64; 2],
}

impl Rectangle {
    /// Whether `p` lies in the closed rectangle, within `tol` (m).
    pub fn contains(&self, p: [f64; 2], tol: f64) -> bool {
        p[0] >= self.x[0] - tol
            && p[0] <= self.x[1] + tol
            && p[1] >= self.y[0] - tol
            && p[1] <= self.y[1] + tol
    }
}

/// One `[[initial]]` entry of a body: the fields it sets on its region.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialRegion {
    /// Where; the whole body if left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region: Option<Rectangle>,
    /// v_x (m/s).
    #[serde(default)]
    pub vx: Value,
    /// v_y (m/s).
    #[serde(default)]
    pub vy: Value,
    /// σxx (Pa, tension positive).
    #[serde(default)]
    pub sxx: Value,
    /// σyy (Pa).
    #[serde(default)]
    pub syy: Value,
    /// σxy (Pa).
    #[serde(default)]
    pub sxy: Value,
    /// σzz (Pa).
    #[serde(default)]
    pub szz: Value,
}

impl InitialRegion {
    /// The fields with their keys, velocity first, then the stress in the
    /// order of [`crate::dimension::Dimension::STRESS`].
    pub fn fields(&self) -> [(&'static str, &Value); 6] {
        [
            ("vx", &self.vx),
            ("vy", &self.vy),
            ("sxx", &self.sxx),
            ("syy", &self.syy),
            ("sxy", &self.sxy),
            ("szz", &self.szz),
        ]
    }
}

/// The initial (vx, vy, sxx, syy, sxy, szz) at `p` of a body of size `size`:
/// the last entry whose region holds it, else zero.
pub fn initial_fields(entries: &[InitialRegion], size: [f64; 2], p: [f64; 2]) -> [f64; 6] {
    let tol = ON_EDGE_TOLERANCE * size[0].max(size[1]);
    let vars = [("x", p[0]), ("y", p[1])];
    entries
        .iter()
        .rev()
        .find(|e| e.region.is_none_or(|r| r.contains(p, tol)))
        .map_or([0.0; 6], |e| e.fields().map(|(_, v)| v.eval(&vars)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formula::Formula;

    #[test]
    fn later_entries_override_earlier_ones_and_formulas_read_x_and_y() {
        let entries = [
            InitialRegion {
                vx: Value::Number(1.0),
                ..Default::default()
            },
            InitialRegion {
                region: Some(Rectangle {
                    x: [0.0, 0.5],
                    y: [0.0, 0.1],
                }),
                sxx: Value::Formula(Formula::parse("2 * x + y").unwrap()),
                ..Default::default()
            },
        ];
        let inside = initial_fields(&entries, [1.0, 0.1], [0.25, 0.1]);
        assert_eq!(inside, [0.0, 0.0, 0.6, 0.0, 0.0, 0.0]);
        let outside = initial_fields(&entries, [1.0, 0.1], [0.75, 0.05]);
        assert_eq!(outside, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }
}
