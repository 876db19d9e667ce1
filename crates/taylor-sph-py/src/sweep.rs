//! One run of a sweep, for `taylor_sph.sweep`: the row that `tsph sweep`
//! writes for it, computed by the same code.

use crate::scenario::PyScenario;
use pyo3::prelude::*;
use taylor_sph::with_dimension;
use taylor_sph_io::sweep::{numeric_columns, run_one, STEPS_COLUMN};

/// The columns of a sweep's table after the varied keys and `status`, for a
/// scenario of `dimension` dimensions whose snapshot times are `snapshots`.
#[pyfunction]
pub fn sweep_columns(snapshots: Vec<f64>, dimension: usize) -> Vec<String> {
    numeric_columns(&snapshots, dimension)
}

/// Runs `scenario` to its end with the GIL released and returns its row:
/// the status (`completed`, `diverged: ...`, `refused: ...`) and the numbers
/// under [`sweep_columns`] of the base scenario's `snapshots`: floats, the
/// step count an int, None where missing.
#[pyfunction]
#[pyo3(signature = (scenario, snapshots, *, allow_unstable = false))]
pub fn sweep_row<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    snapshots: Vec<f64>,
    allow_unstable: bool,
) -> (String, Vec<Bound<'py, PyAny>>) {
    let row = py.detach(|| {
        with_dimension!(&scenario.file.scenario, s => {
            run_one(s, Vec::new(), allow_unstable, &snapshots)
        })
    });
    let numbers = row
        .numbers
        .iter()
        .enumerate()
        .map(|(j, n)| match n {
            Some(v) if j == STEPS_COLUMN => {
                let Ok(steps) = (*v as u64).into_pyobject(py);
                steps.into_any()
            }
            Some(v) => {
                let Ok(v) = v.into_pyobject(py);
                v.into_any()
            }
            None => py.None().into_bound(py),
        })
        .collect();
    (row.status, numbers)
}
