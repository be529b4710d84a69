#!/usr/bin/env bash
# Prints a scenario of N walkers for SECONDS simulated seconds (the crowd benchmark of
# BENCHMARKS.md): N default characters on a square grid 2 m apart, each walking forward
# (+Z) at 1 m/s.
#
#   scripts/crowd-scenario.sh N SECONDS > crowd.toml
#   target/release/footwork run crowd.toml --out out/crowd
set -euo pipefail
n="${1:?usage: scripts/crowd-scenario.sh N SECONDS}"
seconds="${2:?usage: scripts/crowd-scenario.sh N SECONDS}"
# N a whole number of walkers (at least 1), SECONDS a plain positive number.
case "$n" in
  '' | *[!0-9]* | 0 | 0*) echo "crowd-scenario: N = '$n': allowed a whole number of at least 1" >&2; exit 2 ;;
esac
if ! [[ "$seconds" =~ ^[0-9]+(\.[0-9]+)?$ ]] || ! awk -v s="$seconds" 'BEGIN { exit !(s > 0) }'; then
  echo "crowd-scenario: SECONDS = '$seconds': allowed a positive number such as 10 or 2.5" >&2
  exit 2
fi
side=$(awk -v n="$n" 'BEGIN { s = int(sqrt(n)); if (s * s < n) s++; print s }')
cat <<TOML
schema_version = 1
name = "crowd_${n}"
description = "${n} walkers on a ${side} x ${side} grid, 2 m apart, walking forward at 1 m/s for ${seconds} s."
duration_s = ${seconds}
dt_s = 0.01
TOML
awk -v n="$n" -v side="$side" 'BEGIN {
  for (i = 0; i < n; i++) {
    x = 2.0 * (i % side); z = 2.0 * int(i / side);
    printf "\n[[characters]]\nname = \"walker%d\"\n[characters.start]\nposition_xz_m = [%.1f, %.1f]\n", i, x, z;
    printf "[[characters.commands]]\nat_s = 0.0\nvelocity = { velocity_mps = [0.0, 0.0, 1.0] }\n";
  }
}'
