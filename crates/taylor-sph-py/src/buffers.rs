//! The memory of the arrays that `fields()` returns, taken back when NumPy
//! frees them and reused by the next call.
//!
//! A copy of a large state into new memory costs the kernel's page faults as
//! much as the copy: the C library hands a freed array of a few megabytes
//! back to the kernel, and the next one comes as fresh pages to be cleared
//! (docs/python.md, "Speed"). Each array here views the memory of a
//! [`Column`], a Python object NumPy keeps as the array's base; when the last
//! array or view of it goes, the column's memory returns to its [`Buffers`],
//! where the next `fields()` finds it.

use numpy::ndarray::ArrayView1;
use numpy::PyArray1;
use pyo3::prelude::*;
use std::sync::{Arc, Mutex, PoisonError};

/// How many freed columns a [`Buffers`] keeps: the columns of one call of
/// `fields()` of a body in plane strain (13) and a few more.
const KEPT: usize = 16;

/// The freed columns of one simulation, ready for reuse.
#[derive(Debug, Clone, Default)]
pub struct Buffers(Arc<Mutex<Vec<Vec<f64>>>>);

impl Buffers {
    /// A NumPy array of `len` values, written by `fill` (which writes every
    /// value) into memory that an earlier array freed, if one of at least
    /// that size was kept.
    pub fn array<'py>(
        &self,
        py: Python<'py>,
        len: usize,
        fill: impl FnOnce(&mut [f64]),
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let kept = {
            let mut free = self.0.lock().unwrap_or_else(PoisonError::into_inner);
            free.iter()
                .position(|v| v.capacity() >= len)
                .map(|k| free.swap_remove(k))
        };
        // A kept buffer keeps its length: only what it lacks is zeroed before
        // `fill` writes every value.
        let mut values = kept.unwrap_or_default();
        values.truncate(len);
        values.resize(len, 0.0);
        fill(&mut values);
        let column = Bound::new(
            py,
            Column {
                values,
                buffers: self.clone(),
            },
        )?;
        let values = column.get().values.as_ptr();
        // SAFETY: the array views the column's `len` values, which stay where
        // they are (the column is frozen) as long as the column lives, and
        // NumPy keeps the column as the array's base for as long as the array
        // or a view of it lives.
        Ok(unsafe {
            let view = ArrayView1::from_shape_ptr(len, values);
            PyArray1::borrow_from_array(&view, column.into_any())
        })
    }

    /// A NumPy array holding a copy of `values`, as [`Buffers::array`].
    pub fn copy<'py>(
        &self,
        py: Python<'py>,
        values: &[f64],
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.array(py, values.len(), |a| a.copy_from_slice(values))
    }

    /// Keeps `values` for a later array, unless [`KEPT`] are kept already.
    fn give_back(&self, values: Vec<f64>) {
        let mut free = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if free.len() < KEPT {
            free.push(values);
        }
    }
}

/// The memory of one array of `fields()`, the array's base object.
#[pyclass(frozen, module = "taylor_sph")]
struct Column {
    values: Vec<f64>,
    buffers: Buffers,
}

impl Drop for Column {
    fn drop(&mut self) {
        self.buffers.give_back(std::mem::take(&mut self.values));
    }
}
