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
    pub(crate) fn from_toml(source_name: &str, text: &str, err: &toml::de::Error) -> Self {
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
        let field = span
            .as_ref()
            .and_then(|s| field_path_at(text, s.start))
            .filter(|_| kind == ScenarioErrorKind::Schema);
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

/// The dotted TOML path of the key whose value contains byte `offset`: the last table header
/// above it plus the keys of the inline tables it sits in, e.g. `world.terrain.stairs.rise_m`.
/// Array indices are not counted (the header names the array).
pub(crate) fn field_path_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let before = text.get(..offset)?;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    // Table header: the nearest line above that starts with '['.
    let header = before[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| {
            l.trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim()
                .to_string()
        });
    let line = &before[line_start..];
    if line.trim_start().starts_with('[') {
        // The span is in a header itself: that header names the field.
        let h = line.trim_start().trim_start_matches('[');
        let rest = &text[offset..];
        let end = rest.find(']').unwrap_or(rest.len());
        let full = format!("{h}{}", &rest[..end]);
        return Some(full.trim().to_string()).filter(|s| !s.is_empty());
    }
    // Keys on this line: each `key =` opens a value; a `{` opens an inline table.
    let mut keys: Vec<String> = Vec::new();
    let mut depth_keys: Vec<usize> = Vec::new();
    let mut current = String::new();
    let mut pending: Option<String> = None;
    let mut in_string = false;
    for ch in line.chars() {
        if in_string {
            if ch == '"' {
                in_string = false;
            }
            continue;
        }
        match ch {
            '"' => in_string = true,
            '=' => {
                pending = Some(current.trim().to_string());
                current.clear();
            }
            '{' => {
                if let Some(k) = pending.take() {
                    keys.push(k);
                }
                depth_keys.push(keys.len());
                current.clear();
            }
            '}' => {
                if let Some(n) = depth_keys.pop() {
                    keys.truncate(n.saturating_sub(1));
                }
                current.clear();
            }
            ',' => {
                pending = None;
                current.clear();
            }
            '[' | ']' => current.clear(),
            _ => current.push(ch),
        }
    }
    // An unknown key has no '=' before the offset: the identifier under the span is the key.
    let key = pending.or_else(|| {
        let rest = &text[offset..];
        let ident: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '-')
            .collect();
        (!ident.is_empty()).then_some(ident)
    });
    let mut parts: Vec<String> = header.into_iter().filter(|h| !h.is_empty()).collect();
    parts.extend(keys.into_iter().filter(|k| !k.is_empty()));
    parts.extend(key.filter(|k| !k.is_empty()));
    (!parts.is_empty()).then(|| parts.join("."))
}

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

    #[test]
    fn field_path_joins_header_and_inline_keys() {
        let t = "[[world.terrain]]\nstairs = { rise_m = \"x\" }\n";
        let at = t.find("\"x\"").unwrap();
        assert_eq!(
            field_path_at(t, at).as_deref(),
            Some("world.terrain.stairs.rise_m")
        );
        let t = "[[characters]]\nmass_kg = true\n";
        let at = t.find("true").unwrap();
        assert_eq!(field_path_at(t, at).as_deref(), Some("characters.mass_kg"));
    }
}
