#!/usr/bin/env bash
# Builds the viewer if needed (the core as wasm32-unknown-unknown, the TypeScript bundle)
# and serves it on 127.0.0.1:PORT (default 8080) until interrupted.
#
#   scripts/serve-viewer.sh [PORT]
#
# Respects CARGO_TARGET_DIR (default: target/ in the repository).
set -euo pipefail
cd "$(dirname "$0")/.."
PORT="${1:-${PORT:-8080}}"
viewer/build.sh
exec node viewer/server.mjs "$PORT"
