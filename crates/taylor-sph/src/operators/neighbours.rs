//! Neighbour search: the sources within the kernel support of a point.

use crate::kernel::norm;

/// A uniform grid of cells over the source particles, to find neighbours in
/// O(1) per particle: the sources of each cell stored together (compressed
/// rows, in increasing index), the cells those of the sources' bounding box.
/// A cell is the kernel radius wide, so that the support of a point lies in
/// the 3^D cells around its own; wider (doubled until the box holds at most
/// four cells per source and 64 more) where the sources are too sparse for
/// that, which gives the same neighbours from more candidates. In 1D, sources
/// sorted along x (a bar) need no grid: a search from where even spacing puts
/// the support's edge finds its window.
pub(super) struct CellGrid<const D: usize> {
    cell: f64,
    /// The key of the box's first cell along each axis.
    low: [i64; D],
    /// Cells along each axis.
    cells: [usize; D],
    /// The sources of cell c are `members[starts[c]..starts[c + 1]]`; cell
    /// (k_0, k_1, ...) is c = k_0 + cells_0 (k_1 + cells_1 (...)).
    starts: Vec<usize>,
    members: Vec<u32>,
    /// The 1D sources are sorted: search them directly.
    sorted: bool,
}

impl<const D: usize> CellGrid<D> {
    pub(super) fn new(points: &[[f64; D]], radius: f64) -> Self {
        let mut grid = Self {
            // A radius that is not a positive number finds no neighbour: one
            // cell then holds every source.
            cell: if radius > 0.0 { radius } else { f64::INFINITY },
            low: [0; D],
            cells: [0; D],
            starts: vec![0],
            members: Vec::new(),
            sorted: D == 1 && points.windows(2).all(|p| p[0][0] <= p[1][0]),
        };
        if grid.sorted || points.is_empty() {
            return grid;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
        for x in points {
            for a in 0..D {
                (lo[a], hi[a]) = (lo[a].min(x[a]), hi[a].max(x[a]));
            }
        }
        // Cells of at least the radius, and not too many (doubled without
        // end, a cell becomes infinite, which makes one cell of the box).
        let most = 4.0 * points.len() as f64 + 64.0;
        loop {
            grid.low = lo.map(|x| Self::key_of(x, grid.cell));
            let count: [f64; D] = std::array::from_fn(|a| {
                let span = Self::key_of(hi[a], grid.cell).saturating_sub(grid.low[a]);
                // At least one cell, also where no coordinate is a number.
                span.max(0) as f64 + 1.0
            });
            if count.iter().product::<f64>() <= most {
                grid.cells = count.map(|c| c as usize);
                break;
            }
            grid.cell *= 2.0;
        }
        // A counting sort of the sources by cell, stable: each cell's in
        // increasing index.
        let total = grid.cells.iter().product::<usize>();
        let flat: Vec<usize> = points
            .iter()
            .map(|&x| {
                grid.flat(x.map(|c| Self::key_of(c, grid.cell)))
                    .unwrap_or(0)
            })
            .collect();
        // starts[c] counts the sources of cells 0..=c, then, the sources
        // placed from the last, falls to the first of cell c.
        let mut starts = vec![0usize; total + 1];
        for &c in &flat {
            starts[c] += 1;
        }
        for c in 1..=total {
            starts[c] += starts[c - 1];
        }
        let mut members = vec![0u32; points.len()];
        for (j, &c) in flat.iter().enumerate().rev() {
            starts[c] -= 1;
            members[starts[c]] =
                u32::try_from(j).expect("particle sets hold fewer than 2^32 particles");
        }
        grid.starts = starts;
        grid.members = members;
        grid
    }

    /// The cell of coordinate x along an axis (`as` saturates, and makes NaN 0).
    fn key_of(x: f64, cell: f64) -> i64 {
        (x / cell).floor() as i64
    }

    /// The index of the cell of keys `key`, if it lies in the box.
    fn flat(&self, key: [i64; D]) -> Option<usize> {
        let mut flat = 0;
        for a in (0..D).rev() {
            let k = usize::try_from(key[a].checked_sub(self.low[a])?).ok()?;
            if k >= self.cells[a] {
                return None;
            }
            flat = flat * self.cells[a] + k;
        }
        Some(flat)
    }

    /// The sources within `radius` of `x` (at most the grid's radius),
    /// appended to `out`: in increasing index in 1D, cell by cell otherwise.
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
        let centre = x.map(|c| Self::key_of(c, self.cell));
        for around in 0..3usize.pow(D as u32) {
            let mut rest = around;
            let key: [i64; D] = std::array::from_fn(|a| {
                let d = (rest % 3) as i64 - 1;
                rest /= 3;
                centre[a].saturating_add(d)
            });
            let Some(c) = self.flat(key) else {
                continue;
            };
            for &j in &self.members[self.starts[c]..self.starts[c + 1]] {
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
    use super::{first_above, CellGrid};
    use crate::kernel::norm;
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

    proptest! {
        /// The grid finds exactly the sources within the radius of a point,
        /// on clustered and on sparse sets (where its cells widen), in 2D
        /// and in an unsorted 1D set.
        #[test]
        fn the_grid_finds_the_sources_within_the_radius(
            points in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 1..80),
            spread in prop_oneof![Just(1.0), Just(1e6)],
            radius in 0.01..0.5f64,
            at in (-1.2..1.2f64, -1.2..1.2f64),
        ) {
            let plane: Vec<[f64; 2]> = points
                .iter()
                .enumerate()
                .map(|(j, &(x, y))| if j % 2 == 0 { [x, y] } else { [x * spread, y] })
                .collect();
            let grid = CellGrid::new(&plane, radius);
            for x in plane.iter().copied().chain([[at.0, at.1]]) {
                let mut found = Vec::new();
                grid.neighbours_within(&plane, x, radius, &mut found);
                found.sort_unstable();
                let all: Vec<u32> = (0..plane.len() as u32)
                    .filter(|&j| norm([x[0] - plane[j as usize][0], x[1] - plane[j as usize][1]]) < radius)
                    .collect();
                prop_assert_eq!(found, all);
            }
            let line: Vec<[f64; 1]> = points.iter().map(|&(x, _)| [x * spread]).collect();
            let grid = CellGrid::new(&line, radius);
            let mut found = Vec::new();
            grid.neighbours_within(&line, [at.0], radius, &mut found);
            found.sort_unstable();
            let all: Vec<u32> = (0..line.len() as u32)
                .filter(|&j| (at.0 - line[j as usize][0]).abs() < radius)
                .collect();
            prop_assert_eq!(found, all);
        }
    }

    /// Coordinates that are not numbers, infinite ones and a radius of zero
    /// build a grid that finds what the radius admits, with no panic.
    #[test]
    fn a_degenerate_set_or_radius_builds_a_grid_that_finds_nothing_wrong() {
        let points = [
            [f64::NAN, 0.0],
            [f64::INFINITY, 1.0],
            [0.0, 0.0],
            [0.5, 0.0],
        ];
        for radius in [0.0, -1.0, f64::NAN, 1.0] {
            let grid = CellGrid::new(&points, radius);
            let mut found = Vec::new();
            grid.neighbours_within(&points, [0.0, 0.0], radius, &mut found);
            found.sort_unstable();
            let expected: Vec<u32> = if radius == 1.0 { vec![2, 3] } else { vec![] };
            assert_eq!(found, expected, "radius {radius}");
        }
        let nowhere = [[f64::NAN, f64::NAN]; 3];
        let mut found = Vec::new();
        CellGrid::new(&nowhere, 1.0).neighbours_within(&nowhere, [0.0, 0.0], 1.0, &mut found);
        assert!(found.is_empty());
    }
}
