#!/usr/bin/env bash
# Measures the false-alarm rate of `gibench check` (docs/check.md records the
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

# The smallest bias each gate detects (docs/check.md): per run, the smallest scale of the test
# images 1 + delta at which the gate fails; the largest over the runs is the bias that fails
# in every run. Also the smallest p-value of each aggregate gate over the runs.
scales, smallest_p = {}, {}
for k in range(1, runs + 1):
    report = json.load(open(f"{out}/run{k}/check.json"))
    for case in report["cases"]:
        for gate in case["gates"]:
            key = f'{case["name"]}/{gate["gate"]}'
            record = gate["record"]
            if "detectable_scale" in record:
                d = record["detectable_scale"]
                below, above = scales.setdefault(key, [0.0, 0.0])
                scales[key] = [None if below is None or d["below"] is None else min(below, d["below"]),
                               None if above is None or d["above"] is None else max(above, d["above"])]
            p = record.get("p_value")
            if p is None and record.get("smallest_p_values") and "region" in record["smallest_p_values"][0]:
                p = record["smallest_p_values"][0]["p_value"]
            if p is not None:
                smallest_p[key] = min(smallest_p.get(key, 1.0), p)
print("smallest bias that fails in every run (scale of the test images - 1):")
for key, (below, above) in sorted(scales.items()):
    show = lambda v: "never" if v is None else f"{100.0 * v:+.2f}%"
    print(f"  {key}: below {show(below)}, above {show(above)}")
print("smallest p-value of the aggregate gates over the runs:")
for key, p in sorted(smallest_p.items()):
    print(f"  {key}: {p:.2g}")
PY
echo "false alarms: $failed_runs of $runs runs failed"
