#!/usr/bin/env bash
# Browser check of the `footwork` command's report (issue 4), run by `make test`: builds the
# CLI, runs walk_path (one character) and push_stand (several) into a temporary folder, and
# opens each report.html from file:// in Debian's headless Chromium: no console error, a
# non-blank moving 3D canvas per character, every plot loaded (node --test, counted by the
# runner). Installs what it needs on a fresh Debian machine (as root, scripts/install-test-deps.sh):
# chromium from apt when /usr/bin/chromium is missing, playwright-core with `npm ci` in
# crates/footwork-cli/tests/browser/. Fails loudly; never skips.
#
# Respects CARGO_TARGET_DIR (default target/). Screenshots: $FOOTWORK_SHOTS (default the
# temporary folder, printed at the end).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"

fail() { echo "test-cli: FAILED: $*" >&2; exit 1; }

scripts/install-test-deps.sh chromium || fail "chromium"
command -v node >/dev/null || fail "node not found"
command -v npm >/dev/null || fail "npm not found"
[ -x scripts/setup-rust.sh ] && scripts/setup-rust.sh

echo "== npm ci (crates/footwork-cli/tests/browser, when its node_modules is missing or stale)"
scripts/install-test-deps.sh npm || fail "npm ci"

echo "== the footwork command (the release build of scripts/release-build.sh)"
# shellcheck source=scripts/release-build.sh
. scripts/release-build.sh
release_build || fail "build"
bin="$release_dir/footwork"
[ -x "$bin" ] || fail "$bin was not built"

tmp="$(mktemp -d "${TMPDIR:-/tmp}/footwork-test-cli.XXXXXX")"
reports=()
for scene in walk_path push_stand; do
  echo "== footwork run $scene"
  "$bin" run "$scene" --out "$tmp/$scene" || fail "footwork run $scene exited $?"
  [ -s "$tmp/$scene/report.html" ] || fail "$tmp/$scene/report.html not written"
  reports+=("$tmp/$scene/report.html")
done

echo "== report.html in headless Chromium (node --test)"
export FOOTWORK_SHOTS="${FOOTWORK_SHOTS:-$tmp/shots}"
(IFS=:; FOOTWORK_REPORTS="${reports[*]}" node --test crates/footwork-cli/tests/browser/report.test.mjs) \
  || fail "browser check (outputs and screenshots kept in $tmp)"
echo "screenshots: $FOOTWORK_SHOTS"
find "$tmp" -mindepth 1 -maxdepth 1 ! -name shots -exec rm -rf {} +
