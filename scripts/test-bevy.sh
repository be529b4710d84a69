#!/usr/bin/env bash
# The Bevy plugin's example, `crates/footwork-bevy/examples/walk.rs`, builds with its
# window and gizmo renderer (feature `render`; running it needs a display). Its warnings are
# errors. Then the glTF scene test (`tests/plugin/gltf_scene.rs`, feature `gltf-scene-test`:
# a .glb loaded by Bevy's asset server and glTF loader) runs in the same build, which has most
# of the crates the loader needs already. The plugin itself (no renderer) is built, linted and
# tested by the workspace stages of `make test`. Run by `make test`; its tests are counted.
#
# Respects CARGO_TARGET_DIR (default target/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
echo "== footwork-bevy: examples/walk.rs with the renderer"
# The `example-build` profile (the workspace Cargo.toml: unoptimised, no debug info) is the
# cheapest real build of Bevy's renderer: a release build costs about three times its CPU
# time (crates/footwork-bevy/README.md has the figures). `cargo rustc` passes -D warnings to the
# example alone (RUSTFLAGS would rebuild every dependency).
features=render,gltf-scene-test
cargo rustc --locked --profile example-build -p footwork-bevy --features "$features" --example walk -- -D warnings
target="${CARGO_TARGET_DIR:-$root/target}"
[ -x "$target/example-build/examples/walk" ] || { echo "test-bevy: FAILED: no walk example binary" >&2; exit 1; }
echo "ok: footwork-bevy's walk example built"
echo "== footwork-bevy: the glTF scene test (the same build)"
cargo test --locked --profile example-build -p footwork-bevy --features "$features" --test plugin gltf_scene
