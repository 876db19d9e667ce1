//! Tables as dicts of NumPy float64 arrays, with the columns of the files
//! that `tsph run` writes: `t, x, sigma, v, eps, kappa, damage` for a bar,
//! `t, x, y, vx, vy, sxx, ..., kappa, damage` for a body.

use crate::buffers::Buffers;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use taylor_sph::dimension::Tensor;
use taylor_sph::{Sample, Simulation};

/// The columns of a table of samples of a bar, or of a body.
pub trait Columns<const D: usize>
where
    taylor_sph::dimension::Dim<D>: taylor_sph::dimension::Dimension<D>,
{
    /// The names, in the order of the files.
    const NAMES: &'static [&'static str];

    /// How many of [`Columns::NAMES`] after `t` the exact solution gives:
    /// the position, the velocity and the stress.
    const EXACT: usize;

    /// A sample's values, in the order of [`Columns::NAMES`].
    fn row(sample: &Sample<D>) -> Vec<f64>;

    /// The exact velocity `v` and stress `s` at `position`, in the order of
    /// the [`Columns::EXACT`] names after `t`.
    fn exact_row(position: [f64; D], v: [f64; D], s: Tensor<D>) -> Vec<f64>;

    /// The real particles of `sim` now, one array per name: copied straight
    /// from the state's arrays into memory from `buffers`.
    fn state<'py>(
        py: Python<'py>,
        sim: &Simulation<D>,
        buffers: &Buffers,
    ) -> PyResult<Bound<'py, PyDict>>;
}

/// The columns of `samples`, one array per name of `C`.
pub fn samples<'py, 'a, C: Columns<D>, const D: usize>(
    py: Python<'py>,
    samples: impl IntoIterator<Item = &'a Sample<D>>,
) -> PyResult<Bound<'py, PyDict>>
where
    taylor_sph::dimension::Dim<D>: taylor_sph::dimension::Dimension<D>,
{
    rows(py, C::NAMES, samples.into_iter().map(C::row))
}

/// The table of `rows`, each with a value for each of `names` in order: a
/// dict of one array per name.
pub fn rows<'py, N: AsRef<str>, R: IntoIterator<Item = f64>>(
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

/// The table of a bar.
pub struct Bar;

/// The table of a body in plane strain.
pub struct Plane;

impl Columns<1> for Bar {
    const NAMES: &'static [&'static str] = &tsph::export::COLUMNS;
    const EXACT: usize = 3;

    fn exact_row([x]: [f64; 1], [v]: [f64; 1], [sigma]: [f64; 1]) -> Vec<f64> {
        vec![x, sigma, v]
    }

    fn row(s: &Sample<1>) -> Vec<f64> {
        vec![
            s.t,
            s.position[0],
            s.stress[0],
            s.velocity[0],
            s.strain[0],
            s.kappa,
            s.damage,
        ]
    }

    fn state<'py>(
        py: Python<'py>,
        sim: &Simulation<1>,
        buffers: &Buffers,
    ) -> PyResult<Bound<'py, PyDict>> {
        let state = sim.state();
        let positions = &sim.body().real.positions;
        let columns = [
            buffers.array(py, state.len(), |a| a.fill(state.time))?,
            buffers.array(py, state.len(), |a| fill_axis(a, positions, 0))?,
            buffers.copy(py, &state.stress()[0])?,
            buffers.copy(py, &state.velocity()[0])?,
            buffers.copy(py, &state.strain()[0])?,
            buffers.copy(py, state.kappa())?,
            buffers.copy(py, state.damage())?,
        ];
        named(py, Self::NAMES.iter().copied(), columns)
    }
}

impl Columns<2> for Plane {
    const NAMES: &'static [&'static str] = &tsph::plane::COLUMNS;
    const EXACT: usize = 8;

    fn exact_row(position: [f64; 2], v: [f64; 2], s: [f64; 4]) -> Vec<f64> {
        [&position[..], &v, &s].concat()
    }

    fn row(s: &Sample<2>) -> Vec<f64> {
        let mut row = vec![s.t];
        row.extend(s.position);
        row.extend(s.velocity);
        row.extend(s.stress);
        row.extend(s.strain);
        row.extend([s.kappa, s.damage]);
        row
    }

    fn state<'py>(
        py: Python<'py>,
        sim: &Simulation<2>,
        buffers: &Buffers,
    ) -> PyResult<Bound<'py, PyDict>> {
        let state = sim.state();
        let positions = &sim.body().real.positions;
        let mut columns = vec![
            buffers.array(py, state.len(), |a| a.fill(state.time))?,
            buffers.array(py, state.len(), |a| fill_axis(a, positions, 0))?,
            buffers.array(py, state.len(), |a| fill_axis(a, positions, 1))?,
        ];
        let fields = state.velocity().iter().map(Vec::as_slice);
        let fields = fields.chain(state.stress().iter().map(Vec::as_slice));
        let fields = fields.chain(state.strain().iter().map(Vec::as_slice));
        for values in fields.chain([state.kappa(), state.damage()]) {
            columns.push(buffers.copy(py, values)?);
        }
        named(py, Self::NAMES.iter().copied(), columns)
    }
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
