#!/usr/bin/env bash
# `gibench slurm` without a cluster: bad input (exit 2, nothing written), the manifest run
# as a render farm would (every line a command, run two at a time into one folder, then
# merged) against a local run, `--submit` and submit.sh with a stand-in sbatch that records
# its arguments, `matrix --cell` refusals, and concurrent builds of one reference.
# Usage: slurm_scripts_test.sh PATH/TO/gibench SOURCE_DIR
set -uo pipefail
gibench=$(realpath "$1")
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=cli_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"

scenes=$source_dir/scenes
cat >"$work/matrix.json" <<JSON
{"format": 1, "name": "farm", "scenes": ["$scenes/furnace.json", "$scenes/cornell-box.json"],
 "resolution": [12, 12], "algorithms": [{"name": "path"}, {"name": "whitted"}],
 "budgets": [{"samples": 2}], "seeds": [1, 2], "reference": {"samples": 16}}
JSON
cells=8

# Bad input: exit 2, a message naming the problem, and no output folder.
expect_input_error() {  # NAME MESSAGE ARGS...
  local name=$1 message=$2
  shift 2
  run "$@"
  check "$name: exit 2" [ "$status" -eq 2 ]
  check "$name: says '$message'" stderr_has "$message"
  check "$name: writes nothing" [ ! -e "$work/bad" ]
}
expect_input_error "missing config" "nope.json" \
  slurm --config "$work/nope.json" --out "$work/bad"
expect_input_error "max-parallel 0" "--max-parallel" \
  slurm --config "$work/matrix.json" --out "$work/bad" --max-parallel 0
touch "$work/a-file"
expect_input_error "out not writable" "cannot create the folder" \
  slurm --config "$work/matrix.json" --out "$work/a-file/out"
expect_input_error "partition with a quote" "#SBATCH" \
  slurm --config "$work/matrix.json" --out "$work/bad" --partition 'a"b'
expect_input_error "watchdog below 2" "--watchdog: 1: expected a factor of at least 2" \
  slurm --config "$work/matrix.json" --out "$work/bad" --watchdog 1
expect_input_error "watchdog-seconds 0" "--watchdog-seconds: 0: expected a number of seconds" \
  slurm --config "$work/matrix.json" --out "$work/bad" --watchdog-seconds 0
run slurm --config "$work/matrix.json" --out "$work/bad
line"
check "line break in --out: exit 2" [ "$status" -eq 2 ]
check "line break in --out: says so" stderr_has "cannot hold a line break"
check "line break in --out: writes nothing" [ ! -e "$work/bad" ]
PATH=/nonexistent run slurm --config "$work/matrix.json" --out "$work/bad" --submit
check "sbatch missing: exit 2" [ "$status" -eq 2 ]
check "sbatch missing: says so" stderr_has "sbatch is not on PATH"
check "sbatch missing: writes nothing" [ ! -e "$work/bad" ]

# Writing the scripts only.
run slurm --config "$work/matrix.json" --out "$work/farm" --store "$work/store" --max-parallel 2
check "slurm exits 0" [ "$status" -eq 0 ]
check "slurm plans every cell and both references" \
  stdout_has "$cells cells, $cells to run (0 committed), 2 references to build"
check "manifest has one line per cell" [ "$(wc -l <"$work/farm/slurm/manifest.txt")" -eq "$cells" ]
check "line i runs cell i" grep -q -- "--cell 5\$" <(sed -n 6p "$work/farm/slurm/manifest.txt")
run slurm --config "$work/matrix.json" --out "$work/watched" --store "$work/store" \
  --watchdog 4 --watchdog-seconds 600
check "the watchdog options reach every task" \
  [ "$(grep -c -- "--threads 1 --watchdog '4' --watchdog-seconds '600' --cell " "$work/watched/slurm/manifest.txt")" -eq "$cells" ]
