#!/usr/bin/env bash
# The Bevy plugin in one build of Bevy: its example, `crates/footwork-bevy/examples/walk.rs`,
# builds with its window and gizmo renderer (feature `render`; running it needs a display),
# its warnings errors; then every test of the plugin runs in that same build: its unit
# tests, `tests/plugin` (headless on `MinimalPlugins`) with the glTF scene test
# (`tests/plugin/gltf_scene.rs`, feature `gltf-scene-test`: a .glb loaded by Bevy's asset
# server and glTF loader) and its doctests. The workspace's release tests leave the plugin
# out (scripts/test-all.sh): Bevy is built for tests once, here, not a second time with
# optimisation. Clippy and rustdoc check the plugin with the workspace. Run by `make test`;
# its tests are counted.
#
# Respects CARGO_TARGET_DIR (default target/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
echo "== footwork-bevy: examples/walk.rs with the renderer"
# The `example-build` profile (the workspace Cargo.toml: Bevy unoptimised, no debug info;
# footwork's own crates optimised, so the tests' simulations run at release speed) is the
# cheapest real build of Bevy's renderer: a release build costs about three times its CPU
# time (crates/footwork-bevy/README.md has the figures). `cargo rustc` passes -D warnings to
# the example alone (RUSTFLAGS would rebuild every dependency).
features=render,gltf-scene-test
profile=(--locked --profile example-build -p footwork-bevy --features "$features")
cargo rustc "${profile[@]}" --example walk -- -D warnings
target="${CARGO_TARGET_DIR:-$root/target}"
[ -x "$target/example-build/examples/walk" ] || { echo "test-bevy: FAILED: no walk example binary" >&2; exit 1; }
echo "ok: footwork-bevy's walk example built"
echo "== footwork-bevy: the plugin's tests, the glTF scene test among them (the same build)"
status=0
cargo test "${profile[@]}" --no-fail-fast --lib --tests || status=$?
echo "== footwork-bevy: the doctests (README.md and the crate docs)"
cargo test "${profile[@]}" --doc || status=$?
exit "$status"
