//! Typed errors of the core: invalid parameters (rejected at construction) and divergence
//! (reported with the step number, never silently reset).

use std::fmt;

/// A parameter was NaN, infinite or outside its allowed range. Nothing was changed.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// Dotted name of the offending field, e.g. `character.mass_kg`.
    pub field: String,
    /// The rejected value (NaN and infinities are kept as they were).
    pub value: f64,
    /// Human-readable allowed range, e.g. `> 0 and finite` or `[0, 1]`.
    pub allowed: String,
}

impl ParamError {
    /// Builds an error for `field` with the rejected `value` and the `allowed` range.
    pub fn new(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid `{}` = {}: allowed {}",
            self.field, self.value, self.allowed
        )
    }
}

impl std::error::Error for ParamError {}

/// The simulation could not continue.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// A state variable became non-finite or exploded past a sane bound at `step`.
    Diverged {
        /// Index of the step (0-based) at which the divergence was detected.
        step: u64,
        /// Which character (index) or body diverged, and what was seen.
        what: String,
    },
    /// A character, box or plank id does not exist in this world.
    UnknownId {
        /// The kind of object looked up (`character`, `box`, `plank`).
        kind: &'static str,
        /// The id that was not found.
        id: usize,
    },
    /// A parameter passed to a world method was invalid.
    Param(ParamError),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Diverged { step, what } => {
                write!(f, "simulation diverged at step {step}: {what}")
            }
            SimError::UnknownId { kind, id } => write!(f, "no {kind} with id {id}"),
            SimError::Param(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for SimError {}

impl From<ParamError> for SimError {
    fn from(e: ParamError) -> Self {
        SimError::Param(e)
    }
}

/// Checks that `value` is finite and within `[lo, hi]`.
pub(crate) fn check_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            value,
            format!("finite, in [{lo}, {hi}]"),
        ))
    }
}

/// Checks that `value` is finite and strictly positive and at most `hi`.
pub(crate) fn check_positive(field: &str, value: f64, hi: f64) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 && value <= hi {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            value,
            format!("finite, in (0, {hi}]"),
        ))
    }
}

/// Checks that every component of a vector is finite and its length is at most `max_len`.
pub(crate) fn check_vec(field: &str, v: glam::DVec3, max_len: f64) -> Result<(), ParamError> {
    for (axis, c) in [("x", v.x), ("y", v.y), ("z", v.z)] {
        if !c.is_finite() || c.abs() > max_len {
            return Err(ParamError::new(
                format!("{field}.{axis}"),
                c,
                format!("finite, |value| <= {max_len}"),
            ));
        }
    }
    Ok(())
}
