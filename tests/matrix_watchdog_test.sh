#!/usr/bin/env bash
# The matrix watchdog end to end (docs/results-schema.md, "The watchdog"), with a tiny matrix
# of three cells on a 16×16 Cornell box, path, whitted and path again (a second variant,
# "path-after"), run in that order by one cell process. HANGING_GIBENCH is the fault binary
# gibench_fault_whitted_hangs (tests/faults/CMakeLists.txt), whose Whitted render never
# returns; its path cells are the production ones.
#   - a hanging cell is killed at its deadline (10 × a 0.1 s budget, raised to the 2 s
#     minimum), recorded as failed with the watchdog's reason, and the run goes on in a new
#     cell process: the cells before and after it are ok, exit code 1 as for any failed cell,
#     results.json and the report are written; a --resume with a working binary computes
#     only that cell;
#   - --watchdog-seconds bounds a sample-budget cell, which has no deadline from the factor;
#   - a cell process that dies of a signal is recorded as crashed, with the signal;
#   - a supervisor killed with SIGKILL leaves no cell process behind;
#   - without a hang, the watchdog changes nothing: the same images as --watchdog 0.
# Usage: matrix_watchdog_test.sh PATH/TO/gibench PATH/TO/HANGING_GIBENCH SOURCE_DIR
set -uo pipefail
gibench=$1
hanging=$2
scenes=$(cd "$3" && pwd)/scenes
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/cli_checks.sh"

# matrix_config FILE BUDGET: the three-cell matrix with one budget.
matrix_config() {
  cat >"$1" <<JSON
{"format": 1, "name": "watchdog-test", "scenes": ["$scenes/cornell-box.json"],
 "resolution": [16, 16], "algorithms": [{"name": "path"}, {"name": "whitted"},
   {"name": "path", "label": "path-after"}],
 "budgets": [$2], "seeds": [1], "reference": {"samples": 16}}
JSON
}
matrix_config "$work/timed.json" '{"seconds": 0.1}'
matrix_config "$work/sampled.json" '{"samples": 2}'
store=$work/store
path_cell=cornell-box__path__0.1s__seed1
whitted_cell=cornell-box__whitted__0.1s__seed1
after_cell=cornell-box__path-after__0.1s__seed1

