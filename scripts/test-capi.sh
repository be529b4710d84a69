#!/usr/bin/env bash
# The C library from C: builds libfootwork (shared and static), compiles the C examples and
# the C bad-input test with `cc` against it, and checks that
#   - examples/c/walk.c prints what the Rust API prints for walk_path (steps, final CoM,
#     touchdowns, gait, digest: crates/footwork-embed/examples/walk.rs), and that its digest is
#     the scenes runner's, the `footwork` command's path (footwork-wasm's native_digest),
#   - examples/c/game_loop.c runs its fixed-step loop to the end,
#   - the C example in crates/footwork-capi/README.md compiles and runs,
#   - crates/footwork-capi/tests/c/errors.c (linked statically) gets a status code and a
#     message for every bad input,
#   - crates/footwork-capi/tests/c/rig.c: footwork's skeleton bound as an engine's rig gets
#     footwork's pose as its local rotations, and bad rigs get status codes and messages,
#   - crates/footwork-capi/tests/c/governed.c: a 2 m/s command up the built-in stairs reads
#     FW_LIMIT_STAIRS and its limit through fw_character_governed.
# The stage counts as one test; any failure fails it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
command -v cc >/dev/null || { echo "error: no C compiler (cc) found" >&2; exit 1; }

target="${CARGO_TARGET_DIR:-$root/target}"
lib="$target/release"
include="crates/footwork-capi/include"
out="$(mktemp -d "${TMPDIR:-/tmp}/footwork-capi.XXXXXX")"
trap 'rm -rf "$out"' EXIT
cflags=(-std=c99 -pedantic -Wall -Wextra -Werror -I "$include")

echo "--- building libfootwork (the release build of scripts/release-build.sh)"
# shellcheck source=scripts/release-build.sh
. scripts/release-build.sh
release_build
test -f "$lib/libfootwork.so" -o -f "$lib/libfootwork.dylib"
test -f "$lib/libfootwork.a"
export LD_LIBRARY_PATH="$lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export DYLD_LIBRARY_PATH="$lib${DYLD_LIBRARY_PATH:+:$DYLD_LIBRARY_PATH}"

echo "--- examples/c/walk.c against the shared library"
cc "${cflags[@]}" examples/c/walk.c -L "$lib" -lfootwork -o "$out/walk"
"$out/walk" | tee "$out/walk-c.txt"
"$lib/examples/walk" >"$out/walk-rust.txt"
if ! diff -u "$out/walk-rust.txt" "$out/walk-c.txt"; then
  echo "FAILED: walk.c differs from the Rust run (crates/footwork-embed/examples/walk.rs)" >&2
  exit 1
fi
c_digest=$(awk '$1 == "digest" {print $2}' "$out/walk-c.txt")
runner=$("$lib/examples/native_digest" walk_path)
echo "scenes runner: $runner"
if [ "$runner" != "walk_path $(awk '$1 == "steps" {print $2}' "$out/walk-c.txt") $c_digest" ]; then
  echo "FAILED: walk.c's digest $c_digest is not the scenes runner's ($runner)" >&2
  exit 1
fi
echo "ok walk.c = Rust API = scenes runner: digest $c_digest"

echo "--- examples/c/game_loop.c"
cc "${cflags[@]}" examples/c/game_loop.c -L "$lib" -lfootwork -lm -o "$out/game_loop"
"$out/game_loop"
echo "ok game_loop.c"

echo "--- the C example of crates/footwork-capi/README.md"
awk '/^```c$/ {on = 1; next} /^```$/ {on = 0} on' crates/footwork-capi/README.md >"$out/readme.c"
test -s "$out/readme.c"
cc "${cflags[@]}" "$out/readme.c" -L "$lib" -lfootwork -o "$out/readme"
"$out/readme"
echo "ok README example"

echo "--- tests/c/errors.c against the static library"
cc "${cflags[@]}" crates/footwork-capi/tests/c/errors.c "$lib/libfootwork.a" -lpthread -ldl -lm \
  -o "$out/errors"
"$out/errors"
echo "ok errors.c"

echo "--- tests/c/rig.c (an engine's own skeleton as a rig) against the shared library"
cc "${cflags[@]}" crates/footwork-capi/tests/c/rig.c -L "$lib" -lfootwork -lm -o "$out/rig"
"$out/rig"
echo "ok rig.c"

echo "--- tests/c/governed.c (the command governor's limit on stairs) against the shared library"
cc "${cflags[@]}" crates/footwork-capi/tests/c/governed.c -L "$lib" -lfootwork -o "$out/governed"
"$out/governed"
echo "ok governed.c"
