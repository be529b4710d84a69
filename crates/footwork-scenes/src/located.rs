//! Errors located in the scenario's text: which TOML path and span each core field of a
//! table came from ([`Spans`]), and the scenario's name and text to report them at a line and
//! column ([`Ctx`]).

use std::fmt::Display;
use std::ops::Range;

use footwork_core::glam::DVec3;
use footwork_core::{ParamError, SimError};
use toml::Spanned;

use crate::error::{ScenarioError, ScenarioErrorKind};
use crate::schema::*;

/// Where the values of one table came from: core field names mapped to TOML paths and spans,
/// so a [`ParamError`] from the core can be reported at the line and column of its value.
pub(crate) struct Spans {
    /// Core name, TOML path, span, and whether an error shows the value as written (a count
    /// the loader had to clamp to give the core) rather than the core's value.
    entries: Vec<(String, String, Range<usize>, bool)>,
    table_path: String,
    table_span: Range<usize>,
}

impl Spans {
    pub(crate) fn new(table_path: impl Into<String>, table_span: Range<usize>) -> Self {
        Self {
            entries: Vec::new(),
            table_path: table_path.into(),
            table_span,
        }
    }

    pub(crate) fn add(
        &mut self,
        core_name: impl Into<String>,
        toml_path: impl Into<String>,
        span: Range<usize>,
    ) {
        self.entries
            .push((core_name.into(), toml_path.into(), span, false));
    }

    /// Registers a value that errors show as written in the text (see `entries`).
    pub(crate) fn add_as_written(
        &mut self,
        core_name: impl Into<String>,
        toml_path: impl Into<String>,
        span: Range<usize>,
    ) {
        self.entries
            .push((core_name.into(), toml_path.into(), span, true));
    }

    /// The TOML path and span of a core field: the longest registered name that is the field
    /// or a prefix of it ending at `.` or `[` (vector components, list items).
    pub(crate) fn lookup(&self, core_field: &str) -> (String, Range<usize>, bool) {
        let best = self
            .entries
            .iter()
            .filter(|(name, _, _, _)| {
                core_field == name
                    || (core_field.starts_with(name.as_str())
                        && matches!(core_field.as_bytes().get(name.len()), Some(b'.' | b'[')))
            })
            .max_by_key(|(name, _, _, _)| name.len());
        match best {
            Some((name, path, span, as_written)) => (
                format!("{path}{}", &core_field[name.len()..]),
                span.clone(),
                *as_written,
            ),
            None => (
                format!(
                    "{}.{}",
                    self.table_path,
                    core_field.rsplit('.').next().unwrap_or(core_field)
                ),
                self.table_span.clone(),
                false,
            ),
        }
    }
}

/// Which of `keys` (a table's key and its aliases, the first the schema's own name) the text
/// writes last before byte `end`, for errors to name the table by the key the user wrote
/// (`slope` rather than `ramp`): a key is a bare or quoted word that an `=` (an inline
/// table, `slope = {...}`) or a `]` (a table header, `[world.terrain.slope]`) follows.
/// Comments are skipped. The first key when none is found.
pub(crate) fn written_key<'k>(text: &str, end: usize, keys: &[&'k str]) -> &'k str {
    let before = text.get(..end).unwrap_or_default();
    let is_word = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
    let mut last: Option<(usize, &'k str)> = None;
    let mut offset = 0;
    for line in before.split_inclusive('\n') {
        // Keys hold no `#`; a `#` starts a comment (or sits in a string, after any key).
        let code = line.split('#').next().unwrap_or_default();
        for key in keys {
            for (at, _) in code.match_indices(key) {
                let open = code[..at].chars().next_back();
                let rest = &code[at + key.len()..];
                let quoted = matches!(open, Some('"' | '\''));
                let rest = if quoted {
                    rest.strip_prefix(['"', '\'']).unwrap_or(" ")
                } else {
                    rest
                };
                let bare_start = open.is_none_or(|c| !is_word(c));
                let closes = rest.trim_start().starts_with(['=', ']']);
                if bare_start && closes && last.is_none_or(|(p, _)| offset + at >= p) {
                    last = Some((offset + at, key));
                }
            }
        }
        offset += line.len();
    }
    last.map_or(keys[0], |(_, key)| key)
}

/// The scenario text and its name, to locate errors.
pub(crate) struct Ctx<'a> {
    /// The scenario's source name (file or built-in).
    pub source_name: &'a str,
    /// Its text.
    pub text: &'a str,
}

pub(crate) fn fmt_value(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else {
        format!("{v}")
    }
}

impl Ctx<'_> {
    pub(crate) fn invalid(
        &self,
        span: Range<usize>,
        field: &str,
        value: impl Display,
        allowed: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::invalid(
            self.source_name,
            self.text,
            Some(span),
            field,
            value.to_string(),
            allowed,
        )
    }

    pub(crate) fn param(&self, spans: &Spans, e: ParamError) -> ScenarioError {
        let (path, span, as_written) = spans.lookup(&e.field);
        let value = match self.text.get(span.clone()) {
            Some(written) if as_written => written.trim().to_string(),
            _ => fmt_value(e.value),
        };
        self.invalid(span, &path, value, e.allowed)
    }

    pub(crate) fn sim(&self, spans: &Spans, e: SimError) -> ScenarioError {
        match e {
            SimError::Param(p) => self.param(spans, p),
            other => {
                let mut err = ScenarioError::new(
                    ScenarioErrorKind::Build,
                    self.source_name,
                    other.to_string(),
                );
                err.location = Some(crate::error::Location::of_offset(
                    self.text,
                    spans.table_span.start,
                ));
                err.field = Some(spans.table_path.clone());
                err
            }
        }
    }

    pub(crate) fn range(
        &self,
        n: &Num,
        field: &str,
        lo: f64,
        hi: f64,
    ) -> Result<f64, ScenarioError> {
        let v = *n.get_ref();
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(self.invalid(
                n.span(),
                field,
                fmt_value(v),
                format!("finite, in [{lo}, {hi}]"),
            ))
        }
    }

    pub(crate) fn int(
        &self,
        n: &Spanned<i64>,
        field: &str,
        lo: i64,
        hi: i64,
    ) -> Result<i64, ScenarioError> {
        let v = *n.get_ref();
        if v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(self.invalid(n.span(), field, v, format!("an integer in [{lo}, {hi}]")))
        }
    }
}

/// Reads an optional number, registering its span under `core_name`.
pub(crate) fn opt(spans: &mut Spans, core_name: &str, path: &str, n: &OptNum, default: f64) -> f64 {
    match n {
        Some(s) => {
            spans.add(core_name, path, s.span());
            *s.get_ref()
        }
        None => default,
    }
}

pub(crate) fn vec3(
    spans: &mut Spans,
    core_name: &str,
    path: &str,
    v: &Option<Vec3>,
    default: DVec3,
) -> DVec3 {
    match v {
        Some(s) => {
            spans.add(core_name, path, s.span());
            DVec3::from_array(*s.get_ref())
        }
        None => default,
    }
}
