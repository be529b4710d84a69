#!/usr/bin/env bash
# Builds the viewer if needed (the core as wasm32-unknown-unknown, the TypeScript bundle)
# and serves it on 127.0.0.1:PORT (default 8080) until interrupted.
#
#   scripts/serve-viewer.sh [PORT]
#
# With CHARACTER=FILE (and BONE_MAP=FILE) in the environment, the viewer opens on that
# character: the files are served beside the page (dist/character/) and named by the URL's
# ?character= (and &bone_map=).
#
# Respects CARGO_TARGET_DIR (default: target/ in the repository).
set -euo pipefail
cd "$(dirname "$0")/.."
PORT="${1:-${PORT:-8080}}"
viewer/build.sh
query=""
if [ -n "${CHARACTER:-}" ]; then
  rm -rf viewer/dist/character
  mkdir -p viewer/dist/character
  cp "$CHARACTER" "viewer/dist/character/$(basename "$CHARACTER")"
  query="?character=character/$(basename "$CHARACTER")"
  if [ -n "${BONE_MAP:-}" ]; then
    cp "$BONE_MAP" "viewer/dist/character/$(basename "$BONE_MAP")"
    query="$query&bone_map=character/$(basename "$BONE_MAP")"
  fi
  echo "viewer: on your character: http://127.0.0.1:$PORT/$query"
fi
exec node viewer/server.mjs "$PORT"
