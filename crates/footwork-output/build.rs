//! Embeds the report player bundle (`generated/report-player.js`, a classic IIFE script built
//! from `viewer/src/report-player.ts` by `node build.mjs --player` in `viewer/`). When it is
//! missing the build warns, and the reports it makes say the 3D player is missing.

use std::path::Path;

fn main() {
    let out = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let src = Path::new("generated/report-player.js");
    println!("cargo:rerun-if-changed=generated");
    println!("cargo:rerun-if-changed=generated/report-player.js");
    let text = match std::fs::read_to_string(src) {
        Ok(text) => text,
        Err(e) => {
            println!(
                "cargo:warning=crates/footwork-output/{} cannot be read ({e}): reports will have no 3D player; build it with `npm ci && npm run build:player` in viewer/",
                src.display()
            );
            String::new()
        }
    };
    std::fs::write(Path::new(&out).join("report-player.js"), text).expect("OUT_DIR is writable");
}
