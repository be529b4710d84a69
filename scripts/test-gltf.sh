#!/usr/bin/env bash
# Validates footwork's glTF export with the Khronos glTF-Validator: builds and runs the
# footwork-anim example `export_scenes` (walk, stairs, bridge) into a temporary folder, and
# the example `rig_samples` (a skinned character in each rig convention, as made and with a
# walk retargeted onto it, .glb and .gltf; `footwork run --character` on two of them), `footwork run` on a two-character scene and the bridge at several frame rates and both rest
# poses (the CLI's one animation.glb of every character), then runs
# tools/validators/validate-gltf.mjs on every .glb. Fails on any validator error or warning,
# and loudly if node or npm is missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
validators="$root/tools/validators"

for tool in node npm cargo; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "error: scripts/test-gltf.sh needs '$tool' on PATH (node and npm: apt-get install nodejs npm)" >&2
    exit 1
  fi
done

# The validator comes from the lock file.
if [ ! -d "$validators/node_modules/gltf-validator" ]; then
  echo "test-gltf: installing the glTF validator (npm ci)"
  (cd "$validators" && npm ci --no-audit --no-fund)
fi

out="$(mktemp -d "${TMPDIR:-/tmp}/footwork-gltf.XXXXXX")"
trap 'rm -rf "$out"' EXIT

# The examples and the footwork command: the release build of scripts/release-build.sh.
# shellcheck source=scripts/release-build.sh
. "$root/scripts/release-build.sh"
(cd "$root" && release_build --quiet)

echo "test-gltf: exporting scenes into $out"
(cd "$root" && "$release_dir/examples/export_scenes" "$out")

shopt -s nullglob
files=("$out"/*.glb)
if [ "${#files[@]}" -lt 3 ]; then
  echo "error: expected 3 .glb files from export_scenes, found ${#files[@]}" >&2
  exit 1
fi

echo "test-gltf: sample rigs of every convention, as made and with a walk added"
(cd "$root" && "$release_dir/examples/rig_samples" "$out/rigs")
rigs=("$out"/rigs/*.glb "$out"/rigs/*.gltf)
if [ "${#rigs[@]}" -lt 24 ]; then
  echo "error: expected 24 glTF files from rig_samples, found ${#rigs[@]}" >&2
  exit 1
fi
files+=("${rigs[@]}")

echo "test-gltf: footwork run at several frame rates"
bin="$release_dir/footwork"
for scene in push_stand bridge; do
  for fps in 24 30 60 100; do
    for rest in t-pose as-is; do
      dir="$out/$scene-$fps-$rest"
      status=0
      "$bin" run "$scene" --out "$dir" --fps "$fps" --rest-pose "$rest" >/dev/null || status=$?
      # 1: an expectation missed; the files are written and still checked.
      if [ "$status" -ne 0 ] && [ "$status" -ne 1 ]; then
        echo "error: footwork run $scene --fps $fps --rest-pose $rest exited $status" >&2
        exit 1
      fi
      files+=("$dir/animation.glb")
    done
  done
done
echo "test-gltf: footwork run --character on sample rigs (the user's file with animations added)"
for rig in mixamo.glb vrm.gltf; do
  dir="$out/character-${rig%.*}"
  "$bin" run walk_path --out "$dir" --character "$out/rigs/$rig" >/dev/null
  files+=("$dir"/character.gl*)
done
node "$validators/validate-gltf.mjs" "${files[@]}"
