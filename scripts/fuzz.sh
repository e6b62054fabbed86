#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14 + libFuzzer + ASan/UBSan, CMakePresets.json "fuzz"),
# one per input reader: scene_loader (scene files), obj_mesh (OBJ meshes), matrix_config
# (matrix configurations), results (results.json as `gibench report` reads it), ply_mesh
# (PLY meshes) and mitsuba_xml (Mitsuba 3 XML scenes), and runs
# them one after another, each over its committed corpus tests/fuzz/corpus/<target>/ with the
# dictionary tests/fuzz/dictionaries/<target>.dict (docs/testing.md, "Fuzzing").
#
#   scripts/fuzz.sh [SECONDS]                the smoke run of the test command: SECONDS
#                                            (default 30) split evenly between the targets
#   scripts/fuzz.sh --long [SECONDS_EACH]    each target for SECONDS_EACH (default 3600: an
#                                            hour each, six hours in all)
#   scripts/fuzz.sh --target NAME ...        only that target (repeatable), with either mode
#
# New inputs go to a scratch folder, not into the repository (the smoke run deletes them; a
# --long run keeps them, with each target's log, to merge into the corpus with
# `-merge=1`). A crash, a leak, undefined behaviour, an exception other than InputError, a
# 10-second input or more than 2 GB of memory stops that target and leaves crash-*, leak-*,
# timeout-* or oom-* in the scratch folder; the remaining targets still run, and the script
# then fails naming the targets that failed. Turn each such input into a test.
set -euo pipefail
cd "$(dirname "$0")/.."

all_targets=(scene_loader obj_mesh matrix_config results ply_mesh mitsuba_xml)
long=0
seconds=""
targets=()
while (($#)); do
  case "$1" in
    --long) long=1 ;;
    --target)
      [[ $# -ge 2 ]] || { echo "fuzz.sh: --target needs a name (${all_targets[*]})" >&2; exit 2; }
      [[ " ${all_targets[*]} " == *" $2 "* ]] ||
        { echo "fuzz.sh: unknown target '$2' (${all_targets[*]})" >&2; exit 2; }
      targets+=("$2")
      shift ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *)
      [[ "$1" =~ ^[0-9]+$ && -z "$seconds" ]] ||
        { echo "fuzz.sh: unexpected argument '$1' (see --help)" >&2; exit 2; }
      seconds=$1 ;;
  esac
  shift
done
((${#targets[@]})) || targets=("${all_targets[@]}")
if ((long)); then
  seconds_each=${seconds:-3600}
else
  # At least 1 s each, so a short smoke run still starts every target.
  seconds_each=$(( ${seconds:-30} / ${#targets[@]} ))
  ((seconds_each >= 1)) || seconds_each=1
fi

bash scripts/setup.sh --fuzz
cmake --preset fuzz >/dev/null
build_targets=()
for t in "${targets[@]}"; do build_targets+=("${t}_fuzzer"); done
cmake --build build-fuzz --target "${build_targets[@]}" --parallel "$(nproc)"

scratch=$(mktemp -d)
((long)) || trap 'rm -rf "$scratch"/*/corpus' EXIT  # the smoke run keeps only artifacts
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
for t in "${targets[@]}"; do
  mkdir -p "$scratch/$t/corpus"
  echo "fuzz: $t for ${seconds_each}s (artifacts: $scratch/$t)"
  if ! ./build-fuzz/tests/fuzz/"${t}_fuzzer" -max_total_time="$seconds_each" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -dict="tests/fuzz/dictionaries/$t.dict" \
      -artifact_prefix="$scratch/$t/" -print_final_stats=1 \
      "$scratch/$t/corpus" "tests/fuzz/corpus/$t" 2>&1 | tee "$scratch/$t/fuzz.log"; then
    failed+=("$t")
  fi
done
if ((${#failed[@]})); then
  echo "fuzz: FAILED: ${failed[*]} (inputs in $scratch/<target>/)" >&2
  exit 1
fi
if ((long)); then
  echo "fuzz: no failures in ${targets[*]} (logs and new inputs: $scratch)"
else
  rm -rf "$scratch"
  echo "fuzz: no failures in ${targets[*]}"
fi
