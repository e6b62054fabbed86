#!/usr/bin/env bash
# Sets up, builds, checks formatting, and runs every test: the ctest suite (unit, analytic
# and statistical tests, the command-line tests) in the Release build, then `gibench check`
# on the default suite (the statistical gates, docs/check.md), then the same ctest suite
# built with AddressSanitizer and UndefinedBehaviorSanitizer (CMakePresets.json, "sanitize";
# without the `faults` tests, which run real check cases in faulty binaries and are not built
# there, docs/check.md, and without the tests whose purpose is statistical power rather than
# new code paths: the committed-pin verification, the CheckFaults cases and the statistical
# BDPT, MLT and Mitsuba comparisons, which render thousands of samples through code the other tests
# reach, at 4-5x the Release time), then a
# 40-second libFuzzer smoke run of five input readers (scripts/fuzz.sh: the scene, OBJ, PLY,
# Mitsuba XML and results readers; the sixth, the matrix configuration, needs the whole
# algorithm library built instrumented and runs in `scripts/fuzz.sh --long`). After the Release suite, the distributed matrix runs against a real
# single-node Slurm started on this machine (tests/slurm_test.sh, about 45 s;
# scripts/setup.sh --slurm installs Slurm and munge).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bash scripts/check-format.sh

echo "== Mitsuba 3 for the peer renderer's test (scripts/setup.sh --mitsuba, docs/peers.md)"
bash scripts/setup.sh --mitsuba

echo "== tests (Release)"
(cd build && ctest --output-on-failure --timeout 900 -j "$(nproc)" -LE slurm)

echo "== distributed matrix on a single-node Slurm (tests/slurm_test.sh)"
bash scripts/setup.sh --slurm
(cd build && ctest --output-on-failure -L slurm)

echo "== gibench check (default suite, docs/check.md)"
check_start=$SECONDS
build/gibench check --out build/check
echo "gibench check took $((SECONDS - check_start)) s"

echo "== tests (AddressSanitizer + UndefinedBehaviorSanitizer)"
cmake --preset sanitize
cmake --build build-sanitize --parallel "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build-sanitize && ctest --output-on-failure --timeout 1800 -j "$(nproc)" -LE 'slurm|faults|statistical_power' \
  -E '^CheckFaults\.|^Bdpt\.(AgreesWith|EveryStrategy|RendersThe|LightTracing)|^Mlt\.(Converges|MultiplexedConverges)|^MitsubaPeer\.')

echo "== fuzz smoke run (five input readers, 40 s in all)"
bash scripts/fuzz.sh --target scene_loader --target obj_mesh --target results \
  --target ply_mesh --target mitsuba_xml 40
