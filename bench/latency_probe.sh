#!/usr/bin/env bash
# Which values does the character step wait on? In a scratch copy of the workspace (the
# repository is not touched), each variant delays one value of the step by a fixed latency:
# eight round trips through `std::hint::black_box` (a store and a load each, about 40 cycles
# in all, and a few instructions). A value on the step's critical chain of dependent
# arithmetic slows the step by about that delay; a value off it, or the `dummy` variant (the
# same round trips on a value nothing uses), costs only the instructions. The variants are
# timed interleaved, one walker (footwork-bench's `profile_step walk 1 impulse`), so that the
# shared host's drift hits all of them alike.
#
# Usage: bench/latency_probe.sh [rounds]   (default 12; about 5 minutes with the builds)
#        bench/latency_probe.sh --check    (each variant's anchor found once and the variant
#                                           built; nothing timed)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
check=false
if [ "${1:-}" = "--check" ]; then
  check=true
  shift
fi
rounds=${1:-12}
work=$(mktemp -d /tmp/footwork-latency.XXXXXX)
trap 'rm -rf "$work"' EXIT
. "$repo/bench/scratch_workspace.sh"
scratch_workspace "$repo" "$work"
src=$work/crates/footwork-core/src
pristine=$work/src.orig
cp -r "$src" "$pristine"

# variant name -> (file under footwork-core/src, anchor in it, code inserted after it). Every
# file a variant edits starts from its pristine copy, so one variant's edit never carries over.
inject() {
  python3 - "$pristine" "$src" "$1" <<'PY'
import os, sys
pristine, src, which = sys.argv[1], sys.argv[2], sys.argv[3]
delay = "for _ in 0..8 {{ {v} = std::hint::black_box({v}); }}"
# The end of the rigid-leg body integration: the body's state the next step starts from.
body_end = ("character/integrate.rs",
            "                    accel_rps2,\n                });")
# The single stance leg's impulse (Eq 2 by `solver::contact_impulse`) and its inputs.
one_leg_k = ("character/legs.rs", "            let inv_k = 1.0 / leg.k;")
one_leg_cap = ("character/legs.rs", "            let lambda = cap_leg_load(lambda, cap);")
points = {
    "pos": (*body_end, delay.format(v="self.state.body.pos")),
    "vel": (*body_end, delay.format(v="self.state.body.vel")),
    "ang_vel": (*body_end, delay.format(v="self.state.body.ang_vel")),
    "leg_impulse": (*one_leg_cap, "let mut lambda = lambda; " + delay.format(v="lambda")),
    "leg_k": (*one_leg_k, "let mut leg = leg; " + delay.format(v="leg.k")),
    "leg_v": (*one_leg_k, "let mut leg = leg; " + delay.format(v="leg.v")),
    # the ankle's velocity change, after the stance controls
    "ankle": ("character/mod.rs",
              "            self.apply_stance_controls(ctx, stance, v_cmd, heading_target, &mut supports, out);",
              delay.format(v="self.state.body.vel.x")),
    # the swing foot's plan: the pendulum frequency it starts from
    "plan_omega": ("planner.rs", "    let omega = pendulum_frequency(i.g, h);",
                   "let mut omega = omega; " + delay.format(v="omega")),
    # the same round trips on a value nothing reads
    "dummy": (*one_leg_k,
              "{ let mut d = 1.0f64; " + delay.format(v="d") + " std::hint::black_box(d); }"),
}
for path in {p for p, _, _ in points.values()}:
    with open(os.path.join(pristine, path)) as f, open(os.path.join(src, path), "w") as g:
        g.write(f.read())
if which != "none":
    path, anchor, code = points[which]
    s = open(os.path.join(pristine, path)).read()
    if s.count(anchor) != 1:
        sys.exit(f"latency_probe: the anchor of '{which}' is in {path} {s.count(anchor)} times, "
                 "not once; update the script")
    s = s.replace(anchor, anchor + "\n" + code, 1)
    open(os.path.join(src, path), "w").write(s)
PY
}

variants="none dummy pos vel ang_vel leg_impulse leg_k leg_v ankle plan_omega"
for v in $variants; do
  inject "$v"
  CARGO_TARGET_DIR=$work/target cargo build --quiet --release -p footwork-bench \
    --example profile_step --manifest-path "$work/Cargo.toml"
  cp "$work/target/release/examples/profile_step" "$work/profile_step-$v"
  if $check; then
    if [ "$v" = none ]; then echo "latency_probe: none: unmodified, built"
    else echo "latency_probe: $v: anchor found once, built"; fi
  fi
done
if $check; then exit 0; fi

steps=400000
for r in $(seq "$rounds"); do
  for v in $variants; do
    bin=$work/profile_step-$v
    t0=$(date +%s%N)
    "$bin" walk 1 impulse $steps >/dev/null
    t1=$(date +%s%N)
    echo "$v $(( (t1 - t0) ))"
  done
done | python3 -c "
import sys, statistics as st
steps = $steps
d = {}
order = []
for line in sys.stdin:
    k, ns = line.split()
    if k not in d:
        order.append(k)
    d.setdefault(k, []).append(int(ns) / steps)
base = st.median(d['none'])
print('latency probe: one impulse walker, ns per step (process time / steps, warm-up included)')
print(f\"{'delayed value':14s} {'median':>8s} {'p10':>8s} {'vs none':>8s}\")
for k in order:
    v = sorted(d[k])
    print(f'{k:14s} {st.median(v):8.1f} {v[len(v)//10]:8.1f} {st.median(v) - base:+8.1f}')
"
