# Sourced by the bench scripts that measure a modified copy of the core (stage_profile.sh,
# latency_probe.sh): `scratch_workspace REPO WORK` copies footwork-core and the crates the
# benchmark walker needs to WORK, with the workspace's build settings (.cargo/config.toml),
# its lock file and its manifest reduced to those crates. The repository is not touched.
scratch_workspace() {
  local repo=$1 work=$2
  mkdir -p "$work/crates"
  cp -r "$repo/crates/footwork-core" "$repo/crates/footwork-scenes" "$repo/crates/footwork-anim" \
    "$repo/crates/footwork-bench" "$work/crates/"
  cp -r "$repo/.cargo" "$work/"
  cp "$repo/Cargo.lock" "$work/"
  python3 - "$repo/Cargo.toml" "$work/Cargo.toml" <<'PY'
import re, sys
src = open(sys.argv[1]).read()
members = 'members = ["crates/footwork-core", "crates/footwork-scenes", "crates/footwork-anim", "crates/footwork-bench"]'
src = re.sub(r"\nmembers\s*=\s*\[[^\]]*\]", "\n" + members, src, count=1, flags=re.S)
src = re.sub(r"\ndefault-members\s*=\s*\[[^\]]*\]", "", src, count=1, flags=re.S)
open(sys.argv[2], "w").write(src)
PY
  ln -s "$repo/scenarios" "$work/scenarios"
  if [ -d "$repo/skeletons" ]; then ln -s "$repo/skeletons" "$work/skeletons"; fi
}
