//! Python exceptions: `footwork.ScenarioError` (a `ValueError` carrying `line`, `column`,
//! `field`, `value`, `allowed`, `kind`, `source`) and the mapping of the core's errors.

use footwork_scenes::{ScenarioError as RustScenarioError, ScenarioErrorKind};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    footwork,
    ScenarioError,
    PyValueError,
    "A scenario that does not parse or validate. Attributes: `line`, `column` (1-based, in the \
     scenario text, or None), `field` (dotted path such as `characters[0].mass_kg`, or None), \
     `value` (the rejected value as text, or None), `allowed` (what would be accepted, or None), \
     `kind` (`syntax`, `schema`, `invalid`, `unknown_scenario`, `build`) and `source` (the file \
     path or `builtin:NAME`). `str(e)` reads `source:line:col: field `x` = value: allowed ...`."
);

pyo3::create_exception!(
    footwork,
    SimulationError,
    PyRuntimeError,
    "The simulation could not go on (a diverged state, an unknown character id)."
);

/// The lower-case name of an error kind, as Python sees it.
fn kind_name(kind: ScenarioErrorKind) -> &'static str {
    match kind {
        ScenarioErrorKind::Syntax => "syntax",
        ScenarioErrorKind::Schema => "schema",
        ScenarioErrorKind::Invalid => "invalid",
        ScenarioErrorKind::UnknownScenario => "unknown_scenario",
        ScenarioErrorKind::Build => "build",
    }
}

/// Builds a `ScenarioError` with each part of the loader's error as an attribute.
pub fn scenario_error(py: Python<'_>, e: &RustScenarioError) -> PyErr {
    scenario_error_parts(
        py,
        &e.to_string(),
        kind_name(e.kind),
        &e.source_name,
        e.location.map(|l| (l.line, l.column)),
        e.field.as_deref(),
        e.value.as_deref(),
        e.allowed.as_deref(),
    )
}

/// Builds a `ScenarioError` from its parts (for errors found before the loader sees the text,
/// such as a field path that names no table).
#[allow(clippy::too_many_arguments)]
pub fn scenario_error_parts(
    py: Python<'_>,
    message: &str,
    kind: &str,
    source: &str,
    location: Option<(usize, usize)>,
    field: Option<&str>,
    value: Option<&str>,
    allowed: Option<&str>,
) -> PyErr {
    let err = ScenarioError::new_err(message.to_string());
    let instance = err.value(py);
    let set = |name: &str, v: Option<Py<PyAny>>| {
        // Setting an attribute on a fresh exception instance cannot fail; should it, the
        // exception still carries its message.
        let _ = instance.setattr(name, v.unwrap_or_else(|| py.None()));
    };
    let text = |s: Option<&str>| s.map(|s| s.into_pyobject(py).unwrap().into_any().unbind());
    set("kind", text(Some(kind)));
    set("source", text(Some(source)));
    set(
        "line",
        location.map(|(l, _)| l.into_pyobject(py).unwrap().into_any().unbind()),
    );
    set(
        "column",
        location.map(|(_, c)| c.into_pyobject(py).unwrap().into_any().unbind()),
    );
    set("field", text(field));
    set("value", text(value));
    set("allowed", text(allowed));
    err
}
