#!/usr/bin/env bash
# Instruction counts per character-step (valgrind/callgrind): repeatable whatever else the
# machine is doing, unlike wall-clock time. Each figure is the difference between a run of
# K steps and a run of 0 steps of the same warmed-up world, divided by K x characters, so
# set-up and warm-up cancel out. Usage: bench/callgrind_counts.sh [quick]
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/tmp/target-bench}
cargo build --quiet --release -p footwork-bench --example profile_step
P=$CARGO_TARGET_DIR/release/examples/profile_step
count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 | awk '/Collected/ {gsub(",", "", $4); print $4}'; }
per_step() { # label, divisor, K, args-before-K...
  local label=$1 div=$2 k=$3; shift 3
  local a b
  a=$(count "$P" "$@" 0); b=$(count "$P" "$@" "$k")
  printf '%-44s %10d instructions\n' "$label" $(( (b - a) / (k * div) ))
}
echo "callgrind instruction counts, $(git rev-parse --short HEAD), $(rustc --version)"
per_step "impulse walker, 1 character (per char-step)" 1 2000 walk 1 impulse
per_step "spring-damper walker, 1 (per char-step)" 1 1000 walk 1 spring
per_step "impulse walker, point mass, 1 (per char-step)" 1 2000 walk 1 point
per_step "impulse walker + pose, 1 (per char-step)" 1 1000 walk 1 pose
if [ "${1:-}" != quick ]; then
  for n in 10 100 1000; do
    per_step "impulse walkers, $n (per char-step)" "$n" $(( 20000 / n > 20 ? 20000 / n : 20 )) walk "$n" impulse
  done
fi
per_step "bridge scene, 10 planks (per world step)" 1 96 bridge 10
per_step "bridge scene, 1000 planks (per world step)" 1 96 bridge 1000
