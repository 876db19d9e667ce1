//! Neighbour search: the sources within the kernel support of a point.

use crate::kernel::norm;
use std::collections::HashMap;

/// A uniform grid of cells of the kernel radius over the source particles, to find
/// neighbours in O(1) per particle. In 1D, sources sorted along x (a bar) need no
/// grid: a binary search finds the window of the support.
pub(super) struct CellGrid<const D: usize> {
    cell: f64,
    cells: HashMap<[i64; D], Vec<u32>>,
    /// The 1D sources are sorted: search them directly.
    sorted: bool,
}

impl<const D: usize> CellGrid<D> {
    pub(super) fn new(points: &[[f64; D]], cell: f64) -> Self {
        if D == 1 && points.windows(2).all(|p| p[0][0] <= p[1][0]) {
            return Self {
                cell,
                cells: HashMap::new(),
                sorted: true,
            };
        }
        let mut cells: HashMap<[i64; D], Vec<u32>> = HashMap::new();
        for (j, &x) in points.iter().enumerate() {
            let j = u32::try_from(j).expect("particle sets hold fewer than 2^32 particles");
            cells.entry(Self::key(x, cell)).or_default().push(j);
        }
        Self {
            cell,
            cells,
            sorted: false,
        }
    }

    fn key(x: [f64; D], cell: f64) -> [i64; D] {
        x.map(|c| (c / cell).floor() as i64)
    }

    /// The sources within `radius` of `x`, in increasing index, appended to `out`.
    pub(super) fn neighbours_within(
        &self,
        points: &[[f64; D]],
        x: [f64; D],
        radius: f64,
        out: &mut Vec<u32>,
    ) {
        if self.sorted {
            let first = first_above(points, x[0] - radius);
            for (j, y) in points.iter().enumerate().skip(first) {
                let r = (x[0] - y[0]).abs();
                if y[0] >= x[0] + radius {
                    break;
                }
                if r < radius {
                    out.push(j as u32);
                }
            }
            return;
        }
        let centre = Self::key(x, self.cell);
        let count = 3usize.pow(D as u32);
        for flat in 0..count {
            let mut rest = flat;
            let key: [i64; D] = std::array::from_fn(|a| {
                let d = (rest % 3) as i64 - 1;
                rest /= 3;
                centre[a] + d
            });
            let Some(members) = self.cells.get(&key) else {
                continue;
            };
            for &j in members {
                let y = points[j as usize];
                let r = norm(std::array::from_fn::<f64, D, _>(|a| x[a] - y[a]));
                if r < radius {
                    out.push(j);
                }
            }
        }
    }
}

/// The index of the first of the sorted `points` above `y`: what
/// `points.partition_point(|p| p[0] <= y)` returns, found from where `y` would
/// lie if the points were evenly spaced, then by doubling steps and a binary
/// search over the last step. A bar's points are evenly spaced, or nearly, so
/// this takes a few comparisons where the binary search over the whole bar
/// takes log2(n), each a cache miss on a long bar.
fn first_above<const D: usize>(points: &[[f64; D]], y: f64) -> usize {
    let below = |p: &[f64; D]| p[0] <= y;
    let n = points.len();
    let (Some(lo), Some(hi)) = (points.first(), points.last()) else {
        return 0;
    };
    let span = hi[0] - lo[0];
    let guess = if span > 0.0 {
        ((y - lo[0]) / span * (n - 1) as f64).clamp(0.0, n as f64)
    } else {
        0.0
    };
    // `as` saturates: a NaN guess is 0.
    let mut at = guess as usize;
    if at < n && below(&points[at]) {
        // The answer is above `at`: double the step until a point lies above y.
        let mut step = 1;
        while at + step < n && below(&points[at + step]) {
            at += step;
            step *= 2;
        }
        let end = (at + step).min(n);
        at + 1 + points[at + 1..end].partition_point(below)
    } else {
        // The answer is at or below `at`: double the step down.
        let mut step = 1;
        while at >= step && !below(&points[at - step]) {
            at -= step;
            step *= 2;
        }
        let start = at.saturating_sub(step);
        start + points[start..at].partition_point(below)
    }
}

#[cfg(test)]
mod tests {
    use super::first_above;
    use proptest::prelude::*;

    proptest! {
        /// The search from the even-spacing guess finds what the binary
        /// search over the whole set finds, for any sorted set (uneven,
        /// repeated points) and any y, inside the set or beyond its ends.
        #[test]
        fn the_search_from_a_guess_is_the_binary_search(
            steps in prop::collection::vec(prop_oneof![Just(0.0), 0.0..1.0, 0.0..1e3], 0..60),
            start in -10.0..10.0f64,
            y in -20.0..2e3f64,
        ) {
            let points: Vec<[f64; 1]> = steps
                .iter()
                .scan(start, |x, d| { *x += d; Some([*x]) })
                .collect();
            let exact = points.partition_point(|p| p[0] <= y);
            prop_assert_eq!(first_above(&points, y), exact);
            for p in &points {
                prop_assert_eq!(
                    first_above(&points, p[0]),
                    points.partition_point(|q| q[0] <= p[0])
                );
            }
        }
    }
}
