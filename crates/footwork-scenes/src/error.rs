//! Typed scenario errors that point at the offending text: `path:line:col: field `x` = value:
//! allowed ...`.

use std::fmt;
use std::ops::Range;

/// What went wrong with a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScenarioErrorKind {
    /// The text is not valid TOML.
    Syntax,
    /// Valid TOML that does not fit the schema: an unknown field, a wrong type, a missing
    /// field, an unknown variant.
    Schema,
    /// A value of the right type outside its allowed range (NaN, negative mass, zero dt...).
    Invalid,
    /// No built-in scenario has this name.
    UnknownScenario,
    /// The simulation could not be built from valid parameters.
    Build,
}

/// A 1-based line and column (in characters) in the scenario text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line number, starting at 1.
    pub line: usize,
    /// Column number in characters, starting at 1.
    pub column: usize,
}

impl Location {
    /// The location of byte offset `offset` in `text` (clamped to the text).
    pub fn of_offset(text: &str, offset: usize) -> Self {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = text[line_start..offset].chars().count() + 1;
        Self { line, column }
    }
}

/// A scenario could not be parsed, validated or built. `Display` gives one line:
/// `source:line:col: field `name` = value: allowed range` (parts that are unknown are left out).
/// The details are boxed (a `Result` stays small) and readable through `Deref`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    details: Box<ScenarioErrorDetails>,
}

impl std::ops::Deref for ScenarioError {
    type Target = ScenarioErrorDetails;
    fn deref(&self) -> &ScenarioErrorDetails {
        &self.details
    }
}

impl std::ops::DerefMut for ScenarioError {
    fn deref_mut(&mut self) -> &mut ScenarioErrorDetails {
        &mut self.details
    }
}

impl From<ScenarioErrorDetails> for ScenarioError {
    fn from(details: ScenarioErrorDetails) -> Self {
        Self {
            details: Box::new(details),
        }
    }
}

/// What a [`ScenarioError`] knows.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioErrorDetails {
    /// What kind of problem this is.
    pub kind: ScenarioErrorKind,
    /// Display name of the scenario text (a file path or `builtin:NAME`).
    pub source_name: String,
    /// Where in the text, if known.
    pub location: Option<Location>,
    /// Dotted path of the offending field, e.g. `characters[0].mass_kg`, if known.
    pub field: Option<String>,
    /// The rejected value as written or as understood, if known.
    pub value: Option<String>,
    /// What would have been accepted, if known.
    pub allowed: Option<String>,
    /// A description of the problem (for syntax and schema errors, the parser's words).
    pub message: String,
}

impl ScenarioError {
    /// An error of `kind` with `message` and nothing located yet.
    pub fn new(kind: ScenarioErrorKind, source_name: &str, message: impl Into<String>) -> Self {
        ScenarioErrorDetails {
            kind,
            source_name: source_name.to_string(),
            location: None,
            field: None,
            value: None,
            allowed: None,
            message: message.into(),
        }
        .into()
    }

    /// A range error for `field` = `value` located at `span` of `text`.
    pub(crate) fn invalid(
        source_name: &str,
        text: &str,
        span: Option<Range<usize>>,
        field: &str,
        value: impl Into<String>,
        allowed: impl Into<String>,
    ) -> Self {
        let value = value.into();
        let allowed = allowed.into();
        ScenarioErrorDetails {
            kind: ScenarioErrorKind::Invalid,
            source_name: source_name.to_string(),
            location: span.map(|s| Location::of_offset(text, s.start)),
            field: Some(field.to_string()),
            message: format!("invalid value {value}, allowed {allowed}"),
            value: Some(value),
            allowed: Some(allowed),
        }
        .into()
    }

    /// Converts a TOML parse or schema error, locating it and naming the field it is in.
    /// `path` is where the deserializer was when it failed (from `serde_path_to_error`):
    /// the field is named from it, not from the text around the error.
    pub(crate) fn from_toml(
        source_name: &str,
        text: &str,
        err: &toml::de::Error,
        path: &serde_path_to_error::Path,
    ) -> Self {
        let mut message = err.message().trim().replace('\n', "; ");
        let span = err.span();
        if message.is_empty() {
            // The parser gives no words for some syntax errors (a control character, a bare
            // carriage return): say what is at the place.
            let mut at = span
                .as_ref()
                .map_or(text.len(), |s| s.start.min(text.len()));
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            message = match text.get(at..).and_then(|t| t.chars().next()) {
                Some(c) => format!("invalid TOML: unexpected character {c:?}"),
                None => "invalid TOML: unexpected end of the text".to_string(),
            };
        }
        let kind = if is_schema_message(&message) {
            ScenarioErrorKind::Schema
        } else {
            ScenarioErrorKind::Syntax
        };
        let mut field = None;
        if kind == ScenarioErrorKind::Schema {
            let table = toml_path(path);
            // An unknown key or variant is named by its own path, inside the table that has it
            // (the path may end at the table or at the key).
            let unknown = ["unknown field `", "unknown variant `"]
                .iter()
                .find_map(|p| message.strip_prefix(p))
                .and_then(|rest| rest.split('`').next())
                .filter(|key| table != *key && !table.ends_with(&format!(".{key}")))
                .map(str::to_string);
            field = match (unknown, table.is_empty()) {
                (Some(key), true) => Some(key),
                (Some(key), false) => Some(format!("{table}.{key}")),
                (None, false) => Some(table),
                (None, true) => None,
            };
            // A top-level table that is missing is named as the file writes it.
            if field.is_none() && message == "missing field `characters`" {
                message = "missing [[characters]]: a scenario needs at least one character table"
                    .to_string();
            }
        }
        let value = match (&span, kind) {
            (Some(s), ScenarioErrorKind::Schema) if message.starts_with("invalid") => text
                .get(s.clone())
                .map(|v| v.trim().to_string())
                .filter(|v| !v.is_empty() && v.len() < 80),
            _ => None,
        };
        ScenarioErrorDetails {
            kind,
            source_name: source_name.to_string(),
            location: span.map(|s| Location::of_offset(text, s.start)),
            field,
            value,
            allowed: None,
            message,
        }
        .into()
    }
}

/// The dotted TOML path of a deserializer path, e.g. `characters[1].random_pushes`: tables by
/// key, arrays by index, leaving out the wrappers that keep spans (`toml::Spanned`'s private
/// fields) and the enum variant markers.
fn toml_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path {
        match segment {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } if key.starts_with("$__serde_spanned_private") => {}
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Unknown => {}
        }
    }
    out
}

fn is_schema_message(message: &str) -> bool {
    [
        "unknown field",
        "unexpected keys",
        "invalid type",
        "invalid value",
        "invalid length",
        "missing field",
        "unknown variant",
        "wanted exactly 1 element",
    ]
    .iter()
    .any(|p| message.starts_with(p))
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source_name)?;
        if let Some(l) = self.location {
            write!(f, ":{}:{}", l.line, l.column)?;
        }
        write!(f, ": ")?;
        match (&self.field, &self.value, &self.allowed) {
            (Some(field), Some(value), Some(allowed)) => {
                write!(f, "field `{field}` = {value}: allowed {allowed}")
            }
            (Some(field), _, _) => write!(f, "field `{field}`: {}", self.message),
            _ => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for ScenarioError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_counts_lines_and_characters_from_one() {
        let t = "a = 1\nbé = 2\n";
        assert_eq!(Location::of_offset(t, 0), Location { line: 1, column: 1 });
        let at = t.find("= 2").unwrap();
        assert_eq!(Location::of_offset(t, at), Location { line: 2, column: 4 });
    }
}
