//! The geometry of a body of D dimensions: the box [0, L_1] x ... x [0, L_D]
//! and its faces, the shapes that cut-outs and zones take, and the lattice of
//! real particles and cells (`../shared/design/2d.md`, "Particles and
//! stencils"; `../shared/design/3d.md`, "Particles"). A bar is the box of one
//! dimension, its two ends the faces of the x axis.

mod faces;
mod lattice;
mod shape;

pub use faces::{FaceParticles, Opening};
pub use lattice::{Cells, Lattice, Pinch};
pub use shape::Shape;

/// The names of the axes, in order.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// The end of an axis a face lies at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Side {
    /// x_a = 0: the outward normal is -e_a.
    Low,
    /// x_a = L_a: the outward normal is +e_a.
    High,
}

/// A face of the box: the axis of its normal and the end of that axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Face {
    /// The axis of its outward normal (0 = x, 1 = y, 2 = z).
    pub axis: usize,
    /// Which end of the axis.
    pub side: Side,
}

/// The scenario names of the faces, by axis and side: left and right (x),
/// bottom and top (y), back and front (z).
const NAMES: [[&str; 2]; 3] = [["left", "right"], ["bottom", "top"], ["back", "front"]];

impl Face {
    /// x = 0.
    pub const LEFT: Face = Face::new(0, Side::Low);
    /// x = L_x.
    pub const RIGHT: Face = Face::new(0, Side::High);
    /// y = 0.
    pub const BOTTOM: Face = Face::new(1, Side::Low);
    /// y = L_y.
    pub const TOP: Face = Face::new(1, Side::High);
    /// z = 0.
    pub const BACK: Face = Face::new(2, Side::Low);
    /// z = L_z.
    pub const FRONT: Face = Face::new(2, Side::High);

    /// The face of `side` of axis `axis`.
    pub const fn new(axis: usize, side: Side) -> Self {
        Self { axis, side }
    }

    /// The faces of a box of `d` dimensions, axis by axis, low side first:
    /// left, right, bottom, top, back, front.
    pub fn all(d: usize) -> impl Iterator<Item = Face> {
        (0..d).flat_map(|axis| [Side::Low, Side::High].map(|side| Face { axis, side }))
    }

    /// The face called `name` in a box of `d` dimensions, if it has one.
    pub fn named(name: &str, d: usize) -> Option<Face> {
        Face::all(d).find(|f| f.name() == name)
    }

    /// The names of the faces of a box of `d` dimensions, for messages.
    pub fn names(d: usize) -> Vec<&'static str> {
        Face::all(d).map(Face::name).collect()
    }

    /// The scenario name (`left`).
    pub fn name(self) -> &'static str {
        NAMES[self.axis][self.side as usize]
    }

    /// The sign of its outward normal along [`Face::axis`].
    pub fn outward(self) -> f64 {
        match self.side {
            Side::Low => -1.0,
            Side::High => 1.0,
        }
    }
}

/// The bits of the cells around a real particle's site (`2^D` of them)
/// that lie on `side` of axis `a`: bit k is the cell whose index along each
/// axis b is the site's less one where bit b of k is 0, the site's where it is
/// 1 (in 2D: south-west 1, south-east 2, north-west 4, north-east 8).
pub fn cells_on(d: usize, a: usize, side: Side) -> u8 {
    (0..1u16 << d)
        .filter(|k| (k >> a & 1 == 1) == (side == Side::High))
        .fold(0u8, |bits, k| bits | 1 << k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_are_named_axis_by_axis_low_side_first() {
        assert_eq!(Face::names(2), ["left", "right", "bottom", "top"]);
        assert_eq!(Face::names(3)[4..], ["back", "front"]);
        assert_eq!(Face::named("top", 2).unwrap().outward(), 1.0);
        assert_eq!(Face::named("front", 2), None);
        // 2D: the cells west of a site are SW and NW, north NW and NE.
        assert_eq!(cells_on(2, 0, Side::Low), 1 | 4);
        assert_eq!(cells_on(2, 1, Side::High), 4 | 8);
        assert_eq!(cells_on(1, 0, Side::High), 2);
        assert_eq!(cells_on(3, 2, Side::Low), 0b0000_1111);
    }
}
