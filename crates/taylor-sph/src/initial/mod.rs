//! Initial conditions: piecewise-constant intervals of a bar (here), and
//! regions of a body in plane strain with constants or formulas of x and y
//! (`regions.rs`).

mod regions;

pub use regions::{initial_fields, InitialRegion, Rectangle};

use serde::{Deserialize, Serialize};

/// Relative tolerance (of the bar length) within which a point counts as on the
/// end of an interval.
const ON_END_TOLERANCE: f64 = 1e-9;

/// Stress and velocity on [`from`, `to`]; zero elsewhere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interval {
    /// Start of the interval (m).
    pub from: f64,
    /// End of the interval (m).
    pub to: f64,
    /// Velocity on the interval (m/s).
    #[serde(default)]
    pub velocity: f64,
    /// Stress on the interval (Pa, tension positive).
    #[serde(default)]
    pub stress: f64,
}

/// The initial (stress, velocity) at x on a bar of `length`, from intervals that
/// do not overlap. A point on an interval end inside the bar takes the mean of
/// both sides (`NOTES.md`, point 6); the ends of the bar have a single side.
pub fn initial_state(intervals: &[Interval], length: f64, x: f64) -> (f64, f64) {
    let tol = ON_END_TOLERANCE * length;
    let on = |a: f64| (x - a).abs() <= tol;
    let mut state = (0.0, 0.0);
    for iv in intervals {
        let weight = if (on(iv.from) && iv.from > tol) || (on(iv.to) && iv.to < length - tol) {
            0.5
        } else if x >= iv.from - tol && x <= iv.to + tol {
            1.0
        } else {
            0.0
        };
        state.0 += weight * iv.stress;
        state.1 += weight * iv.velocity;
    }
    state
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interior_ends_take_the_mean_and_bar_ends_are_inside() {
        let ivs = [Interval {
            from: 0.0,
            to: 0.5,
            velocity: -5.0,
            stress: 2.0,
        }];
        assert_eq!(initial_state(&ivs, 1.0, 0.0), (2.0, -5.0));
        assert_eq!(initial_state(&ivs, 1.0, 0.25), (2.0, -5.0));
        assert_eq!(initial_state(&ivs, 1.0, 0.5), (1.0, -2.5));
        assert_eq!(initial_state(&ivs, 1.0, 0.5 + 1e-14), (1.0, -2.5));
        assert_eq!(initial_state(&ivs, 1.0, 0.75), (0.0, 0.0));
    }

    #[test]
    fn touching_intervals_average_at_their_common_end() {
        let ivs = [
            Interval {
                from: 0.2,
                to: 0.4,
                velocity: 1.0,
                stress: 0.0,
            },
            Interval {
                from: 0.4,
                to: 1.0,
                velocity: 3.0,
                stress: 0.0,
            },
        ];
        assert_eq!(initial_state(&ivs, 1.0, 0.4).1, 2.0);
        assert_eq!(initial_state(&ivs, 1.0, 1.0).1, 3.0);
        assert_eq!(initial_state(&ivs, 1.0, 0.2).1, 0.5);
    }
}
