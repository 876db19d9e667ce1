//! The shapes that cut-outs and zones take: boxes, balls (a disc in 2D, a
//! sphere in 3D) and, in 3D, cylinders through the body.

/// A shape in D dimensions (m).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape<const D: usize> {
    /// The box of `[from, to]` along each axis: a rectangle in 2D.
    Box(
        /// From, to along each axis (m).
        [[f64; 2]; D],
    ),
    /// The ball of `radius` about `centre`: a disc in 2D, a sphere in 3D.
    Ball {
        /// Its centre (m).
        centre: [f64; D],
        /// Its radius (m).
        radius: f64,
    },
    /// The cylinder of `radius` about the line through `centre` along
    /// `axis`, through the whole body.
    Cylinder {
        /// The axis of its line (0 = x, 1 = y, 2 = z).
        axis: usize,
        /// A point of its line (m); its coordinate along `axis` is not read.
        centre: [f64; D],
        /// Its radius (m).
        radius: f64,
    },
}

impl<const D: usize> Shape<D> {
    /// Whether `p` lies inside the shape (its boundary included). Distances
    /// are taken by `hypot`, axis after axis.
    pub fn contains(&self, p: [f64; D]) -> bool {
        let distance = |centre: &[f64; D], skip: Option<usize>| {
            (0..D)
                .filter(|&a| Some(a) != skip)
                .fold(0.0f64, |d, a| d.hypot(p[a] - centre[a]))
        };
        match self {
            Shape::Box(ranges) => (0..D).all(|a| (ranges[a][0]..=ranges[a][1]).contains(&p[a])),
            Shape::Ball { centre, radius } => distance(centre, None) <= *radius,
            Shape::Cylinder {
                axis,
                centre,
                radius,
            } => distance(centre, Some(*axis)) <= *radius,
        }
    }

    /// The box that holds the shape: from and to along each axis (m),
    /// infinite along a cylinder's axis.
    pub fn bounds(&self) -> [[f64; 2]; D] {
        match self {
            Shape::Box(ranges) => *ranges,
            Shape::Ball { centre, radius } => centre.map(|c| [c - radius, c + radius]),
            Shape::Cylinder {
                axis,
                centre,
                radius,
            } => std::array::from_fn(|a| {
                if a == *axis {
                    [f64::NEG_INFINITY, f64::INFINITY]
                } else {
                    [centre[a] - radius, centre[a] + radius]
                }
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_hold_their_boundary() {
        let rect = Shape::Box([[0.0, 1.0], [2.0, 3.0]]);
        assert!(rect.contains([1.0, 2.0]) && !rect.contains([1.0, 3.5]));
        let disc = Shape::Ball {
            centre: [0.0, 0.0],
            radius: 5.0,
        };
        assert!(disc.contains([3.0, 4.0]) && !disc.contains([3.0, 4.1]));
        let rod = Shape::Cylinder {
            axis: 2,
            centre: [1.0, 1.0, 0.0],
            radius: 1.0,
        };
        assert!(rod.contains([1.0, 2.0, 1e6]) && !rod.contains([2.0, 2.0, 0.0]));
        assert_eq!(rod.bounds()[0], [0.0, 2.0]);
        assert_eq!(rod.bounds()[2][1], f64::INFINITY);
    }
}
