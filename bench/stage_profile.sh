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
# A fresh scratch folder of its own, removed on exit (never a folder someone else made).
work=$(mktemp -d /tmp/footwork-stage-profile.XXXXXX)
trap 'rm -rf "$work"' EXIT
. bench/scratch_workspace.sh
scratch_workspace "$repo" "$work"
# The stages of character/mod.rs and the helpers they call, each marked where it is defined:
# a method of `Character` in character/*.rs, or a free function in planner.rs (the foothold
# plan; `plan_foothold` is both the swing's method that gathers its inputs and the plan).
stages="follow_supports command desired_motion limit_turn_rate speed_with_integral_action
  external_loads apply_external_loads update_gait apply_stance_controls solve_legs
  apply_leg_impulses record_leg_outcomes integrate_body move_foot
  plan_foothold detect_contacts_and_falls support_polygon height_above_support leg_geometry
  stance_sides push_off touch_down lift_off leg_constraint"
core=$work/crates/footwork-core/src
files=("$core"/character/*.rs "$core/planner.rs")
# Forced inlining would conflict with the out-of-line marks: drop it in the copy.
sed -i -E '/^ *#\[inline(\(always\))?\]$/d' "${files[@]}"
for f in $stages; do
  # A method (indented four spaces) or a free function (at the start of the line).
  def="^(    )?(pub(\([a-z]+\))? )?fn $f[(<]"
  if ! grep -qE "$def" "${files[@]}"; then
    echo "stage_profile: no function $f in character/*.rs or planner.rs; update the stages list" >&2
    exit 1
  fi
  sed -i -E "s/$def/\1#[inline(never)]\n&/" "${files[@]}"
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
        # "cost (share)  file:function [binary]"; a method of an impl in a submodule reads
        # `module::<impl Type>::method` (with a space), shortened to the type's last name.
        m = re.match(r"\s*([\d,]+) \([^)]*\)\s+\S+?:(.+?)(?: \[[^\]]*\])?$", line)
        if m and ("footwork_core" in m.group(2) or "libm" in m.group(2)):
            name = re.sub(r"<impl (?:\w+::)*(\w+)>", r"<impl \1>", m.group(2))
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
