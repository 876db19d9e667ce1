//! `taylor_sph.Scenario`: a scenario read from a TOML file, a TOML string or
//! a dict of the same keys, with `tsph`'s checks and messages.

use crate::errors::scenario_error;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use taylor_sph::scenario::PlaneScenario;
use taylor_sph::Scenario;
use tsph::scenario_file::{is_plane_text, read_text, ScenarioFile};

/// A bar (1D) or a body in plane strain (2D), with the text it was read from.
#[derive(Clone)]
pub enum Kind {
    /// A bar: `[bar]`.
    Bar(ScenarioFile<Scenario>),
    /// A body in plane strain: `[body]`.
    Plane(ScenarioFile<PlaneScenario>),
}

impl Kind {
    /// Parses `text`, its errors placed as in a file named `shown`: a body
    /// if it has a `[body]` table, else a bar.
    pub fn parse(shown: String, text: String) -> PyResult<Self> {
        let kind = if is_plane_text(&text) {
            ScenarioFile::parse(shown, text).map(Kind::Plane)
        } else {
            ScenarioFile::parse(shown, text).map(Kind::Bar)
        };
        kind.map_err(scenario_error)
    }

    /// The scenario's TOML text.
    pub fn text(&self) -> &str {
        match self {
            Kind::Bar(f) => &f.text,
            Kind::Plane(f) => &f.text,
        }
    }

    /// Where it was read from, as messages name it.
    pub fn path(&self) -> &str {
        match self {
            Kind::Bar(f) => &f.path,
            Kind::Plane(f) => &f.path,
        }
    }

    /// 1 for a bar, 2 for a body.
    pub fn dimension(&self) -> usize {
        match self {
            Kind::Bar(_) => 1,
            Kind::Plane(_) => 2,
        }
    }

    /// Its snapshot times (s).
    pub fn snapshot_times(&self) -> &[f64] {
        match self {
            Kind::Bar(f) => &f.scenario.output.snapshots,
            Kind::Plane(f) => &f.scenario.output.snapshots,
        }
    }

    /// The same scenario with `key=value` overrides, as `tsph --set`.
    pub fn with_overrides(&self, overrides: &[String]) -> PyResult<Self> {
        match self {
            Kind::Bar(f) => f.clone_with_overrides(overrides).map(Kind::Bar),
            Kind::Plane(f) => f.clone_with_overrides(overrides).map(Kind::Plane),
        }
        .map_err(scenario_error)
    }
}

/// A scenario: a bar (1D) or a body in plane strain (2D), with the keys of a
/// `tsph` scenario file (docs/scenario.md).
#[pyclass(name = "Scenario", module = "taylor_sph", frozen)]
#[derive(Clone)]
pub struct PyScenario {
    pub kind: Kind,
}

#[pymethods]
impl PyScenario {
    /// Reads a scenario file; errors name its line and dotted key.
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        let (shown, text) = read_text(&path).map_err(scenario_error)?;
        Ok(Self {
            kind: Kind::parse(shown, text)?,
        })
    }

    /// Parses a scenario from TOML text; `name` stands for the file in messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_toml_str(text: String, name: &str) -> PyResult<Self> {
        Ok(Self {
            kind: Kind::parse(name.to_string(), text)?,
        })
    }

    /// A scenario from nested dicts with the keys of the file
    /// (`{"bar": {"length": 0.1333, ...}, ...}`); errors name the dotted key
    /// and the line of `to_toml()`.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let table: toml::Table = pythonize::depythonize(d.as_any()).map_err(|e| {
            scenario_error(tsph::cli::BadInput::new(format!(
                "<dict>: not a scenario: {e}; give nested dicts of strings, numbers, booleans and lists"
            )))
        })?;
        let text = toml::to_string(&table).map_err(|e| {
            scenario_error(tsph::cli::BadInput::new(format!(
                "<dict>: cannot be written as TOML: {e}"
            )))
        })?;
        Ok(Self {
            kind: Kind::parse("<dict>".to_string(), text)?,
        })
    }

    /// The same scenario with values set at dotted keys, as `tsph --set`:
    /// `scenario.with_values({"kernel.h_over_dx": 0.8})`.
    fn with_values(&self, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut overrides = Vec::with_capacity(values.len());
        for (key, value) in values.iter() {
            let key: String = key.extract()?;
            let value: toml::Value = pythonize::depythonize(&value).map_err(|e| {
                scenario_error(tsph::cli::BadInput::at(
                    key.clone(),
                    format!("`{key}`: {e}; give a string, a number, a boolean or a list"),
                ))
            })?;
            overrides.push(format!("{key}={value}"));
        }
        Ok(Self {
            kind: self.kind.with_overrides(&overrides)?,
        })
    }

    /// The scenario as nested dicts, the keys of the file.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let table: toml::Table = self
            .kind
            .text()
            .parse()
            .map_err(|e| scenario_error(tsph::cli::BadInput::new(format!("{e}"))))?;
        Ok(pythonize::pythonize(py, &table)?)
    }

    /// The scenario as TOML text (with the file's comments, where it came
    /// from one): what `tsph run` writes as `scenario.toml`.
    fn to_toml(&self) -> &str {
        self.kind.text()
    }

    /// 1 for a bar, 2 for a body in plane strain.
    #[getter]
    fn dimension(&self) -> usize {
        self.kind.dimension()
    }

    /// The file it was read from, or `<dict>`, `<string>`.
    #[getter]
    fn path(&self) -> &str {
        self.kind.path()
    }

    /// Its snapshot times (s): `output.snapshots`.
    #[getter]
    fn snapshots(&self) -> Vec<f64> {
        self.kind.snapshot_times().to_vec()
    }

    /// Its `name`, if it has one.
    #[getter]
    fn name(&self) -> Option<&str> {
        match &self.kind {
            Kind::Bar(f) => f.scenario.name.as_deref(),
            Kind::Plane(f) => f.scenario.name.as_deref(),
        }
    }

    fn __repr__(&self) -> String {
        let name = self.name().map(|n| format!("{n:?}, ")).unwrap_or_default();
        format!(
            "Scenario({name}dimension={}, path={:?})",
            self.kind.dimension(),
            self.kind.path()
        )
    }

    /// Pickled as its text, for process pools and clusters.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let me = slf.get();
        let from_text = slf.get_type().getattr("from_toml_str")?;
        Ok((
            from_text,
            (me.kind.text().to_string(), me.kind.path().to_string()),
        ))
    }
}
