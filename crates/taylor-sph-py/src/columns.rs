//! Tables as dicts of NumPy float64 arrays, with the columns of the files
//! that `tsph run` writes ([`columns`]): `t, x, sigma, v, eps, kappa,
//! damage` for a bar, `t, x, y, vx, vy, sxx, ..., kappa, damage` for a body.

use crate::buffers::Buffers;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::exact::Exact;
use taylor_sph::{Sample, Simulation};
use taylor_sph_io::records::{columns, Column};

/// The columns of `samples`, one array per column of the files.
pub fn samples<'py, 'a, const D: usize>(
    py: Python<'py>,
    samples: impl IntoIterator<Item = &'a Sample<D>>,
) -> PyResult<Bound<'py, PyDict>>
where
    Dim<D>: Dimension<D>,
{
    let columns = columns::<D>();
    let names: Vec<&str> = columns.iter().map(|(n, _)| n.as_str()).collect();
    let rows = samples
        .into_iter()
        .map(|s| columns.iter().map(|(_, c)| c.of(s)).collect::<Vec<f64>>());
    rows_of(py, &names, rows)
}

/// The real particles of `sim` now, one array per column of the files:
/// copied straight from the state's arrays into memory from `buffers`.
pub fn state<'py, const D: usize>(
    py: Python<'py>,
    sim: &Simulation<D>,
    buffers: &Buffers,
) -> PyResult<Bound<'py, PyDict>>
where
    Dim<D>: Dimension<D>,
{
    let state = sim.state();
    let positions = &sim.body().real.positions;
    let n = state.len();
    let dict = PyDict::new(py);
    for (name, column) in columns::<D>() {
        let array = match column {
            Column::T => buffers.array(py, n, |a| a.fill(state.time))?,
            Column::X(axis) => buffers.array(py, n, |a| fill_axis(a, positions, axis))?,
            Column::V(a) => buffers.copy(py, &state.velocity()[a])?,
            Column::S(c) => buffers.copy(py, &state.stress()[c])?,
            Column::E(c) => buffers.copy(py, &state.strain()[c])?,
            Column::Kappa => buffers.copy(py, state.kappa())?,
            Column::Damage => buffers.copy(py, state.damage())?,
        };
        dict.set_item(name, array)?;
    }
    Ok(dict)
}

/// The exact solution `exact` at the real particles of `sim` at time t: `t`,
/// the position, the velocity and the stress, under the names of the files.
pub fn exact<'py, const D: usize>(
    py: Python<'py>,
    sim: &Simulation<D>,
    exact: &dyn Exact<D>,
    t: f64,
) -> PyResult<Bound<'py, PyDict>>
where
    Dim<D>: Dimension<D>,
{
    let columns: Vec<(String, Column)> = columns::<D>()
        .into_iter()
        .filter(|(_, c)| matches!(c, Column::T | Column::X(_) | Column::V(_) | Column::S(_)))
        .collect();
    let names: Vec<&str> = columns.iter().map(|(n, _)| n.as_str()).collect();
    let rows = sim.body().real.positions.iter().map(|p| {
        let (v, s) = exact.fields(p, t);
        columns
            .iter()
            .map(|(_, c)| match *c {
                Column::X(a) => p[a],
                Column::V(a) => v[a],
                Column::S(k) => s.as_ref()[k],
                _ => t,
            })
            .collect::<Vec<f64>>()
    });
    rows_of(py, &names, rows)
}

/// The table of `rows`, each with a value for each of `names` in order: a
/// dict of one array per name.
pub fn rows_of<'py, N: AsRef<str>, R: IntoIterator<Item = f64>>(
    py: Python<'py>,
    names: &[N],
    rows: impl IntoIterator<Item = R>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for row in rows {
        for (column, value) in columns.iter_mut().zip(row) {
            column.push(value);
        }
    }
    let names = names.iter().map(AsRef::as_ref);
    named(
        py,
        names,
        columns.into_iter().map(|c| PyArray1::from_vec(py, c)),
    )
}

/// Coordinate `axis` of each of `positions`, into `out`.
fn fill_axis<const D: usize>(out: &mut [f64], positions: &[[f64; D]], axis: usize) {
    for (o, p) in out.iter_mut().zip(positions) {
        *o = p[axis];
    }
}

/// A dict of `columns` under `names`, as many of each.
fn named<'py, 'a>(
    py: Python<'py>,
    names: impl IntoIterator<Item = &'a str>,
    columns: impl IntoIterator<Item = Bound<'py, PyArray1<f64>>>,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, column) in names.into_iter().zip(columns) {
        dict.set_item(name, column)?;
    }
    Ok(dict)
}
