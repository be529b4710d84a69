//! Bounded fuzzing (proptest) of the scenario loader (issue 7): random bytes, and random
//! mutations of every built-in scenario (lines deleted, duplicated or swapped, numbers garbled
//! to NaN, infinities, huge, tiny or negative values, keys swapped, values of the wrong type,
//! the text truncated) are given to [`footwork_scenes::parse`]. It returns `Ok` or an error,
//! never panics, and whatever it accepts also builds. When the text is syntactically TOML,
//! every error it reports is located: its `Display` reads `source:line:col: ...`.
//!
//! 256 cases per property by default (a few seconds in `cargo test --release`);
//! `PROPTEST_CASES=20000 cargo test --release -p footwork-scenes --test fuzz_loader` runs a
//! longer fuzz (see docs/reliability.md).

use footwork_scenes::{builtin_names, builtin_text, parse, ScenarioErrorKind};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::Config;

/// Numbers a garbled value becomes: non-finite, huge, tiny, negative, zero, integer overflow,
/// and TOML that is not a number at all.
const GARBLED: &[&str] = &[
    "nan",
    "+nan",
    "-nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "5e-324",
    "-1",
    "-0.0",
    "0",
    "-1e9",
    "9223372036854775807",
    "-9223372036854775808",
    "99999999999999999999",
    "4294967296",
    "1e400",
    "0x7fffffff",
    "\"7\"",
    "true",
    "[]",
    "[1.0]",
    "{}",
    "",
];

/// One edit of a scenario text.
#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(Index),
    DuplicateLine(Index),
    SwapLines(Index, Index),
    /// Replace the n-th number of the text by one of [`GARBLED`].
    GarbleNumber(Index, Index),
    /// Swap the keys of two `key = value` lines.
    SwapKeys(Index, Index),
    /// Move a line (a key or a table header) to another place.
    MoveLine(Index, Index),
    /// Cut the text at a fraction of its length.
    Truncate(Index),
    /// Insert a line of another built-in.
    Transplant(Index, Index, Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        3 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::GarbleNumber(a, b)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapKeys(a, b)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::MoveLine(a, b)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        1 => (any::<Index>(), any::<Index>(), any::<Index>())
            .prop_map(|(a, b, c)| Mutation::Transplant(a, b, c)),
    ]
}

/// Byte ranges of the numbers in `text` (not inside identifiers).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = (b[i].is_ascii_digit()
            || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)))
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'));
        if starts {
            let mut j = i + 1;
            while j < b.len()
                && (b[j].is_ascii_digit() || matches!(b[j], b'.' | b'e' | b'E' | b'+' | b'-'))
            {
                j += 1;
            }
            spans.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    spans
}

fn key_of(line: &str) -> Option<&str> {
    let (k, _) = line.split_once('=')?;
    let k = k.trim();
    (!k.is_empty() && !k.starts_with('[') && !k.starts_with('#')).then_some(k)
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    let n = lines.len();
    match m {
        Mutation::DeleteLine(i) => {
            lines.remove(i.index(n));
        }
        Mutation::DuplicateLine(i) => {
            let k = i.index(n);
            lines.insert(k, lines[k].clone());
        }
        Mutation::SwapLines(a, b) => lines.swap(a.index(n), b.index(n)),
        Mutation::MoveLine(a, b) => {
            let l = lines.remove(a.index(n));
            lines.insert(b.index(n), l);
        }
        Mutation::GarbleNumber(which, with) => {
            let joined = lines.join("\n");
            let spans = number_spans(&joined);
            if spans.is_empty() {
                return joined;
            }
            let (s, e) = spans[which.index(spans.len())];
            return format!(
                "{}{}{}",
                &joined[..s],
                GARBLED[with.index(GARBLED.len())],
                &joined[e..]
            );
        }
        Mutation::SwapKeys(a, b) => {
            let keyed: Vec<usize> = (0..n).filter(|&k| key_of(&lines[k]).is_some()).collect();
            if keyed.len() >= 2 {
                let (x, y) = (keyed[a.index(keyed.len())], keyed[b.index(keyed.len())]);
                let kx = key_of(&lines[x]).unwrap_or_default().to_string();
                let ky = key_of(&lines[y]).unwrap_or_default().to_string();
                lines[x] = lines[x].replacen(&kx, &ky, 1);
                lines[y] = lines[y].replacen(&ky, &kx, 1);
            }
        }
        Mutation::Truncate(at) => {
            let joined = lines.join("\n");
            let mut cut = at.index(joined.len() + 1);
            while !joined.is_char_boundary(cut) {
                cut -= 1;
            }
            return joined[..cut].to_string();
        }
        Mutation::Transplant(scene, line, at) => {
            let names = builtin_names();
            let other = builtin_text(names[scene.index(names.len())]).unwrap_or_default();
            let other: Vec<&str> = other.lines().collect();
            if !other.is_empty() {
                let l = other[line.index(other.len())].to_string();
                lines.insert(at.index(n + 1), l);
            }
        }
    }
    lines.join("\n") + "\n"
}

