#!/usr/bin/env bash
# Where one walker's step spends its instructions in the normal build (everything inlined
# into `Character::step`), function by function: callgrind per instruction address, each
# address charged to every function of its inline chain (bench/inline_profile.py, through
# `addr2line -i` and line tables, which the release profile leaves out and this build adds). Unlike bench/stage_profile.sh it
# measures the build that ships, not an out-of-line copy. Each figure is the difference
# between K steps and 0 steps of the same warmed-up world, per step.
# Usage: bench/inline_profile.sh [impulse|spring|point] [--under FUNCTION] [--min N]
set -euo pipefail
cd "$(dirname "$0")/.."
legs=${1:-impulse}
shift || true
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/tmp/target-bench}
export CARGO_PROFILE_RELEASE_DEBUG=line-tables-only
cargo build --quiet --release -p footwork-bench --example profile_step
bin=$CARGO_TARGET_DIR/release/examples/profile_step
work=$(mktemp -d /tmp/footwork-inline-profile.XXXXXX)
trap 'rm -rf "$work"' EXIT
k=2000
[ "$legs" = spring ] && k=1000
for n in 0 "$k"; do
  valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file="$work/cg.$n.out" \
    "$bin" walk 1 "$legs" "$n" >/dev/null 2>&1
done
python3 bench/inline_profile.py "$bin" "$work/cg.0.out" "$work/cg.$k.out" "$k" "$@"
