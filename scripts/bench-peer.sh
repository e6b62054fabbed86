#!/usr/bin/env bash
# Times gibench's path tracer against Mitsuba 3 on Mitsuba's own Cornell box: the same XML
# file (scenes/mitsuba/cornell-box.xml, written by `mitsuba.cornell_box()`), loaded natively
# by Mitsuba and through gibench's Mitsuba XML importer, rendered alternately, best time of
# the runs, and the per-sample variance of each from the spread of independent renders.
# Prints samples/s, per-sample variance and the efficiency ratio (docs/performance.md,
# "Against Mitsuba 3"). A benchmark, not a test: nothing in CI runs or gates on it.
#
#   scripts/bench-peer.sh [--variant llvm_ad_rgb|scalar_rgb] [--spp N] [--runs K]
#                         [--resolution N] [--max-bounces B] [--out DIR]
#
# Installs what it needs on first use (`scripts/setup.sh --mitsuba`: Debian's libllvm19,
# Dr.Jit's LLVM back end, found through DRJIT_LIBLLVM_PATH, and Mitsuba 3 from PyPI in the
# virtual environment .venv-mitsuba, or $GIBENCH_MITSUBA_VENV when set). Builds gibench in
# Release first.
set -euo pipefail
cd "$(dirname "$0")/.."

llvm=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1
if [ -n "${GIBENCH_MITSUBA_VENV:-}" ]; then
  venv=$GIBENCH_MITSUBA_VENV
else
  bash scripts/setup.sh --mitsuba
  venv=.venv-mitsuba
fi
if [ ! -x build/gibench ]; then
  cmake --preset release
fi
cmake --build build --target gibench --parallel "$(nproc)" >/dev/null

export DRJIT_LIBLLVM_PATH=$llvm
exec "$venv/bin/python" scripts/bench_peer.py --gibench build/gibench \
  --scene scenes/mitsuba/cornell-box.xml "$@"
