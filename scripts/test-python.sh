#!/usr/bin/env bash
# The Python package (python/): builds the wheel with maturin into a venv (target/venv) with
# the pinned test requirements, installs it, and runs its pytest suite (python/tests), whose
# summary line scripts/test-all.sh counts. No tests collected (pytest exit code 5) fails.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
venv="$root/target/venv"

# The venv and the pinned requirements (numpy, pytest, ray, matplotlib, maturin); $PYTHON
# (default python3) makes the venv.
scripts/install-test-deps.sh python
export PATH="$venv/bin:$PATH"

# The package, built by maturin from the workspace's target directory (so the Rust
# dependencies built by the cargo stages are reused where this crate's features resolve as
# theirs: python/Cargo.toml says which, and why serde and what uses it are built again) and
# installed into the venv.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
python -m pip install --quiet --no-build-isolation --no-deps --force-reinstall ./python

# The suite, run from the repository root (not python/, whose footwork/ sources have no
# native module) so the installed package is the one imported.
set +e
MPLBACKEND=Agg pytest -p no:cacheprovider --import-mode=importlib python/tests
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "test-python: pytest collected no tests" >&2
fi
exit "$rc"
