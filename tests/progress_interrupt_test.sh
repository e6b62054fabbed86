#!/usr/bin/env bash
# Progress lines and Ctrl-C, end to end (README.md, "Progress and Ctrl-C"):
#   - off a terminal, render and reference write plain progress lines (a percentage, the rate,
#     the ETA) to stderr and none to stdout; --no-progress silences them;
#   - SIGINT to a running `gibench render --time 30` ends it with exit code 130 within a few
#     seconds, says what it discarded, and leaves no output or temporary file;
#   - check and stress count their cases on stderr, and --no-progress silences them; SIGINT
#     to a check during its second case: exit 130, the summary, no check.json;
#   - SIGINT to a running `gibench matrix`, with the cells in a cell process (the default) and
#     in process (--watchdog 0): exit 130, the summary, the completed cell kept (cell.json,
#     its images, results.json listing it), the unfinished cell's folder gone, no temporary
#     file and no cell process left.
# Usage: progress_interrupt_test.sh PATH/TO/gibench SOURCE_DIR
set -uo pipefail
gibench=$1
scenes=$(cd "$2" && pwd)/scenes
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=cli_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"
# Job control: a background job keeps SIGINT (without it, bash starts background jobs with
# SIGINT ignored, and gibench keeps ignoring it).
set -m

no_progress_lines() { ! grep -qE -- '% \(|ETA|: done, ' "$1"; }

# Progress off a terminal: plain lines on stderr, nothing of it on stdout.
run render --scene "$scenes/cornell-box.json" --algorithm path --spp 200 --resolution 16x16 \
  --out "$work/r/box.exr"
check "render exits 0" [ "$status" -eq 0 ]
check "render: first progress line on stderr" grep -qE '^path cornell-box: 0% \([0-9]+ pass(es)?, .* passes/s, ETA ' "$work/stderr"
check "render: a tenth's line on stderr" grep -qE '^path cornell-box: 50% \(' "$work/stderr"
check "render: the last line on stderr" stderr_has "path cornell-box: done, 200 passes in "
check "render: prepare on stderr" stderr_has "path cornell-box: prepare took "
check "render: no progress on stdout" no_progress_lines "$work/stdout"
check "render: its summary still on stdout" stdout_has "200 samples per pixel"
check "render: a dozen lines, not hundreds" [ "$(wc -l <"$work/stderr")" -le 14 ]
check "render: no terminal control in a log" bash -c "! grep -q $'\r' '$work/stderr'"
run render --scene "$scenes/cornell-box.json" --algorithm path --spp 200 --resolution 16x16 \
  --out "$work/r/quiet.exr" --no-progress
check "render --no-progress exits 0" [ "$status" -eq 0 ]
check "render --no-progress: no progress lines" no_progress_lines "$work/stderr"
check "render --no-progress: no prepare line" bash -c "! grep -q prepare '$work/stderr'"
# The EXRs, less their capDate (the time of writing): progress changes no pixel.
check "render --no-progress: the same image" python3 - "$work/r/box.exr" "$work/r/quiet.exr" <<'PY'
import sys
def without_date(path):
    data = open(path, "rb").read()
    at, kept = 8, [data[:8]]
    while data[at] != 0:  # header attributes: name, type, size, value
        name_end = data.index(b"\0", at)
        type_end = data.index(b"\0", name_end + 1)
        end = type_end + 5 + int.from_bytes(data[type_end + 1:type_end + 5], "little")
        if data[at:name_end] != b"capDate":
            kept.append(data[at:end])
        at = end
    return b"".join(kept) + data[at:]
assert without_date(sys.argv[1]) == without_date(sys.argv[2])
PY

run reference --scene "$scenes/cornell-box.json" --resolution 16x16 --spp 64 --store "$work/store"
check "reference exits 0" [ "$status" -eq 0 ]
check "reference: progress on stderr" grep -qE '^reference cornell-box \(path\): 0% \(' "$work/stderr"
check "reference: the last line on stderr" stderr_has "reference cornell-box (path): done, 64 passes"
check "reference: no progress on stdout" no_progress_lines "$work/stdout"
check "reference: its result on stdout" stdout_has "reference built"
run reference --scene "$scenes/cornell-box.json" --resolution 16x16 --spp 64 \
  --store "$work/store" --force --no-progress
check "reference --no-progress exits 0" [ "$status" -eq 0 ]
check "reference --no-progress: no progress lines" no_progress_lines "$work/stderr"

# start_bg ARGS...: gibench in the background, its output in $work/bg.out and bg.err.
start_bg() {
  "$gibench" "$@" >"$work/bg.out" 2>"$work/bg.err" &
  pid=$!
}
# wait_for PATTERN SECONDS: until bg.err holds PATTERN (a fixed string).
wait_for() {
  local tries=$(($2 * 10))
  while ! grep -qF -- "$1" "$work/bg.err"; do
    tries=$((tries - 1))
    [ "$tries" -gt 0 ] || return 1
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.1
  done
}
# interrupt SECONDS: SIGINT, then wait up to SECONDS for the end; sets status and elapsed
# (SIGKILL and status 999 if it did not end).
interrupt() {
  local start=$SECONDS tries=$(($1 * 10))
  kill -INT "$pid"
  while kill -0 "$pid" 2>/dev/null && [ "$tries" -gt 0 ]; do
    sleep 0.1
    tries=$((tries - 1))
  done
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid"
    wait "$pid"
    status=999
  else
    wait "$pid"
    status=$?
  fi
  elapsed=$((SECONDS - start))
}
bg_has() { grep -qF -- "$1" "$work/bg.err"; }
no_process_with() { ! pgrep -f -- "$1" >/dev/null; }
no_temporary_files() { [ -z "$(find "$1" -name '*.partial-*' -o -name '.*.partial*')" ]; }

