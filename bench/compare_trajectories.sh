#!/usr/bin/env bash
# How far the built-in scenarios' motion moved between two revisions of the core: every
# built-in, its own legs and spring-damper legs, each character's CoM compared step by step
# (the largest distance over the run, and after 10 s), its steps, fall, peak leg force and
# slips, and whether the two runs had the same bits at every step (a hash of the world digest
# after each step). REV is built from a scratch copy (`git archive`), the work tree as it is.
# Usage: bench/compare_trajectories.sh REV [SCENARIO...]
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
rev=${1:?usage: bench/compare_trajectories.sh REV [SCENARIO...]}
shift
work=$(mktemp -d /tmp/footwork-compare.XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/old"
git archive "$rev" | tar -x -C "$work/old"
# The dump tool of the work tree, in the old copy too (it may predate it).
cp crates/footwork-bench/examples/trajectory_dump.rs "$work/old/crates/footwork-bench/examples/"
. bench/scratch_workspace.sh
scratch_workspace "$work/old" "$work/old-ws"
scratch_workspace "$repo" "$work/new-ws"
for side in old new; do
  (cd "$work/$side-ws" && CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$repo/target}/compare-$side \
    cargo run --quiet --release -p footwork-bench --example trajectory_dump -- "$@" > "$work/$side.txt")
done
python3 - "$work/old.txt" "$work/new.txt" <<'PY'
import sys, math
def load(path):
    com, summ, digest = {}, {}, {}
    for line in open(path):
        f = line.split()
        if f[0] == 'com':
            com.setdefault(tuple(f[1:4]), {})[int(f[4])] = tuple(map(float, f[5:8]))
        elif f[0] == 'summary':
            summ[tuple(f[1:4])] = dict(kv.split('=') for kv in f[4:])
        elif f[0] == 'digest':
            digest[tuple(f[1:3])] = f[3]
        else:
            summ.setdefault(tuple(f[1:3]) + ('diverged',), {})['at'] = f[3]
    return com, summ, digest
oc, os_, od = load(sys.argv[1]); nc, ns, nd = load(sys.argv[2])
# bits: whether the two runs' worlds hashed the same after every step (an old revision
# without the digest lines reads '?').
def bits(key):
    run = key[:2]
    if run not in od or run not in nd: return '?'
    return 'same' if od[run] == nd[run] else 'differ'
print(f"{'scenario':<16}{'legs':<9}{'ch':>3}{'max dCoM m':>12}{'dCoM@10s':>10}  steps old/new  fell old/new  peak BW old/new  slips old/new  bits")
for key in sorted(os_):
    if key not in ns or key not in oc: continue
    a, b = oc[key], nc.get(key, {})
    common = sorted(set(a) & set(b))
    d = [math.dist(a[k], b[k]) for k in common]
    at10 = math.dist(a[999], b[999]) if 999 in a and 999 in b else float('nan')
    o, n = os_[key], ns[key]
    print(f"{key[0]:<16}{key[1]:<9}{key[2]:>3}{max(d):>12.4f}{at10:>10.4f}  {o['steps']:>5}/{n['steps']:<5}   {o['fell']:>5}/{n['fell']:<5}  {o['peak_bw']:>7}/{n['peak_bw']:<7}  {o['slips']:>4}/{n['slips']:<4}  {bits(key)}")
runs = sorted(set(od) & set(nd))
same = sum(od[r] == nd[r] for r in runs)
print(f"runs whose every step has the same bits (world digest): {same} of {len(runs)}")
PY
