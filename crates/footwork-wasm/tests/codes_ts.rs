//! `viewer/src/codes.ts`, the viewer's code tables, is what `footwork_embed::codes` generates
//! today: the test fails when it is stale. `FOOTWORK_BLESS=1` rewrites it instead. The viewer's Node
//! test (`viewer/test/wasm.test.mjs`) compares the same table read from the .wasm.

use std::path::Path;

/// The TypeScript module of the code tables.
fn typescript() -> String {
    let mut out = String::from(
        "// Generated from footwork_embed::codes (the one definition of the state's codes, the C\n\
         // library's, the Python package's and the wasm buffers'); do not edit. Regenerate with:\n\
         //   FOOTWORK_BLESS=1 cargo test --release -p footwork-wasm --test codes_ts\n\n",
    );
    out.push_str("/** Each enumeration's codes by value name, as `ff_codes` writes them. */\n");
    out.push_str("export const CODES = {\n");
    for t in footwork_embed::codes::TABLES {
        let values: Vec<String> = t
            .values
            .iter()
            .map(|(name, code)| format!("{name}: {code}"))
            .collect();
        out.push_str(&format!("  {}: {{ {} }},\n", t.name, values.join(", ")));
    }
    out.push_str("} as const;\n");
    out
}

#[test]
fn the_viewer_codes_module_is_current() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../viewer/src/codes.ts");
    let generated = typescript();
    if std::env::var_os("FOOTWORK_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("viewer/src/codes.ts is writable");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "viewer/src/codes.ts is stale (or missing): regenerate it with\n  \
         FOOTWORK_BLESS=1 cargo test --release -p footwork-wasm --test codes_ts"
    );
}

#[test]
fn the_json_holds_every_table_and_value() {
    let json = footwork_wasm::codes_json();
    for t in footwork_embed::codes::TABLES {
        assert!(json.contains(&format!("\"{}\": {{", t.name)), "{json}");
        for (name, code) in t.values {
            assert!(json.contains(&format!("\"{name}\": {code}")), "{json}");
        }
    }
}
