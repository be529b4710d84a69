#!/usr/bin/env bash
# Installs what the test scripts need besides Rust, each only when missing or stale, on a
# fresh Debian machine (as root for apt):
#   chromium    Debian's chromium (/usr/bin/chromium), for the browser tests
#   python      the venv target/venv with python/requirements-test.txt (maturin, numpy, pytest,
#               ray, matplotlib); $PYTHON (default python3) makes it
#   npm         `npm ci` of viewer/, tools/validators/ and crates/footwork-cli/tests/browser/
#   all         all of them (the default)
# Each test script calls it for what it needs. scripts/test-all.sh also runs it in the
# background while the first Rust stages compile, so that on a clean machine the downloads
# (several minutes on a cold cache: the Python packages alone took 202 s of wall time for 33 s
# of CPU) overlap the compilation instead of following it. Respects CARGO_TARGET_DIR only in
# that the venv is always $root/target/venv.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

fail() { echo "install-test-deps: FAILED: $*" >&2; exit 1; }

chromium() {
  if [ ! -x /usr/bin/chromium ]; then
    echo "install-test-deps: installing Debian's chromium"
    apt-get update || fail "apt-get update"
    DEBIAN_FRONTEND=noninteractive apt-get install -y chromium || fail "apt-get install chromium"
  fi
  [ -x /usr/bin/chromium ] || fail "/usr/bin/chromium missing after install"
}

python_venv() {
  local venv="$root/target/venv"
  if [ ! -x "$venv/bin/python" ]; then
    "${PYTHON:-python3}" -m venv "$venv" || fail "python venv $venv"
  fi
  "$venv/bin/python" -m pip install --quiet -r python/requirements-test.txt \
    || fail "pip install -r python/requirements-test.txt"
}

# `npm ci` in $1 unless its node_modules is as new as its lock file.
npm_ci() {
  command -v npm >/dev/null || fail "npm not found"
  if [ ! -f "$1/node_modules/.package-lock.json" ] \
    || [ "$1/package-lock.json" -nt "$1/node_modules/.package-lock.json" ]; then
    echo "install-test-deps: npm ci in $1"
    (cd "$1" && npm ci --no-audit --no-fund) || fail "npm ci in $1"
  fi
}

npm_all() {
  npm_ci viewer
  npm_ci tools/validators
  npm_ci crates/footwork-cli/tests/browser
}

case "${1:-all}" in
  chromium) chromium ;;
  python) python_venv ;;
  npm) npm_all ;;
  # All at once: they download from three places.
  all)
    (chromium) & a=$!
    (python_venv) & b=$!
    (npm_all) & c=$!
    rc=0
    for pid in "$a" "$b" "$c"; do wait "$pid" || rc=1; done
    exit "$rc"
    ;;
  *) fail "unknown part '$1' (chromium, python, npm or all)" ;;
esac
