//! The extension module `taylor_sph._core` of the Python package
//! `taylor_sph`: scenarios, simulations and sweep rows over the library
//! ([`taylor_sph`]) and the front end ([`tsph`]), with no physics of its own.
//! The package's Python part (`python/taylor_sph/`) holds the exceptions and
//! the sweeps.

mod buffers;
mod columns;
mod errors;
mod progress;
mod scenario;
mod simulation;
mod sweep;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_function(wrap_pyfunction!(sweep::sweep_columns, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_row, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
