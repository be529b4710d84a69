//! The committed header `include/footwork.h` is what cbindgen generates from `src/` (lib.rs
//! and the modules it declares) today: the test fails when it is stale. `FOOTWORK_BLESS=1`
//! rewrites it instead.

use std::path::Path;

#[test]
fn committed_header_is_up_to_date() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config =
        cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).expect("cbindgen.toml parses");
    // Parse lib.rs and the modules it declares (no `cargo metadata`): the exported items are
    // all in this crate.
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(crate_dir.join("src/lib.rs"))
        .generate()
        .expect("cbindgen generates the header");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let generated = String::from_utf8(generated).expect("the header is UTF-8");
    let path = crate_dir.join("include/footwork.h");
    if std::env::var_os("FOOTWORK_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("include/footwork.h is writable");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/footwork.h is stale (or missing): regenerate it with\n  \
         FOOTWORK_BLESS=1 cargo test --release -p footwork-capi --test header"
    );
}
