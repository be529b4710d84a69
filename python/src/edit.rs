//! Editing one value of a scenario's TOML document by its field path (`characters[0].mass_kg`,
//! `world.terrain[0].stairs.rise_m`), keeping the rest of the text (comments, order, layout) as
//! written, so that the scenes loader then validates the edited text exactly as it validates a
//! file, and its errors point at lines the user recognises.

use toml_edit::{DocumentMut, InlineTable, Item, Table, Value};

/// One step of a field path: a key of a table or an index into an array.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathStep {
    /// A key of a table (`mass_kg`).
    Key(String),
    /// A position in an array or an array of tables (`[0]`).
    Index(usize),
}

/// Why a path could not be followed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PathError {
    /// The path as far as it was followed, e.g. `characters[3]`.
    pub at: String,
    /// What would have been accepted there.
    pub allowed: String,
}

/// Splits `characters[0].leg.impulse.restitution` into keys and indices.
pub fn parse_path(path: &str) -> Result<Vec<PathStep>, PathError> {
    let bad = |allowed: &str| PathError {
        at: path.to_string(),
        allowed: allowed.to_string(),
    };
    let syntax = "dotted keys with [index] after array names, e.g. characters[0].mass_kg";
    if path.is_empty() {
        return Err(bad(syntax));
    }
    let mut steps = Vec::new();
    for part in path.split('.') {
        // A part is a key followed by any number of `[n]`.
        let key_end = part.find('[').unwrap_or(part.len());
        let key = &part[..key_end];
        if key.is_empty()
            || !key
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(bad(syntax));
        }
        steps.push(PathStep::Key(key.to_string()));
        let mut rest = &part[key_end..];
        while !rest.is_empty() {
            let close = rest.find(']').ok_or_else(|| bad(syntax))?;
            let index: usize = rest[1..close].parse().map_err(|_| bad(syntax))?;
            steps.push(PathStep::Index(index));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return Err(bad(syntax));
            }
        }
    }
    Ok(steps)
}

/// The text of a path (or of its first steps), for messages.
fn path_text(steps: &[PathStep]) -> String {
    let mut out = String::new();
    for s in steps {
        match s {
            PathStep::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            PathStep::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// A place in the document the path walks through.
enum Node<'a> {
    Item(&'a mut Item),
    Table(&'a mut Table),
    Value(&'a mut Value),
}

/// Sets the value at `steps` to `value`. Missing tables on the way are created (as inline
/// tables in their parent, so they stay with the array element they belong to); a missing
/// array element is an error. A replaced value keeps its comments and spacing.
pub fn set(doc: &mut DocumentMut, steps: &[PathStep], value: Value) -> Result<(), PathError> {
    let mut node = Node::Table(doc.as_table_mut());
    for (i, step) in steps.iter().enumerate() {
        let last = i + 1 == steps.len();
        let here = || path_text(&steps[..i]);
        let there = || path_text(&steps[..=i]);
        node = match (node, step) {
            (Node::Item(Item::Table(t)), PathStep::Key(k)) | (Node::Table(t), PathStep::Key(k)) => {
                if last {
                    replace_in_table(t, k, value);
                    return Ok(());
                }
                if !t.contains_key(k) {
                    t.insert(k, Item::Value(Value::InlineTable(InlineTable::new())));
                }
                Node::Item(t.get_mut(k).expect("inserted above"))
            }
            (Node::Item(Item::Value(Value::InlineTable(t))), PathStep::Key(k))
            | (Node::Value(Value::InlineTable(t)), PathStep::Key(k)) => {
                if last {
                    match t.get_mut(k) {
                        Some(old) => replace_value(old, value),
                        None => {
                            t.insert(k, value);
                        }
                    }
                    return Ok(());
                }
                if !t.contains_key(k) {
                    t.insert(k, Value::InlineTable(InlineTable::new()));
                }
                Node::Value(t.get_mut(k).expect("inserted above"))
            }
            (Node::Item(Item::ArrayOfTables(a)), PathStep::Index(n)) => {
                let len = a.len();
                let table = a.get_mut(*n).ok_or_else(|| PathError {
                    at: there(),
                    allowed: index_allowed(&here(), len),
                })?;
                if last {
                    return Err(PathError {
                        at: there(),
                        allowed: "a field of the table, e.g. ".to_string() + &there() + ".name",
                    });
                }
                Node::Table(table)
            }
            (Node::Item(Item::Value(Value::Array(a))), PathStep::Index(n))
            | (Node::Value(Value::Array(a)), PathStep::Index(n)) => {
                let len = a.len();
                let element = a.get_mut(*n).ok_or_else(|| PathError {
                    at: there(),
                    allowed: index_allowed(&here(), len),
                })?;
                if last {
                    replace_value(element, value);
                    return Ok(());
                }
                Node::Value(element)
            }
            (_, PathStep::Key(_)) => {
                return Err(PathError {
                    at: there(),
                    allowed: format!("`{}` is not a table", here()),
                })
            }
            (_, PathStep::Index(_)) => {
                return Err(PathError {
                    at: there(),
                    allowed: format!("`{}` is not an array", here()),
                })
            }
        };
    }
    Err(PathError {
        at: String::new(),
        allowed: "a non-empty path".into(),
    })
}

/// The value at `steps`, as TOML, or `None` when the file does not write it.
pub fn get(doc: &DocumentMut, steps: &[PathStep]) -> Option<Item> {
    let mut item: Item = Item::Table(doc.as_table().clone());
    for step in steps {
        item = match (item, step) {
            (Item::Table(t), PathStep::Key(k)) => t.get(k)?.clone(),
            (Item::Value(Value::InlineTable(t)), PathStep::Key(k)) => {
                Item::Value(t.get(k)?.clone())
            }
            (Item::ArrayOfTables(a), PathStep::Index(n)) => Item::Table(a.get(*n)?.clone()),
            (Item::Value(Value::Array(a)), PathStep::Index(n)) => Item::Value(a.get(*n)?.clone()),
            _ => return None,
        };
    }
    Some(item)
}

fn index_allowed(array: &str, len: usize) -> String {
    if len == 0 {
        format!("`{array}` is empty")
    } else {
        format!("an index in [0, {}] (`{array}` has {len})", len - 1)
    }
}

/// Replaces `old` by `new`, keeping the spaces and comments around it.
fn replace_value(old: &mut Value, mut new: Value) {
    *new.decor_mut() = old.decor().clone();
    *old = new;
}

/// Sets key `k` of a standard table, keeping the decor of a value it replaces.
fn replace_in_table(t: &mut Table, k: &str, value: Value) {
    match t.get_mut(k) {
        Some(Item::Value(old)) => replace_value(old, value),
        _ => {
            t.insert(k, Item::Value(value));
        }
    }
}