# cell_field DIR CELL-ID EXPRESSION: a field of a cell in DIR/results.json, by Python.
cell_field() {
  python3 - "$1/results.json" "$2" "$3" <<'PY'
import json, sys
results = json.load(open(sys.argv[1]))
cell = next(c for c in results["cells"] if c["id"] == sys.argv[2])
print(eval(sys.argv[3], {"cell": cell, "results": results}))
PY
}
# cell_processes DIR: the cell processes working in DIR (their command line names it).
cell_processes() { pgrep -f -- "--out $1 .*--worker" || true; }
# child_of PID: supervisor PID's cell process, once it has one (at most 10 s).
child_of() {
  for _ in $(seq 1 200); do
    local child
    child=$(pgrep -P "$1" -f -- "--worker" | head -1)
    [ -n "$child" ] && { echo "$child"; return; }
    sleep 0.05
  done
}
# wait_for_cell DIR INDEX: until DIR's cell process has started cell INDEX, which it says
# first in its log (at most 20 s).
wait_for_cell() {
  for _ in $(seq 1 400); do
    grep -qs -- "--worker: cell $2," "$1"/cells/*/.worker.log && return 0
    sleep 0.05
  done
  return 1
}

# 1. A hanging cell, killed by the factor's deadline.
start=$(date +%s.%N)
"$hanging" matrix --config "$work/timed.json" --out "$work/hang" --store "$store" \
  --watchdog 10 >"$work/stdout" 2>"$work/stderr"
status=$?
seconds=$(python3 -c "print($(date +%s.%N) - $start)")
[ "$status" -eq 1 ] || { echo "hang run: exit $status"; tail -5 "$work/stderr"; }
check "a hung cell makes the run exit 1" [ "$status" -eq 1 ]
check "the run ends in bounded time (${seconds} s)" python3 -c "assert $seconds < 20"
check "results.json is complete" [ "$(cell_field "$work/hang" "$path_cell" 'results["complete"]')" = True ]
check "the cell before it is ok" [ "$(cell_field "$work/hang" "$path_cell" 'cell["status"]')" = ok ]
check "the cell after it is ok" [ "$(cell_field "$work/hang" "$after_cell" 'cell["status"]')" = ok ]
check "the hung cell is failed" [ "$(cell_field "$work/hang" "$whitted_cell" 'cell["status"]')" = failed ]
reason=$(cell_field "$work/hang" "$whitted_cell" 'cell["reason"]')
check "the reason names the watchdog and its rule ($reason)" \
  python3 -c "import re, sys; assert re.fullmatch(r'watchdog: killed after 2\.\d s \(10 × the 0\.1s budget, raised to the 2 s minimum\)', sys.argv[1])" "$reason"
check "the record says how it was killed" \
  [ "$(cell_field "$work/hang" "$whitted_cell" 'cell["watchdog"]["signal"]')" = "SIGTERM (Terminated)" ]
check "the summary counts it failed" \
  [ "$(cell_field "$work/hang" "$path_cell" 'results["summary"]["failed"]')" = 1 ]
check "the failure is on stderr" stderr_has "failed: watchdog: killed after"
check "the report is written" [ -s "$work/hang/report.html" ]
check "the hung cell's part of the process output is kept" \
  grep -q -- "--worker: cell 1, $whitted_cell" "$work/hang/cells/$whitted_cell/process.log"
check "and only its part" [ "$(grep -c -- '--worker: cell' "$work/hang/cells/$whitted_cell/process.log")" -eq 1 ]
check "the ok cells leave no process log" \
  [ ! -e "$work/hang/cells/$path_cell/process.log" -a ! -e "$work/hang/cells/$after_cell/process.log" ]
check "the cell processes' own logs are removed" [ -z "$(find "$work/hang" -name .worker.log)" ]
check "no cell process is left" [ -z "$(cell_processes "$work/hang")" ]

# A resume reruns the failed cell only; with a working binary it completes.
run matrix --out "$work/hang" --store "$store" --resume
check "resume with a working binary exits 0" [ "$status" -eq 0 ]
check "resume computes only the failed cell" [ "$(grep -c '^\[' "$work/stderr")" -eq 1 ]
check "the resumed cell is ok" [ "$(cell_field "$work/hang" "$whitted_cell" 'cell["status"]')" = ok ]

# 2. A sample budget has no deadline from the factor before a cell of its variant finished;
#    --watchdog-seconds bounds it.
"$hanging" matrix --config "$work/sampled.json" --out "$work/capped" --store "$store" \
  --watchdog-seconds 1 >"$work/stdout" 2>"$work/stderr"
status=$?
check "a capped hung cell makes the run exit 1" [ "$status" -eq 1 ]
reason=$(cell_field "$work/capped" cornell-box__whitted__2spp__seed1 'cell["reason"]')
check "the cap is the reason ($reason)" \
  python3 -c "import re, sys; assert re.fullmatch(r'watchdog: killed after 1\.\d s \(the --watchdog-seconds 1 cap\)', sys.argv[1])" "$reason"
check "the capped run's other cells are ok" \
  [ "$(cell_field "$work/capped" cornell-box__path__2spp__seed1 'cell["status"]') $(cell_field "$work/capped" cornell-box__path-after__2spp__seed1 'cell["status"]')" = "ok ok" ]

# 3. A cell process that crashes (here: killed with SIGSEGV from outside, as a segfault or
#    the kernel's OOM killer would end it) is recorded with its signal, and the run goes on.
"$hanging" matrix --config "$work/timed.json" --out "$work/crash" --store "$store" \
  --watchdog 0 --watchdog-seconds 60 >/dev/null 2>"$work/stderr" &
supervisor=$!
child=$(child_of "$supervisor")
wait_for_cell "$work/crash" 1
[ -n "$child" ] && kill -SEGV "$child"
wait "$supervisor"
status=$?
check "a crashed cell makes the run exit 1" [ "$status" -eq 1 ]
reason=$(cell_field "$work/crash" "$whitted_cell" 'cell["reason"]')
check "the crash names the signal ($reason)" \
  python3 -c "import sys; assert sys.argv[1].startswith(\"crashed: the cell's process was killed by SIGSEGV (Segmentation fault) after \")" "$reason"
check "the crashed run's other cells are ok" \
  [ "$(cell_field "$work/crash" "$path_cell" 'cell["status"]') $(cell_field "$work/crash" "$after_cell" 'cell["status"]')" = "ok ok" ]

# 4. A supervisor killed with SIGKILL cannot stop its child, which must still go
#    (PR_SET_PDEATHSIG), or it would render on into a folder that a resume is writing.
"$hanging" matrix --config "$work/timed.json" --out "$work/orphan" --store "$store" \
  --watchdog 0 --watchdog-seconds 60 >/dev/null 2>&1 &
supervisor=$!
child=$(child_of "$supervisor")
check "the cells run in a child process" [ -n "$child" ]
wait_for_cell "$work/orphan" 1
kill -9 "$supervisor"
wait "$supervisor" 2>/dev/null
for _ in $(seq 1 100); do
  [ -z "$(cell_processes "$work/orphan")" ] && break
  sleep 0.05
done
check "no cell process outlives a killed supervisor" [ -z "$(cell_processes "$work/orphan")" ]

# 5. Without a hang, the watchdog (on by default) changes nothing: every cell ok, the same
#    images as in-process cells (sample budgets are deterministic), and no process logs.
matrix_config "$work/both.json" '{"samples": 4}, {"seconds": 0.1}'
run matrix --config "$work/both.json" --out "$work/watched" --store "$store"
check "the default watchdog run exits 0" [ "$status" -eq 0 ]
run matrix --config "$work/both.json" --out "$work/unwatched" --store "$store" --watchdog 0
check "the run without a watchdog exits 0" [ "$status" -eq 0 ]
check "the watchdog changes no result" python3 - "$work/watched/results.json" "$work/unwatched/results.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["summary"] == b["summary"] == {"ok": 6, "failed": 0, "not_applicable": 0}, a["summary"]
for x, y in zip(a["cells"], b["cells"]):
    assert x["id"] == y["id"] and x["status"] == y["status"] == "ok"
    assert sorted(x) == sorted(y), set(x) ^ set(y)
    if "spp" in x["budget_label"]:
        assert x["final_metrics"] == y["final_metrics"], x["id"]
PY
check "an ok run leaves no process logs" [ -z "$(find "$work/watched" -name process.log)" ]

echo "matrix_watchdog: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
