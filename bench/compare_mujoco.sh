#!/usr/bin/env bash
# Side-by-side footwork vs MuJoCo humanoid, one run, one machine. Makes bench/.venv with the
# `mujoco` package if missing, builds footwork-bench (release), runs both, prints the table.
# Usage: bench/compare_mujoco.sh [--seconds S] [--characters N]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x bench/.venv/bin/python ] || ! bench/.venv/bin/python -c "import mujoco" 2>/dev/null; then
  python3 -m venv bench/.venv
  bench/.venv/bin/pip install --quiet mujoco
fi
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/tmp/target-bench}
cargo build --quiet --release -p footwork-bench --bin footwork-bench
bench/.venv/bin/python bench/compare_mujoco.py "$CARGO_TARGET_DIR/release/footwork-bench" "$@"
