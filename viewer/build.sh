#!/usr/bin/env bash
# viewer/build.sh: builds the viewer into viewer/dist: the core compiled to wasm32-unknown-unknown
# (crates/footwork-wasm), then the TypeScript bundle (esbuild, via viewer/package.json).
# Installs the viewer's npm packages (npm ci) when they are missing or stale.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v node >/dev/null || { echo "error: node not found" >&2; exit 1; }
if command -v rustup >/dev/null && ! rustup target list --installed | grep -q wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi
# No debug info in the .wasm: the workspace's release profile has none.
cargo build --release --lib --target wasm32-unknown-unknown -p footwork-wasm
target_dir="${CARGO_TARGET_DIR:-target}"
case "$target_dir" in /*) ;; *) target_dir="$PWD/$target_dir" ;; esac
export FOOTWORK_WASM="$target_dir/wasm32-unknown-unknown/release/footwork_wasm.wasm"
cd viewer
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci --no-audit --no-fund
fi
node build.mjs
