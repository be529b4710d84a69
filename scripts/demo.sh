#!/usr/bin/env bash
# `make demo`: runs every built-in scenario into out/ (with out/index.html), then serves the
# browser viewer on 127.0.0.1:PORT until interrupted. `make demo CHARACTER=hero.glb
# [BONE_MAP=map.toml]`: the scenarios' outputs on that character (`footwork demo
# --character`), and the viewer opens on it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
port="${1:-8080}"
cd "$root"
bin="${CARGO_TARGET_DIR:-target}/release/footwork"
echo "demo: running the built-in scenarios into out/"
status=0
args=(demo --out out)
if [ -n "${CHARACTER:-}" ]; then
  args+=(--character "$CHARACTER")
  [ -n "${BONE_MAP:-}" ] && args+=(--bone-map "$BONE_MAP")
fi
"$bin" "${args[@]}" || status=$?
if [ "$status" -eq 1 ]; then
  echo "demo: some scenario missed a stated expectation (see out/index.html); serving the viewer anyway" >&2
elif [ "$status" -ne 0 ]; then
  exit "$status"
fi
echo "demo: open $root/out/index.html for the reports"
exec scripts/serve-viewer.sh "$port"