/// The property every input must have: `parse` returns (a panic fails the case), what it
/// accepts builds, and when the text is TOML every error is located.
fn check(text: &str) -> Result<(), TestCaseError> {
    match parse(text, "fuzz.toml") {
        Ok(scenario) => {
            prop_assert!(
                scenario.build().is_ok(),
                "parsed but does not build:\n{text}"
            );
        }
        Err(e) => {
            let shown = e.to_string();
            prop_assert!(shown.starts_with("fuzz.toml"), "unnamed error: {shown}");
            prop_assert!(!e.message.is_empty(), "empty message: {shown}");
            if text.parse::<toml::Table>().is_ok() {
                prop_assert_ne!(e.kind, ScenarioErrorKind::Syntax, "{}", shown);
                let location = e.location;
                prop_assert!(location.is_some(), "unlocated error: {shown}\n{text}");
                if let Some(l) = location {
                    let place = format!("fuzz.toml:{}:{}: ", l.line, l.column);
                    prop_assert!(shown.starts_with(&place), "{shown}");
                    prop_assert!(
                        l.line >= 1 && l.line <= text.lines().count().max(1) + 1,
                        "line {} outside the text: {shown}",
                        l.line
                    );
                }
            }
        }
    }
    Ok(())
}

fn config() -> Config {
    // Cases come from PROPTEST_CASES (default 256); no regression files in the source tree.
    Config {
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_bytes_never_panic_the_loader(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn random_toml_like_text_never_panics_the_loader(
        text in "(schema_version = 1\n|duration_s = [0-9.e+-]{1,8}\n|\\[\\[characters\\]\\]\n|\\[characters\\.[a-z_]{1,12}\\]\n|[a-z_]{1,24} = [-0-9.einfa]{1,10}\n|[a-z_]{1,12} = \\{ [a-z_]{1,12} = [0-9.]{1,4} \\}\n){0,12}"
    ) {
        check(&text)?;
    }

    #[test]
    fn mutated_builtins_load_or_give_a_located_error(
        scene in any::<Index>(),
        mutations in proptest::collection::vec(mutation(), 1..5),
    ) {
        let names = builtin_names();
        let name = names[scene.index(names.len())];
        let mut text = builtin_text(name).unwrap_or_default().to_string();
        for m in &mutations {
            text = apply(&text, m);
        }
        check(&text)?;
    }
}

#[test]
fn every_builtin_number_garbled_to_every_bad_value_gives_ok_or_a_located_error() {
    // Exhaustive over one mutation kind: each number of each built-in, each bad value.
    for name in builtin_names() {
        let text = builtin_text(name).unwrap_or_default();
        for (s, e) in number_spans(text) {
            for bad in GARBLED {
                let mutated = format!("{}{}{}", &text[..s], bad, &text[e..]);
                if let Err(failure) = check(&mutated) {
                    panic!("{name}, `{}` -> `{bad}`: {failure}", &text[s..e]);
                }
            }
        }
    }
}

#[test]
fn every_builtin_line_deleted_gives_ok_or_a_located_error() {
    for name in builtin_names() {
        let text = builtin_text(name).unwrap_or_default();
        let lines: Vec<&str> = text.lines().collect();
        for k in 0..lines.len() {
            let mut l = lines.clone();
            l.remove(k);
            if let Err(failure) = check(&(l.join("\n") + "\n")) {
                panic!("{name}, line {} deleted: {failure}", k + 1);
            }
        }
    }
}
