#!/usr/bin/env bash
# The main job on its embedded default: set up, build, then run the default benchmark matrix
# (four shipped scenes × every algorithm × four budgets × two seeds, against
# high-sample references built on first use) into out/matrix/. Extra arguments go to
# `gibench matrix` (for example --config FILE, --out DIR or --resume).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
if [[ " $* " == *" --out "* ]]; then
  ./build/gibench matrix "$@"
  exit
fi
out=out/matrix
# A finished earlier run is kept: a new run goes to a fresh folder unless resuming.
if [ -e "$out/matrix-config.json" ] && [[ " $* " != *" --resume "* ]]; then
  out="out/matrix-$(date +%Y%m%d-%H%M%S)"
fi
./build/gibench matrix --out "$out" "$@"
echo "Results: $out/results.json (images under $out/cells/)"
