//! `World.add_character(params=...)`: the caller's dict of character parameters, by the names
//! of the scenario format and the core's parameter table (`{"mass_kg": 80.0}`, a leg model's
//! as a dotted name `"leg.impulse.restitution"` or nested as a file writes it,
//! `{"leg": {"impulse": {"restitution": 0.2}}}`), read straight into parameters through
//! footwork-embed's one path from names to parameters (`footwork_embed::character_params_from`:
//! the defaults scaled to a given leg, the leg model chosen by the names). A value that is not
//! a number is a `TypeError`; a name the table does not have, or a value out of its range, a
//! `footwork.ParameterError` naming the caller's key and value and the allowed range.

use footwork_embed::{param_key, CharacterParams, EmbedError, ParamError};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

pyo3::create_exception!(
    footwork,
    ParameterError,
    PyValueError,
    "A character parameter the world refuses: an unknown name or a value out of its range. \
     Attributes: `field` (the parameter's name as the caller wrote it, e.g. `mass_kg` or \
     `leg.impulse.restitution`), `value` (the rejected value, a float) and `allowed` (what \
     would be accepted)."
);

/// The `(name, value)` pairs of a parameter dict, nested dicts flattened into dotted names.
fn flatten(dict: &Bound<'_, PyDict>, prefix: &str, out: &mut Vec<(String, f64)>) -> PyResult<()> {
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "add_character: a parameter name is {}, not a str",
                type_name(&k)
            ))
        })?;
        let name = if prefix.is_empty() {
            key
        } else {
            format!("{prefix}.{key}")
        };
        if let Ok(inner) = v.cast::<PyDict>() {
            flatten(inner, &name, out)?;
        } else if let Ok(x) = v.extract::<f64>() {
            // A float, an int, a bool (a flag) or anything with `__float__` (numpy's scalars).
            out.push((name, x));
        } else {
            return Err(PyTypeError::new_err(format!(
                "add_character: params[\"{name}\"] = {}: expected a number (float, int, or a \
                 bool for a flag), not {}",
                repr(&v),
                type_name(&v)
            )));
        }
    }
    Ok(())
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string())
}

fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr().map_or_else(|_| "?".to_string(), |r| r.to_string())
}

/// A `ParameterError` with its attributes.
pub fn parameter_error(py: Python<'_>, field: &str, value: f64, allowed: &str) -> PyErr {
    let err = ParameterError::new_err(format!("`{field}` = {value}: allowed {allowed}"));
    let instance = err.value(py);
    // Setting an attribute on a fresh exception instance cannot fail; should it, the
    // exception still carries its message.
    let _ = instance.setattr("field", field);
    let _ = instance.setattr("value", value);
    let _ = instance.setattr("allowed", allowed);
    err
}

/// The core's parameter error in the caller's terms: the key it names (`param_key`), or the
/// first of the caller's names the table does not have, with the caller's value for it.
pub fn param_error(py: Python<'_>, e: &ParamError, pairs: &[(String, f64)]) -> PyErr {
    let key = param_key(e).map(str::to_string).or_else(|| {
        pairs
            .iter()
            .find(|(name, _)| CharacterParams::spec(name).is_none())
            .map(|(name, _)| name.clone())
    });
    match key {
        Some(key) => {
            let value = pairs
                .iter()
                .rev()
                .find(|(name, _)| *name == key)
                .map_or(e.value, |(_, v)| *v);
            parameter_error(py, &key, value, &e.allowed)
        }
        None => parameter_error(py, &e.field, e.value, &e.allowed),
    }
}

/// The character parameters of a caller's dict (None: the defaults), and the pairs read
/// from it (for the errors of later checks).
pub fn character_params(
    py: Python<'_>,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<(CharacterParams, Vec<(String, f64)>)> {
    let mut pairs = Vec::new();
    if let Some(params) = params {
        flatten(params, "", &mut pairs)?;
    }
    let named: Vec<(&str, f64)> = pairs.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    match footwork_embed::character_params_from(&named) {
        Ok(p) => Ok((p, pairs)),
        Err(e) => Err(param_error(py, &e, &pairs)),
    }
}

/// An embedding-API error of adding a character with `pairs`, in the caller's terms.
pub fn add_error(py: Python<'_>, e: &EmbedError, pairs: &[(String, f64)]) -> PyErr {
    match e {
        EmbedError::Param(p) => param_error(py, p, pairs),
        other => crate::world::embed_error(py, other),
    }
}
