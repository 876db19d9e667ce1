//! The exceptions of the package, defined in Python (`taylor_sph/_errors.py`)
//! so that they carry attributes: `ScenarioError.key`, `RunError.state`.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use taylor_sph_io::BadInput;

/// An instance of the exception class `name` of `taylor_sph._errors`, made
/// with `args`; if that fails, the error that made it fail.
fn exception<'py>(py: Python<'py>, name: &str, args: impl pyo3::call::PyCallArgs<'py>) -> PyErr {
    let made = py
        .import("taylor_sph._errors")
        .and_then(|m| m.getattr(name))
        .and_then(|class| class.call1(args));
    match made {
        Ok(value) => PyErr::from_value(value),
        Err(e) => e,
    }
}

/// `ScenarioError(message, key)`: the message of `tsph`, the dotted key where
/// one is at fault.
pub fn scenario_error(e: BadInput) -> PyErr {
    Python::attach(|py| exception(py, "ScenarioError", (e.message, e.key)))
}

/// `RunError(message, state, step, t)`: a run that failed, with the fields of
/// its last good state.
pub fn run_error<'py>(
    py: Python<'py>,
    message: String,
    state: Bound<'py, PyDict>,
    step: u64,
    t: f64,
) -> PyErr {
    exception(py, "RunError", (message, state, step, t))
}

/// `CheckpointError(message)`: a file that is not a checkpoint of this
/// package, or not of a run it can restore.
pub fn checkpoint_error(message: String) -> PyErr {
    Python::attach(|py| exception(py, "CheckpointError", (message,)))
}