rm -rf "$work/watched"
check "cell array is throttled" grep -qx -- "#SBATCH --array=0-7%2" "$work/farm/slurm/cells.sbatch"
check "reference array" grep -qx -- "#SBATCH --array=0-1%2" "$work/farm/slurm/references.sbatch"
check "scripts are valid bash" bash -n "$work/farm/slurm/cells.sbatch"
check "submit.sh is valid bash" bash -n "$work/farm/slurm/submit.sh"
check "config written once, before any task" [ -s "$work/farm/matrix-config.json" ]
check "no results.json before the merge" [ ! -e "$work/farm/results.json" ]
cp "$work/matrix.json" "$work/other.json"
sed -i 's/"seeds": \[1, 2\]/"seeds": [3]/' "$work/other.json"
run slurm --config "$work/other.json" --out "$work/farm"
check "another configuration in the same folder: exit 2" [ "$status" -eq 2 ]
check "another configuration: says so" stderr_has "different configuration"

# Two scene files with the same content share one store key: one reference task for both.
cp "$scenes/furnace.json" "$work/furnace-copy.json"
sed "s|\"$scenes/cornell-box.json\"|\"$work/furnace-copy.json\"|" "$work/matrix.json" >"$work/twins.json"
run slurm --config "$work/twins.json" --out "$work/twins" --store "$work/store"
check "identical references are planned once" stdout_has "$cells cells, $cells to run (0 committed), 1 references to build"
check "identical references: both scenes load" [ ! -s "$work/stderr" ]

# A matrix name is free text: a line break in it stays inside the scripts' comments.
sed 's/"name": "farm"/"name": "farm\\ntouch injected"/' "$work/matrix.json" >"$work/named.json"
run slurm --config "$work/named.json" --out "$work/named" --store "$work/store"
check "odd matrix name: exit 0" [ "$status" -eq 0 ]
check "odd matrix name: no command from it" bash -c "! grep -h '^touch' '$work/named/slurm/'*.sbatch"

# The manifest as a render farm's command list: references first, then every cell line, two
# at a time into the one shared folder, then the merge.
check "reference lines run" bash -c "xargs -P 2 -d '\n' -I{} bash -c {} <'$work/farm/slurm/references.txt' >/dev/null 2>&1"
check "cell lines run concurrently" bash -c "xargs -P 2 -d '\n' -I{} bash -c {} <'$work/farm/slurm/manifest.txt' >/dev/null 2>&1"
check "per-cell tasks leave results.json to the merge" [ ! -e "$work/farm/results.json" ]
run merge "$work/farm" --out "$work/farm"
check "merge in place exits 0" [ "$status" -eq 0 ]
check "merge counts the cells" stdout_has "merged 1 shard folder: $cells of $cells cells"
# A cell no shard holds: the merge says how many are missing and exits 1, unless told that a
# partial result is wanted.
cp -r "$work/farm" "$work/partial"
rm -rf "$work/partial/cells/$(ls "$work/partial/cells" | head -1)"
run merge "$work/partial" --out "$work/partial-merged"
check "merge with a missing cell: exit 1" [ "$status" -eq 1 ]
check "merge with a missing cell: says how many" stderr_has "1 cell is missing"
check "merge with a missing cell: results written, incomplete" python3 -c "
import json, sys; r = json.load(open('$work/partial-merged/results.json')); sys.exit(r['complete'])"
run merge "$work/partial" --out "$work/partial-merged" --allow-incomplete
check "merge --allow-incomplete: exit 0" [ "$status" -eq 0 ]
run matrix --config "$work/matrix.json" --out "$work/local" --store "$work/local-store"
check "local run exits 0" [ "$status" -eq 0 ]
check "farm results equal the local run" python3 - "$work/local/results.json" "$work/farm/results.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["complete"] and [c["id"] for c in a["cells"]] == [c["id"] for c in b["cells"]]
for x, y in zip(a["cells"], b["cells"]):
    assert x["status"] == y["status"] and x.get("final_metrics") == y.get("final_metrics"), x["id"]
    assert y["host"] and y["cpu"], y["id"]
for scene in b["derived"].values():
    assert scene["machines"]["mixed_cpus"] is False
