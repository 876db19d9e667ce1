//! What reports a run's progress from Python: nothing, a line on stderr, or a
//! callable of the user's.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyBool;
use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// The `progress` argument of `run()` and `advance()`.
pub enum Progress {
    /// `False`: nothing.
    Quiet,
    /// `True`: a line on stderr ([`Line`]).
    Line,
    /// A callable, called as `progress(step, total_steps)` after every step,
    /// from the thread that steps, with the GIL.
    Call(Py<PyAny>),
}

impl Progress {
    /// Reads `progress=`: a bool or a callable.
    pub fn from_arg(arg: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(on) = arg.cast::<PyBool>() {
            return Ok(if on.is_true() {
                Self::Line
            } else {
                Self::Quiet
            });
        }
        if arg.is_callable() {
            return Ok(Self::Call(arg.clone().unbind()));
        }
        Err(PyTypeError::new_err(format!(
            "progress: expected True, False or a callable progress(step, total_steps), \
             got {}",
            arg.get_type().name()?
        )))
    }

    /// The callable, if `progress` is one.
    pub fn call(&self) -> Option<&Py<PyAny>> {
        match self {
            Self::Call(f) => Some(f),
            _ => None,
        }
    }
}

/// A progress line on stderr, for runs started with `progress=True`: from a
/// second into the run, redrawn at each look for Ctrl-C, only on a terminal.
pub struct Line {
    total: u64,
    start: Instant,
    drawn: bool,
}

impl Line {
    pub fn new(total: u64) -> Self {
        Self {
            total,
            start: Instant::now(),
            drawn: false,
        }
    }

    /// Shows `step` of the total, once the run has lasted a second.
    pub fn show(&mut self, step: u64) {
        let mut err = std::io::stderr().lock();
        if self.start.elapsed() < Duration::from_secs(1) || !err.is_terminal() {
            return;
        }
        let elapsed = self.start.elapsed().as_secs_f64();
        let _ = write!(err, "\r{step}/{} steps ({elapsed:.0} s)", self.total);
        let _ = err.flush();
        self.drawn = true;
    }

    /// Removes the line.
    pub fn clear(self) {
        if self.drawn {
            let _ = write!(std::io::stderr(), "\r\x1b[2K");
        }
    }
}
