#!/usr/bin/env bash
# Builds and runs the microbenchmark suite (bench/; docs/performance.md) and fits the growth
# exponents:
#   scripts/bench.sh                      every case, medians of 3 repetitions
#   scripts/bench.sh 'PathTracer|BvhBuild' only the cases matching a regular expression
# Writes out/bench/micro.json (Google Benchmark's JSON, machine context included) and prints
# the table; the numbers and what they mean: docs/performance.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
filter="${1:-.}"
mkdir -p out/bench
build/bench/gibench_micro --benchmark_filter="$filter" --benchmark_min_time=1 \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out=out/bench/micro.json --benchmark_out_format=json
if grep -q '"N":' out/bench/micro.json; then python3 bench/fit_growth.py out/bench/micro.json; fi
