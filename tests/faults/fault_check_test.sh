#!/usr/bin/env bash
# One fault, end to end, as CI would meet it (docs/check.md, "Faults in the real binary"): a
# gibench built with one production file replaced by a faulty copy (tests/faults/
# CMakeLists.txt) runs `check` on the default suite with an empty reference store, limited
# to the cases named by the expectations. It must exit 1, and every expected gate must have
# failed in check.json. Every gate that failed is printed, so the log shows what else the
# fault tripped.
# Usage: fault_check_test.sh PATH/TO/gibench_fault_NAME CASE:GATE [CASE:GATE ...]
set -uo pipefail
binary=$1
shift
if (($# == 0)); then
  echo "usage: $0 BINARY CASE:GATE..." >&2
  exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cases=()
for expectation in "$@"; do
  case_name=${expectation%%:*}
  if [[ " ${cases[*]-} " != *" --case $case_name "* ]]; then cases+=(--case "$case_name"); fi
done

"$binary" check --store "$work/store" --out "$work/out" "${cases[@]}" >"$work/stdout" 2>"$work/stderr"
status=$?
cat "$work/stdout"
if ((status != 1)); then
  echo "FAIL: $(basename "$binary") check exited $status, expected 1 (a gate fails)"
  cat "$work/stderr"
  exit 1
fi
python3 - "$work/out/check.json" "$@" <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
failed = {(c["name"], g["gate"]) for c in report["cases"] for g in c["gates"] if not g["passed"]}
print("failed gates: " + ", ".join(f"{c}:{g}" for c, g in sorted(failed)))
missing = []
for expectation in sys.argv[2:]:
    case_name, gate = expectation.split(":", 1)
    if (case_name, gate) not in failed:
        missing.append(expectation)
if missing:
    print("FAIL: expected to fail but passed (or absent): " + ", ".join(missing))
    sys.exit(1)
print(f"fault caught: {len(sys.argv) - 2} expected gates failed")
PY
