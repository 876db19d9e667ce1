//! `taylor_sph.Scenario`: a scenario read from a TOML file, a TOML string or
//! a dict of the same keys, with `tsph`'s checks and messages.

use crate::errors::scenario_error;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use taylor_sph_io::scenario_file::{read_text, ScenarioFile};
use taylor_sph_io::BadInput;

/// A scenario: a bar (1D) or a body in plane strain (2D), with the keys of a
/// `tsph` scenario file (docs/scenario.md).
#[pyclass(name = "Scenario", module = "taylor_sph", frozen)]
#[derive(Clone)]
pub struct PyScenario {
    pub file: ScenarioFile,
}

#[pymethods]
impl PyScenario {
    /// Reads a scenario file; errors name its line and dotted key.
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        let (shown, text) = read_text(&path).map_err(scenario_error)?;
        let file = ScenarioFile::parse(shown, text).map_err(scenario_error)?;
        Ok(Self { file })
    }

    /// Parses a scenario from TOML text; `name` stands for the file in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_toml_str(text: String, name: &str) -> PyResult<Self> {
        let file = ScenarioFile::parse(name.to_string(), text).map_err(scenario_error)?;
        Ok(Self { file })
    }

    /// A scenario from nested dicts with the keys of the file
    /// (`{"bar": {"length": 0.1333, ...}, ...}`); errors name the dotted key
    /// and the line of `to_toml()`.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let table: toml::Table = pythonize::depythonize(d.as_any()).map_err(|e| {
            scenario_error(BadInput::new(format!(
                "<dict>: not a scenario: {e}; give nested dicts of strings, numbers, booleans and lists"
            )))
        })?;
        let text = toml::to_string(&table).map_err(|e| {
            scenario_error(BadInput::new(format!(
                "<dict>: cannot be written as TOML: {e}"
            )))
        })?;
        let file = ScenarioFile::parse("<dict>".to_string(), text).map_err(scenario_error)?;
        Ok(Self { file })
    }

    /// The same scenario with values set at dotted keys, as `tsph --set`:
    /// `scenario.with_values({"kernel.h_over_dx": 0.8})`.
    fn with_values(&self, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut overrides = Vec::with_capacity(values.len());
        for (key, value) in values.iter() {
            let key: String = key.extract()?;
            let value: toml::Value = pythonize::depythonize(&value).map_err(|e| {
                scenario_error(BadInput::at(
                    key.clone(),
                    format!("`{key}`: {e}; give a string, a number, a boolean or a list"),
                ))
            })?;
            overrides.push(format!("{key}={value}"));
        }
        let file = self
            .file
            .clone_with_overrides(&overrides)
            .map_err(scenario_error)?;
        Ok(Self { file })
    }

    /// The scenario as nested dicts, the keys of the file.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let table: toml::Table = self
            .file
            .text
            .parse()
            .map_err(|e| scenario_error(BadInput::new(format!("{e}"))))?;
        Ok(pythonize::pythonize(py, &table)?)
    }

    /// The scenario as TOML text (with the file's comments, where it came
    /// from one): what `tsph run` writes as `scenario.toml`.
    fn to_toml(&self) -> &str {
        &self.file.text
    }

    /// 1 for a bar, 2 for a body in plane strain, 3 for a solid.
    #[getter]
    pub fn dimension(&self) -> usize {
        self.file.scenario.dimension()
    }

    /// The file it was read from, or `<dict>`, `<string>`.
    #[getter]
    fn path(&self) -> &str {
        &self.file.path
    }

    /// Its snapshot times (s): `output.snapshots`.
    #[getter]
    fn snapshots(&self) -> Vec<f64> {
        self.file.scenario.snapshot_times().to_vec()
    }

    /// Its `name`, if it has one.
    #[getter]
    fn name(&self) -> Option<&str> {
        self.file.scenario.name()
    }

    fn __repr__(&self) -> String {
        let name = self.name().map(|n| format!("{n:?}, ")).unwrap_or_default();
        format!(
            "Scenario({name}dimension={}, path={:?})",
            self.dimension(),
            self.file.path
        )
    }

    /// Pickled as its text, for process pools and clusters.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let me = slf.get();
        let from_text = slf.get_type().getattr("from_toml_str")?;
        Ok((from_text, (me.file.text.clone(), me.file.path.clone())))
    }
}
