#!/usr/bin/env bash
# WASM vs native: builds crates/footwork-bench/wasm-probe for wasm32-unknown-unknown and for
# the host, steps the same crowd in node and natively, and prints ns per character-step of
# both, their ratio, and whether the world digests agree (the core is deterministic across
# platforms). Usage: bench/wasm_vs_native.sh [N=50] [STEPS=1000] [ROUNDS=7]
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-50}; STEPS=${2:-1000}; ROUNDS=${3:-7}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/tmp/target-bench}/wasm-probe
probe=crates/footwork-bench/wasm-probe
rustup target list --installed 2>/dev/null | grep -q wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown
cargo build --quiet --release --manifest-path $probe/Cargo.toml --target wasm32-unknown-unknown --lib
cargo build --quiet --release --manifest-path $probe/Cargo.toml --bin native
wasm=$CARGO_TARGET_DIR/wasm32-unknown-unknown/release/footwork_wasm_probe.wasm
native_json=$("$CARGO_TARGET_DIR/release/native" "$N" "$STEPS" "$ROUNDS")
# The same crowd through footwork-bench's own scenes, for the digest (same bits expected).
bench_digest=$(CARGO_TARGET_DIR=${CARGO_TARGET_DIR%/wasm-probe} cargo run --quiet --release -p footwork-bench --example profile_step -- walk "$N" impulse "$STEPS" | cut -d' ' -f1)
wasm_json=$(node bench/wasm_probe.mjs "$wasm" "$N" "$STEPS" "$ROUNDS")
python3 - "$native_json" "$wasm_json" "$bench_digest" <<'PY'
import json, sys
n, w, b = json.loads(sys.argv[1]), json.loads(sys.argv[2]), sys.argv[3]
print(f"WASM vs native, {n['characters']} characters x {n['steps']} steps (best of rounds):")
print(f"{'':10} {'ns/char-step':>14} {'median':>10} {'digest':>18} fallen")
for r in (n, w):
    print(f"{r['side']:10} {r['best_ns_per_char_step']:14.1f} {r['median_ns_per_char_step']:10.1f} {r['digest']:>18} {r['fallen']}")
print(f"wasm / native = {w['best_ns_per_char_step'] / n['best_ns_per_char_step']:.2f}x (best), "
      f"{w['median_ns_per_char_step'] / n['median_ns_per_char_step']:.2f}x (median); "
      f"digests {'agree' if n['digest'] == w['digest'] else 'DIFFER'}; "
      f"footwork-bench's scenes give {b} ({'same' if b == n['digest'] else 'DIFFERENT'})")
PY
