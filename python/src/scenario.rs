//! `footwork.Scenario`: a validated scenario (the TOML text and the name errors use for it),
//! edited field by field through the TOML document and re-validated by the scenes loader.

use std::path::PathBuf;

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use toml_edit::{DocumentMut, Item, Value};

use crate::edit::{self, PathError, PathStep};
use crate::errors::{scenario_error, scenario_error_parts};

/// A scenario: the world, its characters, their commands and pushes, the duration and the
/// expectations, as the scenario file format describes them (`scenarios/README.md`).
///
/// Build one with `Scenario.builtin(name)`, `Scenario.from_toml(text)` or
/// `Scenario.from_file(path)`; change a value with `set("characters[0].mass_kg", 80.0)`; run it
/// with `run()`, or get its live world with `world()`. Scenarios pickle (as their text), so they
/// travel to worker processes and Ray tasks.
#[pyclass(module = "footwork")]
#[derive(Clone)]
pub struct Scenario {
    /// The validated scenario of the scenes crate.
    pub inner: footwork_scenes::Scenario,
}

impl Scenario {
    /// Parses and validates `text`, mapping the loader's error to `ScenarioError`.
    pub fn parse(py: Python<'_>, text: &str, source: &str) -> PyResult<Self> {
        footwork_scenes::parse(text, source)
            .map(|inner| Self { inner })
            .map_err(|e| scenario_error(py, &e))
    }

    fn document(&self) -> DocumentMut {
        // The text passed the loader, so it is valid TOML.
        self.inner
            .text
            .parse::<DocumentMut>()
            .expect("a validated scenario is valid TOML")
    }

    /// The scenario with `path` set to `value`, validated by the loader.
    fn with_value(&self, py: Python<'_>, path: &str, value: &Bound<'_, PyAny>) -> PyResult<Self> {
        let steps = edit::parse_path(path).map_err(|e| path_error(py, &self.inner, e, value))?;
        let toml_value = to_toml(value, path)?;
        let mut doc = self.document();
        edit::set(&mut doc, &steps, toml_value)
            .map_err(|e| path_error(py, &self.inner, e, value))?;
        Self::parse(py, &doc.to_string(), &self.inner.source_name)
    }
}

fn path_error(
    py: Python<'_>,
    scenario: &footwork_scenes::Scenario,
    e: PathError,
    value: &Bound<'_, PyAny>,
) -> PyErr {
    let shown = value
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into());
    scenario_error_parts(
        py,
        &format!(
            "{}: field `{}` = {shown}: allowed {}",
            scenario.source_name, e.at, e.allowed
        ),
        "schema",
        &scenario.source_name,
        None,
        Some(&e.at),
        Some(&shown),
        Some(&e.allowed),
    )
}

/// Converts a Python value (bool, int, float, str, list/tuple, dict, numpy scalars and
/// arrays) into a TOML value. NaN and infinities are a `ValueError` naming `path`.
pub fn to_toml(value: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    if value.is_instance_of::<PyBool>() {
        return Ok(Value::from(value.extract::<bool>()?));
    }
    if value.is_instance_of::<PyFloat>() {
        return float(value.extract::<f64>()?, path);
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(Value::from(value.extract::<i64>()?));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(Value::from(s.extract::<String>()?));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut table = toml_edit::InlineTable::new();
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            table.insert(&key, to_toml(&v, &format!("{path}.{key}"))?);
        }
        return Ok(Value::InlineTable(table));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        return array(value, path);
    }
    // numpy scalars and arrays: an integer (`__index__`), a number (`__float__`), a sequence.
    if value.hasattr("__index__")? {
        if let Ok(i) = value.extract::<i64>() {
            return Ok(Value::from(i));
        }
    }
    if value.hasattr("shape")? && value.hasattr("tolist")? {
        let plain = value.call_method0("tolist")?;
        return to_toml(&plain, path);
    }
    if let Ok(f) = value.extract::<f64>() {
        return float(f, path);
    }
    Err(PyValueError::new_err(format!(
        "field `{path}`: cannot write a {} into a scenario (allowed: bool, int, float, str, list, dict)",
        value.get_type().name()?
    )))
}

