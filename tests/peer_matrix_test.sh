#!/usr/bin/env bash
# A matrix that mixes gibench's path tracer with the peer renderer mitsuba:path (docs/peers.md)
# runs and reports: Mitsuba's cells are ok under a sample and a time budget on cornell-box,
# not applicable on caustic-point (caustics from a point light, which Mitsuba's path tracer
# samples no better than ours), valid against docs/schemas/, and in the report; an unknown
# peer is refused before anything runs; a Mitsuba that cannot be started fails its cells with
# a reason that says how to install it, and the other cells stay; Ctrl-C stops a Mitsuba
# render and leaves no Mitsuba process. Needs Mitsuba 3 in .venv-mitsuba
# (`scripts/setup.sh --mitsuba`).
# Usage: peer_matrix_test.sh GIBENCH SOURCE_DIR
set -euo pipefail
gibench=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scenes=$source_dir/scenes
fail() { echo "FAIL: $*" >&2; exit 1; }

matrix() {  # matrix NAME ALGORITHMS
  cat >"$work/$1.json" <<JSON
{"format": 1, "name": "$1",
 "scenes": ["$scenes/cornell-box.json", "$scenes/caustic-point.json"], "resolution": [32, 32],
 "algorithms": $2,
 "budgets": [{"samples": 8}, {"seconds": 0.5}], "seeds": [1],
 "reference": {"pinned": "$scenes/references"}}
JSON
}

matrix peers '[{"name": "path"}, {"name": "mitsuba:path", "settings": {"variant": "llvm_ad_rgb"}}]'
"$gibench" matrix --config "$work/peers.json" --out "$work/peers" >"$work/peers.log" 2>&1 ||
  { cat "$work/peers.log"; fail "the matrix with mitsuba:path failed"; }
python3 - "$work/peers/results.json" <<'PY' || fail "results.json"
import json, sys
results = json.load(open(sys.argv[1]))
cells = {(c["scene"].rsplit("/", 1)[-1], c["label"], c["budget_label"]): c for c in results["cells"]}
for budget in ("8spp", "0.5s"):
    c = cells[("cornell-box.json", "mitsuba-path", budget)]
    assert c["status"] == "ok", c.get("reason")
    assert c["algorithm"] == "mitsuba:path" and c["peer"]["renderer"] == "mitsuba", c
    assert c["peer"]["version"] == "3.9.1", c["peer"]
    assert c["final_metrics"]["rel_mse"] < 1.0, c["final_metrics"]
    t = cells[("caustic-point.json", "mitsuba-path", budget)]
    assert t["status"] == "not_applicable" and "delta_light_caustics" in t["missing_features"], t
c = cells[("cornell-box.json", "mitsuba-path", "8spp")]
assert c["passes"] == 8 and len(c["checkpoints"]) == 1, c
c = cells[("cornell-box.json", "mitsuba-path", "0.5s")]
assert len(c["checkpoints"]) >= 2 and "time_budget_conversion" in c["peer"], c
assert c["budget_outcome"]["status"] in ("within_tolerance", "interpolated"), c["budget_outcome"]
PY
python3 "$source_dir/tests/json_schemas_test.py" "$source_dir/docs/schemas" "$work/peers/results.json"
"$gibench" report "$work/peers" -o "$work/report.html" >/dev/null 2>&1 ||
  fail "the report of a matrix with a peer failed"
grep -q "mitsuba-path" "$work/report.html" || fail "the report does not show mitsuba-path"
grep -q "<table class=\"peers\">" "$work/report.html" || fail "the report has no peer table"

# An unknown peer: refused with its name and the peers there are, nothing written.
matrix unknown '[{"name": "path"}, {"name": "mitsuba:bdpt"}]'
if "$gibench" matrix --config "$work/unknown.json" --out "$work/unknown" >"$work/unknown.log" 2>&1; then
  fail "an unknown peer was accepted"
fi
grep -q "mitsuba:bdpt" "$work/unknown.log" && grep -q "mitsuba:path" "$work/unknown.log" ||
  { cat "$work/unknown.log"; fail "the message does not name the peer and the known ones"; }
[ ! -e "$work/unknown/results.json" ] || fail "an unknown peer left results behind"

# No Mitsuba: its cells fail, saying how to install it; path's cells are ok.
matrix missing '[{"name": "path"}, {"name": "mitsuba:path"}]'
GIBENCH_MITSUBA_PYTHON=$work/no-such-python "$gibench" matrix --config "$work/missing.json" \
  --out "$work/missing" >"$work/missing.log" 2>&1 || true
python3 - "$work/missing/results.json" <<'PY' || fail "a missing Mitsuba"
import json, sys
cells = json.load(open(sys.argv[1]))["cells"]
peer = [c for c in cells if c["label"] == "mitsuba-path" and "cornell" in c["scene"]]
assert peer and all(c["status"] == "failed" and "setup.sh --mitsuba" in c["reason"] for c in peer), peer
assert all(c["status"] == "ok" for c in cells if c["label"] == "path" and "cornell" in c["scene"])
PY
# Ctrl-C during a Mitsuba render: the matrix stops within seconds with exit 130, the finished
# cell stays, the unfinished one is discarded, and no Mitsuba process is left behind (in the
# cell process's mode, the default, and in-process).
cat >"$work/interrupt.json" <<JSON
{"format": 1, "name": "interrupt", "scenes": ["$scenes/cornell-box.json"], "resolution": [32, 32],
 "algorithms": [{"name": "mitsuba:path", "settings": {"variant": "scalar_rgb"}}],
 "budgets": [{"samples": 2}, {"seconds": 60}], "seeds": [1],
 "reference": {"pinned": "$scenes/references"}}
JSON
# Job control: a background job keeps SIGINT (without it, bash starts background jobs with
# SIGINT ignored, and gibench keeps ignoring it).
set -m
for mode in supervised in-process; do
  out=$work/interrupt-$mode
  extra=()
  [ "$mode" = in-process ] && extra=(--watchdog 0)
  "$gibench" matrix --config "$work/interrupt.json" --out "$out" "${extra[@]}" \
    >"$work/interrupt.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do
    pgrep -f "mitsuba_render.py.*$out/cells/cornell-box__mitsuba-path__60s" >/dev/null && break
    sleep 0.1
  done
  pgrep -f "mitsuba_render.py.*$out/cells/cornell-box__mitsuba-path__60s" >/dev/null ||
    { cat "$work/interrupt.log"; fail "$mode: the 60 s Mitsuba cell never started"; }
  sleep 1
  start=$SECONDS
  kill -INT "$pid"
  status=0
  wait "$pid" || status=$?
  [ "$status" -eq 130 ] || { cat "$work/interrupt.log"; fail "$mode: exit $status after Ctrl-C, not 130"; }
  [ $((SECONDS - start)) -le 8 ] || fail "$mode: took $((SECONDS - start)) s to stop"
  sleep 0.5
  ! pgrep -f "mitsuba_render.py.*$out" >/dev/null || fail "$mode: a Mitsuba process outlived the matrix"
  [ -s "$out/cells/cornell-box__mitsuba-path__2spp__seed1/cell.json" ] ||
    fail "$mode: the finished Mitsuba cell was lost"
  [ ! -e "$out/cells/cornell-box__mitsuba-path__60s__seed1" ] ||
    fail "$mode: the interrupted cell's folder is left"
done

echo "peer matrix: ok"
