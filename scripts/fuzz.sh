#!/usr/bin/env bash
# Builds the scene-loader fuzzer (clang-14 + libFuzzer + ASan/UBSan) and runs it over the
# committed corpus in tests/fuzz/corpus/scene_loader for SECONDS (default 30: the smoke run
# of the test command). New inputs go to a scratch folder, not into the repository; to keep
# an interesting one, copy it into the corpus. A crash leaves crash-* / timeout-* files in
# the scratch folder and fails this script: turn each into a test.
#   scripts/fuzz.sh 3600    # a longer run
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
bash scripts/setup.sh --fuzz
cmake --preset fuzz >/dev/null
cmake --build build-fuzz --target scene_loader_fuzzer --parallel "$(nproc)"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch/corpus"' EXIT
mkdir -p "$scratch/corpus"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
echo "fuzz: scene loader for ${seconds}s (artifacts: $scratch)"
./build-fuzz/tests/fuzz/scene_loader_fuzzer -max_total_time="$seconds" -timeout=10 \
  -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$scratch/" -print_final_stats=1 \
  "$scratch/corpus" tests/fuzz/corpus/scene_loader