PY
run slurm --config "$work/matrix.json" --out "$work/farm" --store "$work/store"
check "a finished run plans nothing" stdout_has "$cells cells, 0 to run ($cells committed), 0 references to build"
check "nothing to run: only the merge job" [ ! -e "$work/farm/slurm/cells.sbatch" ]

# `matrix --cell` refusals.
run matrix --config "$work/matrix.json" --out "$work/unprepared" --cell 0
check "--cell without a prepared folder: exit 2" [ "$status" -eq 2 ]
check "--cell without a prepared folder: says so" stderr_has "holds no matrix-config.json"
run matrix --config "$work/farm/matrix-config.json" --out "$work/farm" --cell $cells
check "--cell out of range: exit 2" [ "$status" -eq 2 ]
check "--cell out of range: names the range" stderr_has "cells 0 to $((cells - 1))"
run matrix --config "$work/matrix.json" --out "$work/farm" --cell 1 --shard 0/2
check "--cell with --shard: exit 2" [ "$status" -eq 2 ]

# --submit and submit.sh with a stand-in sbatch: job ids chain into the dependencies.
mkdir -p "$work/bin"
cat >"$work/bin/sbatch" <<'SH'
#!/usr/bin/env bash
n=$(($(cat "$SBATCH_LOG" 2>/dev/null | wc -l) + 100))
echo "$*" >>"$SBATCH_LOG"
echo "$n;testcluster"
SH
chmod +x "$work/bin/sbatch"
export SBATCH_LOG=$work/sbatch.log
rm -rf "$work/farm/cells/furnace__path__2spp__seed2"
PATH=$work/bin:$PATH run slurm --config "$work/matrix.json" --out "$work/farm" \
  --store "$work/store" --submit
check "--submit exits 0" [ "$status" -eq 0 ]
check "--submit plans the one missing cell" stdout_has "$cells cells, 1 to run"
check "--submit names the jobs" stdout_has "submitted: cells job 100, merge job 101"
check "cells array is the missing cell" grep -qx -- "#SBATCH --array=1" "$work/farm/slurm/cells.sbatch"
check "merge waits for the cells" grep -q -- "--parsable --dependency=afterany:100 .*merge.sbatch" "$SBATCH_LOG"
check "jobs.json" python3 -c "import json; j=json.load(open('$work/farm/slurm/jobs.json')); assert j == {'cells': '100', 'merge': '101'}, j"
rm -rf "$work/store" "$SBATCH_LOG"
run slurm --config "$work/matrix.json" --out "$work/farm" --store "$work/store"
check "a lost store plans its references again" stdout_has "1 to run (7 committed), 1 references to build"
PATH=$work/bin:$PATH bash "$work/farm/slurm/submit.sh" >"$work/stdout" 2>&1
check "submit.sh exits 0" [ $? -eq 0 ]
check "submit.sh: cells wait for the references" \
  grep -q -- "--parsable --dependency=afterok:100 --kill-on-invalid-dep=yes .*cells.sbatch" "$SBATCH_LOG"
check "submit.sh: merge waits for the cells" grep -q -- "--dependency=afterany:101 .*merge.sbatch" "$SBATCH_LOG"
check "submit.sh prints the ids" stdout_has "submitted: references job 100, cells job 101, merge job 102"

# Three processes building one reference at once: one builds it, the others wait for it and
# reuse it (a lock file per store key), and the store holds one intact reference.
for i in 1 2 3; do
  "$gibench" reference --scene "$scenes/cornell-box.json" --spp 64 --resolution 24x24 \
    --store "$work/race" >"$work/race-$i.log" 2>&1 &
done
wait
check "one concurrent builder builds" [ "$(cat "$work"/race-*.log | grep -c "reference built")" -eq 1 ]
check "the others reuse" [ "$(cat "$work"/race-*.log | grep -c "reference reused")" -eq 2 ]
check "one intact reference" [ "$(find "$work/race/references" -name provenance.json | wc -l)" -eq 1 ]
check "no temporary files" [ -z "$(find "$work/race" -name '.*partial*')" ]

echo "slurm scripts: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
