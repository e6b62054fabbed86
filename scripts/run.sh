#!/usr/bin/env bash
# The main job on its embedded default: set up, build, then run the default benchmark matrix
# (four shipped scenes × every algorithm × four budgets × two seeds, against
# high-sample references built on first use) into out/matrix/, then the numerical stress
# cases into the same folder, so that its report.html has a robustness section. Extra
# arguments go to `gibench matrix` (for example --config FILE, --out DIR or --resume).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=out/matrix
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do
  if [ "${args[i]}" = --out ] && ((i + 1 < ${#args[@]})); then out=${args[i + 1]}; fi
done
if [[ " $* " != *" --out "* ]]; then
  # A finished earlier run is kept: a new run goes to a fresh folder unless resuming.
  if [ -e "$out/matrix-config.json" ] && [[ " $* " != *" --resume "* ]]; then
    out="out/matrix-$(date +%Y%m%d-%H%M%S)"
  fi
  args+=(--out "$out")
fi
./build/gibench matrix "${args[@]}"
# Exit 1 from stress means some cases fail: they are findings, listed in the report's
# robustness section (tests/stress_expected.txt names the known ones), not a failed job.
stress_status=0
./build/gibench stress --out "$out" || stress_status=$?
if ((stress_status > 1)); then exit "$stress_status"; fi
./build/gibench report "$out"
echo "Results: $out/results.json (images under $out/cells/, report $out/report.html)"
