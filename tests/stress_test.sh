#!/usr/bin/env bash
# `gibench stress` end to end (docs/stress.md): the whole run, then every case's mutation.
# Usage: stress_test.sh GIBENCH EXPECTED_LIST
# Fails when a row fails (or a mutation passes) that tests/stress_expected.txt does not list,
# or when a listed row no longer fails; checks stress.json's shape and the exit codes.
set -u
gibench=$1
expected=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0

"$gibench" stress --out "$work/run" >"$work/run.txt" 2>"$work/run.err"
run_rc=$?
"$gibench" stress --mutate --out "$work/mutate" >"$work/mutate.txt" 2>"$work/mutate.err"
mutate_rc=$?

python3 - "$work/run/stress.json" "$work/mutate/stress.json" "$expected" "$run_rc" "$mutate_rc" <<'PY' || status=1
import json, sys
run, mutate = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
lines = [l.split() for l in open(sys.argv[3]) if l.strip() and not l.startswith("#")]
want_fail = {(l[0], l[1]) for l in lines if l[0] != "missed"}
want_missed = {(l[1], l[2]) for l in lines if l[0] == "missed"}
run_rc, mutate_rc = int(sys.argv[4]), int(sys.argv[5])
bad = []
for doc in (run, mutate):
    if doc["schema"] != "gibench-stress/1": bad.append("schema")
    for row in doc["cases"]:
        for key in ("case", "family", "criterion", "algorithm", "status", "figure", "threshold", "detail", "seconds"):
            if key not in row: bad.append(f"row without {key}: {row}")
key = lambda r: (r["case"], r["algorithm"] or "-")
failed = {key(r) for r in run["cases"] if r["status"] == "fail"}
missed = {key(r) for r in mutate["cases"] if r["status"] == "pass"}
for r in sorted(failed - want_fail): bad.append(f"unexpected failure: {r}")
for r in sorted(want_fail - failed): bad.append(f"listed as failing but passes now (update the list): {r}")
for r in sorted(missed - want_missed): bad.append(f"mutation not caught: {r}")
for r in sorted(want_missed - missed): bad.append(f"listed as missed but caught now (update the list): {r}")
if run_rc != (1 if failed else 0): bad.append(f"stress exit code {run_rc}, failures {len(failed)}")
if mutate_rc != (1 if missed else 0): bad.append(f"stress --mutate exit code {mutate_rc}, missed {len(missed)}")
cases = {r["case"] for r in run["cases"]}
if len(cases) < 17: bad.append(f"only {len(cases)} cases ran")
for b in bad: print("FAIL:", b)
print(f"stress: {len(run['cases'])} rows, {len(failed)} expected failures, {len(missed)} known missed mutations, "
      f"{run['total_seconds']:.1f} s + {mutate['total_seconds']:.1f} s")
sys.exit(1 if bad else 0)
PY

# Bad input: exit 2, nothing written.
"$gibench" stress --algorithm nosuch --out "$work/bad1" >/dev/null 2>"$work/bad1.err"
[ $? -eq 2 ] && grep -q "unknown algorithm" "$work/bad1.err" && [ ! -e "$work/bad1/stress.json" ] ||
  { echo "FAIL: stress --algorithm nosuch"; status=1; }
"$gibench" stress --case nosuch --out "$work/bad2" >/dev/null 2>"$work/bad2.err"
[ $? -eq 2 ] && grep -q "unknown stress case" "$work/bad2.err" && [ ! -e "$work/bad2/stress.json" ] ||
  { echo "FAIL: stress --case nosuch"; status=1; }
touch "$work/a-file"
"$gibench" stress --case far-away-1e11 --out "$work/a-file" >/dev/null 2>"$work/bad3.err"
[ $? -eq 2 ] && grep -q "not a folder" "$work/bad3.err" || { echo "FAIL: stress --out FILE"; status=1; }
exit $status
