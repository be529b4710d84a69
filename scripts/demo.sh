#!/usr/bin/env bash
# `make demo`: runs every built-in scenario into out/ (with out/index.html), then serves the
# browser viewer on 127.0.0.1:PORT until interrupted.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
port="${1:-8080}"
cd "$root"
bin="${CARGO_TARGET_DIR:-target}/release/footwork"
echo "demo: running the built-in scenarios into out/"
status=0
"$bin" demo --out out || status=$?
if [ "$status" -eq 1 ]; then
  echo "demo: some scenario missed a stated expectation (see out/index.html); serving the viewer anyway" >&2
elif [ "$status" -ne 0 ]; then
  exit "$status"
fi
echo "demo: open $root/out/index.html for the reports"
exec scripts/serve-viewer.sh "$port"
