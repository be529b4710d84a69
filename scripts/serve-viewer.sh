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
# A file name as one URL query value (spaces, '&', '#', non-ASCII percent-encoded).
url_value() { node -e 'process.stdout.write(encodeURIComponent(process.argv[1]))' "$1"; }
if [ -n "${CHARACTER:-}" ]; then
  for f in "$CHARACTER" ${BONE_MAP:+"$BONE_MAP"}; do
    [ -f "$f" ] || { echo "serve-viewer: $f: no such file" >&2; exit 2; }
  done
  # Copied first, then put in place of the last run's copies: the user's files are read
  # before anything under dist/character (ours) is removed, even when they live there.
  stage="$(mktemp -d viewer/dist/.character.XXXXXX)"
  cp "$CHARACTER" "$stage/"
  query="?character=$(url_value "character/$(basename "$CHARACTER")")"
  if [ -n "${BONE_MAP:-}" ]; then
    cp "$BONE_MAP" "$stage/"
    query="$query&bone_map=$(url_value "character/$(basename "$BONE_MAP")")"
  fi
  chmod 755 "$stage"
  rm -rf viewer/dist/character
  mv "$stage" viewer/dist/character
  echo "viewer: on your character: http://127.0.0.1:$PORT/$query"
fi
exec node viewer/server.mjs "$PORT"
