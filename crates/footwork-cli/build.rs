//! Embeds the viewer team's bundled 3D report player (`assets/report-player.js`, a classic
//! IIFE script) if it exists; otherwise an empty file, and reports say the player is missing.

use std::path::Path;

fn main() {
    let out = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let src = Path::new("assets/report-player.js");
    println!("cargo:rerun-if-changed=assets");
    println!("cargo:rerun-if-changed=assets/report-player.js");
    let text = std::fs::read_to_string(src).unwrap_or_default();
    std::fs::write(Path::new(&out).join("report-player.js"), text).expect("OUT_DIR is writable");
}
