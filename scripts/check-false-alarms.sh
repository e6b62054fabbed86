#!/usr/bin/env bash
# Measures the false-alarm rate of `gibench check` (issue 8; docs/check.md records the
# result): the default suite with unmodified code, run with RUNS different seed offsets
# (1000, 2000, ...), none of them the baselines' own seeds. Prints each run's failing gates,
# then how many runs and how many gate evaluations failed. Too slow for CI (about RUNS
# times the default check); run it after changing a gate, a band or the suite.
#
#   scripts/check-false-alarms.sh [RUNS] [OUT_DIR]      (GIBENCH=path/to/gibench to choose)
set -uo pipefail
cd "$(dirname "$0")/.."
runs=${1:-20}
out=${2:-out/check-false-alarms}
bin=${GIBENCH:-build/gibench}
mkdir -p "$out"
failed_runs=0
for k in $(seq 1 "$runs"); do
  offset=$((k * 1000))
  "$bin" check --seed-offset "$offset" --out "$out/run$k" >"$out/run$k.txt" 2>&1
  rc=$?
  if ((rc == 2)); then
    cat "$out/run$k.txt" >&2
    exit 2
  fi
  if ((rc != 0)); then
    failed_runs=$((failed_runs + 1))
    echo "run $k (seed offset $offset): FAILED"
    grep -E '  FAIL  ' "$out/run$k.txt" | sed 's/^/  /'
  else
    echo "run $k (seed offset $offset): passed"
  fi
done
python3 - "$out" "$runs" <<'PY'
import json, sys
out, runs = sys.argv[1], int(sys.argv[2])
gates = failed = 0
per_gate = {}
for k in range(1, runs + 1):
    report = json.load(open(f"{out}/run{k}/check.json"))
    for case in report["cases"]:
        for gate in case["gates"]:
            key = f'{case["name"]}/{gate["gate"]}'
            gates += 1
            per_gate.setdefault(key, 0)
            if not gate["passed"]:
                failed += 1
                per_gate[key] += 1
print(f"gate evaluations: {gates}, failed: {failed} ({100.0 * failed / max(gates, 1):.2f}%)")
for key, n in sorted(per_gate.items()):
    if n:
        print(f"  {key}: {n} of {runs}")
PY
echo "false alarms: $failed_runs of $runs runs failed"
