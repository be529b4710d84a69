#!/usr/bin/env bash
# Where the impulse walker's step spends its instructions, stage by stage (callgrind,
# inclusive). The step's stages are inlined into `Character::step` in a normal build, so this
# script copies footwork-core to a scratch workspace, marks the stage functions
# `#[inline(never)]` there (the repository is not touched), steps the footwork-bench walker
# (walk_path's character at 1.3 m/s, warmed up) 1000 and 3000 steps, and prints the
# difference per step. The out-of-line build costs a few percent more than the inlined one.
# Usage: bench/stage_profile.sh
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
work=${STAGE_PROFILE_DIR:-/tmp/footwork-stage-profile}
rm -rf "$work"
. bench/scratch_workspace.sh
scratch_workspace "$repo" "$work"
stages="follow_supports desired_motion limit_turn_rate speed_with_integral_action
  apply_external_forces update_gait apply_stance_controls solve_legs move_feet plan_foothold
  detect_contacts_and_falls support_polygon height_above_support leg_geometry stance_sides
  push_off touch_down lift_off leg_constraint"
# Forced inlining would conflict with the out-of-line marks: drop it in the copy.
sed -i '/^ *#\[inline(always)\]$/d' "$work/crates/footwork-core/src/character.rs"
sed -i '/^ *#\[inline\]$/d' "$work/crates/footwork-core/src/character.rs"
for f in $stages; do
  sed -i -E "s/^    (pub\(crate\) )?fn $f\(/    #[inline(never)]\n    \1fn $f(/" "$work/crates/footwork-core/src/character.rs"
done
# The body's rotation step too (forced inline into the character's step in the repository).
sed -i '/^ *#\[inline(always)\]$/d' "$work/crates/footwork-core/src/body.rs"
sed -i -E "s/^    pub fn integrate_rotation_lagged\(/    #[inline(never)]\n    pub fn integrate_rotation_lagged(/" "$work/crates/footwork-core/src/body.rs"
export CARGO_TARGET_DIR=$work/target
(cd "$work" && cargo build --quiet --release -p footwork-bench --example profile_step)
bin=$work/target/release/examples/profile_step
run() { valgrind --tool=callgrind --callgrind-out-file="$work/cg.$1.out" "$bin" walk 1 impulse "$1" >/dev/null 2>&1; }
run 1000
run 3000
python3 - "$work/cg.1000.out" "$work/cg.3000.out" <<'PY'
import re, subprocess, sys

def inclusive(path):
    out = subprocess.run(["callgrind_annotate", "--inclusive=yes", path],
                         capture_output=True, text=True).stdout
    costs = {}
    for line in out.splitlines():
        m = re.match(r"\s*([\d,]+) \([^)]*\)\s+\S+?:(\S+)", line)
        if m and ("footwork_core" in m.group(2) or "libm" in m.group(2)):
            name = m.group(2)
            costs[name] = max(costs.get(name, 0), int(m.group(1).replace(",", "")))
    return costs

a, b = inclusive(sys.argv[1]), inclusive(sys.argv[2])
per_step = {k: (b[k] - a.get(k, 0)) / 2000 for k in b}
total = per_step.get("footwork_core::world::World::step", 0)
print("inclusive instructions per step of one impulse walker (stages out of line)")
for name, v in sorted(per_step.items(), key=lambda kv: -kv[1]):
    if v >= 10 and "step_n" not in name:
        print(f"{v:8.0f} {100 * v / total:5.1f}%  {name}")
PY