fn float(f: f64, path: &str) -> PyResult<Value> {
    if f.is_finite() {
        Ok(Value::from(f))
    } else {
        Err(PyValueError::new_err(format!(
            "field `{path}` = {f}: allowed a finite number"
        )))
    }
}

fn array(value: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    let mut out = toml_edit::Array::new();
    for (i, v) in value.try_iter()?.enumerate() {
        out.push(to_toml(&v?, &format!("{path}[{i}]"))?);
    }
    Ok(Value::Array(out))
}

/// A TOML item as a Python value (tables as dicts, arrays as lists).
fn to_python(py: Python<'_>, item: &Item) -> PyResult<Py<PyAny>> {
    match item {
        Item::None => Ok(py.None()),
        Item::Value(v) => value_to_python(py, v),
        Item::Table(t) => {
            let d = PyDict::new(py);
            for (k, v) in t.iter() {
                d.set_item(k, to_python(py, v)?)?;
            }
            Ok(d.into_any().unbind())
        }
        Item::ArrayOfTables(a) => {
            let l = PyList::empty(py);
            for t in a.iter() {
                l.append(to_python(py, &Item::Table(t.clone()))?)?;
            }
            Ok(l.into_any().unbind())
        }
    }
}

fn value_to_python(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::String(s) => s.value().into_pyobject(py)?.into_any().unbind(),
        Value::Integer(i) => i.value().into_pyobject(py)?.into_any().unbind(),
        Value::Float(f) => f.value().into_pyobject(py)?.into_any().unbind(),
        Value::Boolean(b) => b.value().into_pyobject(py)?.to_owned().into_any().unbind(),
        Value::Datetime(d) => d.value().to_string().into_pyobject(py)?.into_any().unbind(),
        Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a.iter() {
                l.append(value_to_python(py, x)?)?;
            }
            l.into_any().unbind()
        }
        Value::InlineTable(t) => {
            let d = PyDict::new(py);
            for (k, x) in t.iter() {
                d.set_item(k, value_to_python(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

#[pymethods]
impl Scenario {
    /// `Scenario(text, source="<string>")`: the same as `Scenario.from_toml`.
    #[new]
    #[pyo3(signature = (text, source = "<string>"))]
    fn new(py: Python<'_>, text: &str, source: &str) -> PyResult<Self> {
        Self::parse(py, text, source)
    }

    /// A built-in scenario by name (see `footwork.builtins()`).
    #[staticmethod]
    fn builtin(py: Python<'_>, name: &str) -> PyResult<Self> {
        footwork_scenes::builtin(name)
            .map(|inner| Self { inner })
            .map_err(|e| scenario_error(py, &e))
    }

    /// A scenario from TOML text; `source` is how errors name it.
    #[staticmethod]
    #[pyo3(signature = (text, source = "<string>"))]
    fn from_toml(py: Python<'_>, text: &str, source: &str) -> PyResult<Self> {
        Self::parse(py, text, source)
    }

    /// A scenario from a TOML file; errors name the path. A missing or unreadable file is an
    /// `OSError`.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            PyOSError::new_err(format!(
                "cannot read scenario file `{}`: {e}",
                path.display()
            ))
        })?;
        Self::parse(py, &text, &path.to_string_lossy())
    }

    /// Sets one field, e.g. `set("characters[0].mass_kg", 80.0)` or
    /// `set("world.terrain[0].stairs.rise_m", 0.12)`. The edited text is validated exactly as a
    /// file is: a bad value raises `ScenarioError` (with the line, field, value and allowed
    /// range) and leaves the scenario unchanged. NaN and infinities raise `ValueError`.
    fn set(&mut self, py: Python<'_>, path: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        *self = self.with_value(py, path, value)?;
        Ok(())
    }

    /// A copy with every `path: value` of `values` set (in order), validated once each.
    fn with_values(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut out = self.clone();
        for (k, v) in values.iter() {
            let path: String = k.extract()?;
            out = out.with_value(py, &path, &v)?;
        }
        Ok(out)
    }

    /// The value the file writes at `path` (tables as dicts), or `default` when the file
    /// leaves it to its default.
    #[pyo3(signature = (path, default = None))]
    fn get(&self, py: Python<'_>, path: &str, default: Option<Py<PyAny>>) -> PyResult<Py<PyAny>> {
        let steps: Vec<PathStep> = edit::parse_path(path)
            .map_err(|e| PyValueError::new_err(format!("`{}`: {}", e.at, e.allowed)))?;
        match edit::get(&self.document(), &steps) {
            Some(item) => to_python(py, &item),
            None => Ok(default.unwrap_or_else(|| py.None())),
        }
    }

    /// Runs the scenario to its end (without the GIL) and returns its `RunResult`: the
    /// summary, the trajectories, the poses, and `write(dir)` for the command's files.
    /// `character` (a `.glb`, `.gltf` or `.bvh` path, or such a file's bytes) is a
    /// user's rig, as `footwork run --character`: the characters are sized from it where the
    /// scenario does not set their leg, hips and foot, and `write(dir)` also writes
    /// `character.glb` (the rig with one animation per animated character) and a BVH per
    /// character on the rig's skeleton; `bone_map` a path to its TOML bone map (None: the
    /// bones found by name). A bad rig raises `ValueError` before anything runs.
    #[pyo3(signature = (character = None, bone_map = None))]
    fn run(
        &self,
        py: Python<'_>,
        character: Option<&Bound<'_, PyAny>>,
        bone_map: Option<PathBuf>,
    ) -> PyResult<crate::run::RunResult> {
        let rig = match character {
            Some(c) if !c.is_none() => {
                let (rig, file) = crate::rig::character_rig(c, bone_map.as_deref())?;
                Some((std::sync::Arc::new(rig), file))
            }
            _ => None,
        };
        crate::run::RunResult::run(py, self, rig)
    }

    /// The live world of this scenario at time 0: terrain, bridge, boxes, characters and
    /// their timed commands (see `World`).
    fn world(&self, py: Python<'_>) -> PyResult<crate::world::World> {
        footwork_embed::Simulation::from_scenario(&self.inner)
            .map(crate::world::World::from_simulation)
            .map_err(|e| crate::world::embed_error(py, &e))
    }

    /// A copy of this scenario.
    fn copy(&self) -> Self {
        self.clone()
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The scenario's description.
    #[getter]
    fn description(&self) -> String {
        self.inner.description.clone()
    }

    /// Where it came from: a file path, `builtin:NAME` or `<string>`.
    #[getter]
    fn source(&self) -> String {
        self.inner.source_name.clone()
    }

    /// The TOML text (with every `set` applied).
    fn to_toml(&self) -> String {
        self.inner.text.clone()
    }

    /// Simulated duration, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        *self.inner.file.duration_s.get_ref()
    }

    /// Number of characters.
    #[getter]
    fn character_count(&self) -> usize {
        self.inner.file.characters.get_ref().len()
    }

    fn __getnewargs__(&self) -> (String, String) {
        (self.inner.text.clone(), self.inner.source_name.clone())
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner.text == other.inner.text && self.inner.source_name == other.inner.source_name
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, source={:?}, characters={}, duration_s={})",
            self.inner.name,
            self.inner.source_name,
            self.character_count(),
            self.duration_s()
        )
    }
}

/// The names of the built-in scenarios, in a fixed order.
#[pyfunction]
pub fn builtins() -> Vec<&'static str> {
    footwork_scenes::builtin_names()
}
