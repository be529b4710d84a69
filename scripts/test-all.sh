#!/usr/bin/env bash
# Runs every check of `make test` and ends with one summary line "N passed, N failed" that
# counts individual tests (cargo's and node's) plus each lint/validator stage as one test.
# A stage that cannot run (a missing tool it failed to install) counts as failed, never as
# skipped.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
logs="$(mktemp -d "${TMPDIR:-/tmp}/footwork-test.XXXXXX")"
passed=0
failed=0
failed_stages=()
# Wall-clock seconds and CPU seconds (user + system, of the processes the stage ran: on a
# shared machine the wall time is inflated, the CPU time much less) of each stage, in order,
# for the table at the end.
stage_names=()
stage_seconds=()
stage_cpu=()
stage_disk=()
start_all=$(date +%s)

# Sets cpu_now to the CPU seconds (user + system) of every child process that has ended, from
# `times` (run in this shell: in a subshell it would see only the subshell's children).
children_cpu() {
  # One file per shell (taken here: inside $(...) BASHPID is that subshell's): the
  # background deps subshell measures itself at the same time.
  local file="$logs/times.$BASHPID.txt"
  times >"$file"
  cpu_now=$(awk 'NR == 2 {
    split($1, u, /[ms]/); split($2, s, /[ms]/)
    printf "%.0f", u[1] * 60 + u[2] + s[1] * 60 + s[2]
  }' "$file")
}

# Sets disk_now to the size of the build directory and the space left on its disk: a full
# disk fails a stage with "No space left on device" in the middle of a compile, and the table
# at the end says which stage filled it.
disk_use() {
  local target=${CARGO_TARGET_DIR:-target} size avail
  size=$(du -sm "$target" 2>/dev/null | awk '{print $1}')
  avail=$(df -Pm . 2>/dev/null | awk 'NR == 2 {print $4}')
  disk_now="target ${size:-0} MB, ${avail:-?} MB free"
}

# Records that stage $1 took $2 wall seconds and $3 CPU seconds and says so, with the disk
# use after it.
record_time() {
  disk_use
  stage_names+=("$1")
  stage_seconds+=("$2")
  stage_cpu+=("$3")
  stage_disk+=("$disk_now")
  echo "=== $1 took $2 s (CPU $3 s; $disk_now)"
}

# Adds the counts a runner printed in its log to the totals.
count_tests() {
  local log=$1 p f
  # cargo: "test result: ok. 13 passed; 0 failed; ..."
  p=$(grep -Eo 'test result: [a-zA-Z]+\. [0-9]+ passed; [0-9]+ failed' "$log" | awk '{s+=$4} END {print s+0}')
  f=$(grep -Eo 'test result: [a-zA-Z]+\. [0-9]+ passed; [0-9]+ failed' "$log" | awk '{s+=$6} END {print s+0}')
  # node --test: "# pass 4" / "# fail 0"
  p=$((p + $(grep -Eo '^# pass [0-9]+' "$log" | awk '{s+=$3} END {print s+0}')))
  f=$((f + $(grep -Eo '^# fail [0-9]+' "$log" | awk '{s+=$3} END {print s+0}')))
  # pytest: "===== 12 passed, 1 failed in 3.21s =====" (either count may be absent)
  local summary
  summary=$(grep -E '^=+ .*(passed|failed|error).* in [0-9.]+s' "$log" | tail -1)
  if [ -n "$summary" ]; then
    p=$((p + $(grep -Eo '[0-9]+ passed' <<<"$summary" | awk '{s+=$1} END {print s+0}')))
    f=$((f + $(grep -Eo '[0-9]+ (failed|error|errors)' <<<"$summary" | awk '{s+=$1} END {print s+0}')))
  fi
  passed=$((passed + p))
  failed=$((failed + f))
}

