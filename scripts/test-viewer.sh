#!/usr/bin/env bash
# Tests of the viewer (issue 5), run by `make test`. Installs what it needs on a fresh
# Debian machine (as root): Chromium from apt when /usr/bin/chromium is missing, the viewer's
# npm packages with `npm ci`, the wasm32 rustup target. Fails loudly; never skips.
#
#  1. (the wasm crate's native tests, that the wrapper adds nothing to the model and the
#     buffer layout, run with the workspace's in `make test`'s cargo-test stage)
#  2. WASM under Node versus native: the same trajectory digest for every built-in scenario
#  3. TypeScript type check (strict), and the committed report player is its source's build
#  4. the .wasm through its TypeScript wrapper under Node (TOML scenarios, ABI errors)
#  5. the static server: loopback only, no path outside its root
#  6. headless Chromium on the served viewer: no console errors, walking, drag-push step,
#     click-to-walk, keys, every scenario, a non-blank screenshot (viewer/test-results/),
#     drag_box's rope between the CoM and the box, footprints riding on the bridge's planks
#
# Respects CARGO_TARGET_DIR (default target/).
set -euo pipefail
cd "$(dirname "$0")/.."

fail() { echo "test-viewer: FAILED: $*" >&2; exit 1; }

scripts/install-test-deps.sh chromium || fail "chromium"
command -v node >/dev/null || fail "node not found"
[ -x scripts/setup-rust.sh ] && scripts/setup-rust.sh

echo "== viewer build (wasm + bundle)"
viewer/build.sh

echo "== the native examples (the release build of scripts/release-build.sh)"
# shellcheck source=scripts/release-build.sh
. scripts/release-build.sh
release_build --quiet

echo "== WASM (Node) versus native digests"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$release_dir/examples/native_digest" >"$tmp/native.txt"
node viewer/test/digest.mjs "$tmp/native.txt" >"$tmp/wasm.txt"
n=$(wc -l <"$tmp/native.txt")
[ "$n" -gt 0 ] || fail "no native digests"
if ! diff -u "$tmp/native.txt" "$tmp/wasm.txt"; then
  fail "WASM and native trajectories differ (above: scenario, step, digest)"
fi
echo "digests: $n scenarios identical in WASM and native:"
sed 's/^/  /' "$tmp/native.txt"

echo "== a report GLB from footwork-anim for the report player test"
export FOOTWORK_REPORT_GLB="$tmp/bridge.glb"
"$release_dir/examples/report_glb" bridge 4 "$FOOTWORK_REPORT_GLB"

echo "== the sample rigs of every convention for the character test"
export FOOTWORK_RIG_DIR="$tmp/rigs"
"$release_dir/examples/rig_samples" "$FOOTWORK_RIG_DIR"

cd viewer
echo "== TypeScript (tsc --noEmit, strict)"
npx tsc --noEmit
echo "== report player is reproducible from viewer/src/report-player.ts"
FOOTWORK_PLAYER_OUT="$tmp/report-player.js" node build.mjs --player
cmp "$tmp/report-player.js" ../crates/footwork-output/generated/report-player.js \
  || fail "crates/footwork-output/generated/report-player.js is stale: run 'npm run build:player' in viewer/ and commit it"

echo "== server and browser tests (node --test)"
node --test test/wasm.test.mjs test/server.test.mjs test/report-player.test.mjs test/viewer.test.mjs test/character.test.mjs