# Ctrl-C during a 30-second render.
mkdir -p "$work/i"
start_bg render --scene "$scenes/cornell-box.json" --algorithm path --time 30 \
  --resolution 16x16 --out "$work/i/box.exr"
check "interrupted render: was rendering" wait_for "path cornell-box: 0% (" 60
sleep 0.5
interrupt 10
check "interrupted render: exit 130" [ "$status" -eq 130 ]
check "interrupted render: within a few seconds" [ "$elapsed" -le 5 ]
check "interrupted render: says what it discarded" bg_has "interrupted: discarded the unfinished path render"
check "interrupted render: says nothing was kept" bg_has "kept: nothing"
check "interrupted render: no file, temporary or not" no_files "$work/i"

# Ctrl-C during a matrix: the first cell (2 samples) completes, the second (30 s) is
# interrupted. matrix_interrupt NAME ARGS...
cat >"$work/matrix.json" <<JSON
{"format": 1, "name": "interrupt-test", "scenes": ["$scenes/cornell-box.json"],
 "resolution": [16, 16], "algorithms": [{"name": "path"}],
 "budgets": [{"samples": 2}, {"seconds": 30}], "seeds": [1], "reference": {"samples": 16}}
JSON
done_cell=cornell-box__path__2spp__seed1
long_cell=cornell-box__path__30s__seed1
matrix_interrupt() {
  local name=$1 out=$work/$1
  shift
  start_bg matrix --config "$work/matrix.json" --out "$out" --store "$work/store" "$@"
  check "$name: reached the second cell" wait_for "[2/2] $long_cell" 120
  sleep 1.5
  interrupt 15
  check "$name: exit 130" [ "$status" -eq 130 ]
  check "$name: within a few seconds" [ "$elapsed" -le 8 ]
  check "$name: says what it kept" bg_has "interrupted: kept 1 completed cell computed now"
  check "$name: names the discarded cell" bg_has "discarded the unfinished cell $long_cell"
  check "$name: the completed cell is kept" [ -s "$out/cells/$done_cell/cell.json" ]
  check "$name: with its image" [ -s "$out/cells/$done_cell/image.exr" ]
  check "$name: results.json lists it" python3 - "$out/results.json" "$done_cell" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert [c["id"] for c in r["cells"]] == [sys.argv[2]] and not r["complete"], r["cells_finished"]
PY
  check "$name: the unfinished cell's folder is gone" [ ! -e "$out/cells/$long_cell" ]
  check "$name: no temporary file" no_temporary_files "$out"
  check "$name: no cell process left" no_process_with "--out $out"
  check "$name: no worker log left" [ -z "$(find "$out" -name '.worker.log')" ]
}
matrix_interrupt matrix-supervised
check "matrix: the reference line says built, and how long" grep -qE "^reference for $scenes/cornell-box.json: built in [0-9]+s " "$work/bg.err"
matrix_interrupt matrix-in-process --watchdog 0
check "matrix: the reference line says reused" grep -qF "reference for $scenes/cornell-box.json: reused from the store" "$work/bg.err"

# check and stress count cases on stderr; --no-progress silences them. A check interrupted
# in its second case says so and writes no check.json.
cat >"$work/suite.json" <<JSON
{"format": 1, "name": "tiny", "baselines": "baselines/tiny.json",
 "reference": {"samples": 64, "seed": 0},
 "cases": [
   {"name": "quick", "scene": "$scenes/cornell-box.json", "resolution": [8, 8],
    "algorithm": "whitted", "seeds": [1, 2, 3], "samples": 2, "gates": {"bias": {}}},
   {"name": "slow", "scene": "$scenes/cornell-box.json", "resolution": [16, 16],
    "algorithm": "path", "seeds": [1, 2, 3], "samples": 1000000, "gates": {"bias": {}}}]}
JSON
run check --suite "$work/suite.json" --case quick --out "$work/c1" --store "$work/store"
check "check: progress on stderr" stderr_has "check tiny: done, 1 case in "
check "check: no progress on stdout" no_progress_lines "$work/stdout"
run check --suite "$work/suite.json" --case quick --out "$work/c2" --store "$work/store" --no-progress
check "check --no-progress: no progress lines" no_progress_lines "$work/stderr"
start_bg check --suite "$work/suite.json" --out "$work/c3" --store "$work/store"
check "interrupted check: reached the second case" wait_for "check tiny: 50% (1 case" 120
sleep 1.5
interrupt 15
check "interrupted check: exit 130" [ "$status" -eq 130 ]
check "interrupted check: within a few seconds" [ "$elapsed" -le 8 ]
check "interrupted check: says what it discarded" bg_has "1 case of 2 finished; discarded the unfinished case slow"
check "interrupted check: no check.json" [ ! -e "$work/c3/check.json" ]
run stress --case one-photon --out "$work/s1"
check "stress: progress on stderr" stderr_has "stress: done, 2 cases in "
check "stress: no progress on stdout" no_progress_lines "$work/stdout"
run stress --case one-photon --out "$work/s2" --no-progress
check "stress --no-progress: no progress lines" no_progress_lines "$work/stderr"

echo "progress_interrupt: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