# Runs one stage; a stage with no test counts of its own counts as one test.
stage() {
  local name=$1 counted=$2
  shift 2
  local log="$logs/$name.log"
  echo "=== $name: $*"
  local before_p=$passed before_f=$failed start cpu
  start=$(date +%s)
  children_cpu
  cpu=$cpu_now
  "$@" 2>&1 | tee "$log"
  local rc=${PIPESTATUS[0]}
  children_cpu
  record_time "$name" $(($(date +%s) - start)) $((cpu_now - cpu))
  if [ "$counted" = counted ]; then
    count_tests "$log"
  fi
  if [ "$rc" -ne 0 ]; then
    failed_stages+=("$name")
    # A failing stage with no failing test of its own (a build error) still counts.
    if [ "$failed" -eq "$before_f" ]; then failed=$((failed + 1)); fi
  elif [ "$counted" != counted ] || [ "$passed" -eq "$before_p" ]; then
    passed=$((passed + 1))
  fi
}

disk_use
echo "=== disk before the stages: $disk_now"
stage fmt plain cargo fmt --all --check
# What the script stages install (chromium, the Python venv, npm packages), downloaded while
# the Rust stages compile; the scripts call it again and fail loudly if something is missing.
deps_log="$logs/install-test-deps.log"
(
  start=$(date +%s)
  rc=0
  scripts/install-test-deps.sh all || rc=$?
  children_cpu
  echo "install-test-deps took $(($(date +%s) - start)) s (CPU $cpu_now s)"
  exit "$rc"
) >"$deps_log" 2>&1 &
deps_pid=$!
stage clippy plain cargo clippy --workspace --all-targets -- -D warnings
stage clippy-wasm plain cargo clippy -p footwork-wasm -p footwork-embed -p footwork-core -p footwork-scenes -p footwork-anim --target wasm32-unknown-unknown --no-default-features -- -D warnings
stage rustdoc plain env RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps
# The packages of scripts/release-build.sh, whose build every script below reuses.
# shellcheck source=scripts/release-build.sh
. scripts/release-build.sh
stage cargo-test counted cargo test "${release_selection[@]}" --release --no-fail-fast
echo "=== install-test-deps (in the background since the fmt stage): waiting for it"
deps_rc=0
wait "$deps_pid" || deps_rc=$?
cat "$deps_log"
[ "$deps_rc" -eq 0 ] || echo "=== install-test-deps failed (exit $deps_rc); the stages that need it install again or fail"
# Its CPU as it measured it (bash reaps a background job whenever it ends, so the CPU
# counted by the stage around that moment includes it too).
deps_seconds=$(awk '/^install-test-deps took/ {print $3}' "$deps_log" | tail -1)
deps_cpu=$(awk '/^install-test-deps took/ {print $6}' "$deps_log" | tail -1)
record_time "deps (bg)" "${deps_seconds:-0}" "${deps_cpu:-0}"
# Each script is a stage; a listed script that is missing or not executable fails, never skips.
for s in scripts/test-gltf.sh scripts/test-viewer.sh scripts/test-cli.sh scripts/test-capi.sh scripts/test-bevy.sh scripts/test-python.sh scripts/test-package.sh; do
  if [ -x "$s" ]; then
    stage "$(basename "$s" .sh)" counted "$s"
  else
    echo "=== $(basename "$s" .sh): $s is missing or not executable"
    failed_stages+=("$(basename "$s" .sh)")
    failed=$((failed + 1))
  fi
done

echo
echo "stage times (wall clock and CPU, user + system; deps (bg) ran beside the stages before it):"
printf '  %-12s %7s %7s  %s\n' stage wall CPU "disk after it"
for i in "${!stage_names[@]}"; do
  printf '  %-12s %5d s %5d s  %s\n' "${stage_names[$i]}" "${stage_seconds[$i]}" "${stage_cpu[$i]}" "${stage_disk[$i]}"
done
children_cpu
printf '  %-12s %5d s %5d s\n' total $(($(date +%s) - start_all)) "$cpu_now"
if [ ${#failed_stages[@]} -gt 0 ]; then
  echo "failed stages: ${failed_stages[*]}"
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
