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
# Installs what it needs on first use: Debian's libllvm19 (Dr.Jit's LLVM back end, found
# through DRJIT_LIBLLVM_PATH) and Mitsuba 3 from PyPI in a virtual environment
# (.venv-mitsuba, or $GIBENCH_MITSUBA_VENV). Builds gibench in Release first.
set -euo pipefail
cd "$(dirname "$0")/.."

venv=${GIBENCH_MITSUBA_VENV:-.venv-mitsuba}
llvm=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1

if [ ! -e "$llvm" ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd=sudo
  $sudo_cmd apt-get install -y --no-install-recommends libllvm19
fi
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet mitsuba numpy
fi
if [ ! -x build/gibench ]; then
  cmake --preset release
fi
cmake --build build --target gibench --parallel "$(nproc)" >/dev/null

export DRJIT_LIBLLVM_PATH=$llvm
exec "$venv/bin/python" scripts/bench_peer.py --gibench build/gibench \
  --scene scenes/mitsuba/cornell-box.xml "$@"
