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

    pub(super) fn neighbours_within(
        &self,
        points: &[[f64; D]],
        x: [f64; D],
        radius: f64,
        out: &mut Vec<u32>,
    ) {
        if self.sorted {
            let first = points.partition_point(|p| p[0] <= x[0] - radius);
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
