#!/usr/bin/env bash
# Compares two builds of gibench_micro by alternating runs (A, B, A, B, ...), so both see
# the same drift in this shared machine's load; prints the chosen counters of each run.
#
#   scripts/bench-ab.sh OLD_BINARY NEW_BINARY [ROUNDS] [FILTER] [COUNTERS]
#
# ROUNDS defaults to 3, FILTER to PathTracerEfficiency/cornell_box, COUNTERS (an extended
# regular expression over counter names) to target_ratio|target_ratio_single|path_rays_per_s.
# Keep the old binary by copying it before rebuilding:
#   cp build/bench/gibench_micro /tmp/micro_old && cmake --build build
#   scripts/bench-ab.sh /tmp/micro_old build/bench/gibench_micro
set -euo pipefail
if (($# < 2)); then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
old=$1 new=$2 rounds=${3:-3} filter=${4:-PathTracerEfficiency/cornell_box}
counters=${5:-target_ratio|target_ratio_single|path_rays_per_s}
for binary in "$old" "$new"; do
  [[ -x $binary ]] || { echo "bench-ab: $binary is not an executable" >&2; exit 2; }
done
for ((round = 1; round <= rounds; ++round)); do
  for label in old new; do
    binary=$old
    [[ $label == new ]] && binary=$new
    line=$("$binary" --benchmark_filter="$filter" --benchmark_min_time=2 2>/dev/null | tail -n 1)
    values=$(grep -oE "(^| )($counters)=[^ ]+" <<<"$line" | tr -d ' ' | tr '\n' ' ' || true)
    echo "round $round $label: ${values:-no counters matched: $line}"
  done
done
