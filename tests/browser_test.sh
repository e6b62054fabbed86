#!/usr/bin/env bash
# The HTML report end to end: `gibench matrix` writes it, `gibench report` rewrites it
# elsewhere and refuses bad input with exit 2, every results string is escaped and nothing
# points outside the page; then Debian's headless Chromium opens it from file:// with
# #selftest, which drives the viewer with real DOM events and checks every canvas, and a
# deliberately broken copy must fail that self-test. A screenshot is kept as an artefact.
# Usage: browser_test.sh PATH/TO/gibench SOURCE_DIR ARTEFACT_DIR
# Exit 0 pass, 1 fail, 77 (ctest SKIP_RETURN_CODE) when chromium is not installed.
set -uo pipefail
gibench=$1
source_dir=$(cd "$2" && pwd)
artefacts=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=cli_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"
contains() { grep -qF -- "$2" <<<"$1"; }  # contains TEXT NEEDLE
lacks() { ! grep -qF -- "$2" <<<"$1"; }

# A tiny matrix whose matrix name and scene name are script injections; cornell-spheres has
# mirror and glass, so radiosity's cells there are not applicable, with reasons.
injection='<script>alert(1)</script>'
escaped='&lt;script&gt;alert(1)&lt;/script&gt;'
sed "s|\"name\": \"furnace\"|\"name\": \"$injection\"|" "$source_dir/scenes/furnace.json" \
  >"$work/furnace-renamed.json"
cat >"$work/matrix.json" <<EOF
{
  "format": 1,
  "name": "$injection",
  "scenes": ["furnace-renamed.json", "$source_dir/scenes/cornell-spheres.json"],
  "resolution": [16, 16],
  "algorithms": [{"name": "path"}, {"name": "whitted"}, {"name": "radiosity", "settings": {"patches": 16}}],
  "budgets": [{"samples": 2}, {"samples": 8}, {"seconds": 0.02}],
  "seeds": [1, 2],
  "reference": {"samples": 32, "seed": 0}
}
EOF
run matrix --config "$work/matrix.json" --out "$work/m" --store "$work/store" --threads 2
check "matrix exits 0" [ "$status" -eq 0 ]
report=$work/m/report.html
check "matrix writes report.html" [ -s "$report" ]
check "matrix reports the report" grep -qF "report.html" "$work/stdout"
check "reference EXR beside the report" [ -s "$work/m/report-files/scene0-furnace-renamed/reference.exr" ]

# A stress.json beside the results (docs/stress.md), as `gibench stress --out` writes it: the
# report's robustness section and its banner. Long criteria and an unbreakable detail (a long
# path) are what made the table scroll sideways with 200 px rows; 2 known limits and 3
# failures that are not known limits, over 5 cases × 3 algorithms.
python3 - "$work/m/stress.json" <<'PY'
import json, sys
criterion = ("scene and camera scaled by 10^k for k = -4...7 (point-light intensities x s^2, so "
             "the image is unchanged): per-pixel Z-test against scale 1, Sidak-corrected over "
             "pixels and channels; passes when at least 99.75% of the tests pass")
cases = []
statuses = {("translate-1e8", "path"): "fail", ("translate-1e8", "whitted"): "fail",
            ("emitters-1e8-1e-8", "radiosity"): "fail",
            ("point-light-1e-4", "radiosity"): "known_limit", ("ior-1.0001-and-4", "whitted"): "known_limit"}
for case in ["scale-sweep", "translate-1e8", "emitters-1e8-1e-8", "point-light-1e-4", "ior-1.0001-and-4"]:
    for algorithm in ["path", "whitted", "radiosity"]:
        status = statuses.get((case, algorithm), "pass")
        detail = "worst: none" if status == "pass" else (
            "run failed: /very/long/path/to/a/checkout/of/gibench/scenes/stress/" + "x" * 40 +
            "/scale-base.json: shapes[2].vertices: expected at least one triangle with non-zero area"
            if status == "fail" else
            "one flat radiosity per patch cannot resolve a 1/r^3 peak 1e-4 wide: meshing bias by "
            "design; choose an algorithm that evaluates direct light per pixel")
        cases.append({"case": case, "family": "scale", "criterion": criterion + " (" + case + ")",
                      "algorithm": algorithm, "status": status,
                      "figure_name": "lowest fraction of pixel tests passing", "figure": 0.43,
                      "threshold": ">= 0.9975", "detail": detail, "seconds": 1.7})
summary = {s: sum(c["status"] == s for c in cases) for s in ["pass", "fail", "known_limit", "not_applicable"]}
json.dump({"schema": "gibench-stress/1",
           "provenance": {"code_version": "test", "host": "h", "cpu": "c", "hardware_threads": 2,
                          "started_at": "2026-12-13T11:00:00Z"},
           "mutate": False, "seed": 1, "total_seconds": 22.6, "summary": summary, "cases": cases},
          open(sys.argv[1], "w"))
PY
run report "$work/m"
check "report with stress.json exits 0" [ "$status" -eq 0 ]
check "the stress banner counts the failures" grep -qF '5 of 15 stress rows fail. 2 are known limits' "$report"
check "…and the ones that are not known limits" grep -qF '3 are not known limits: new findings' "$report"
check "…and links docs/stress.md" grep -qF 'docs/stress.md"><code>docs/stress.md</code></a>' "$report"
check "the criterion is stated once per case" [ "$(grep -o 'Sidak-corrected' "$report" | wc -l)" -eq 5 ]

run report "$work/m" -o "$work/elsewhere/r.html"
check "report -o exits 0" [ "$status" -eq 0 ]
check "report -o writes the file" [ -s "$work/elsewhere/r.html" ]
check "report -o copies the references" [ -s "$work/elsewhere/report-files/scene1-cornell-spheres/reference.exr" ]
run report "$work/m" --out "$work/elsewhere2/r.html"
check "report --out writes the file" [ -s "$work/elsewhere2/r.html" ]

# Bad input: exit 2 and a message naming the problem.
run report "$work/absent"
check "missing folder exits 2" [ "$status" -eq 2 ]
check "missing folder is named" stderr_has "$work/absent: is not a folder"
mkdir -p "$work/empty"
run report "$work/empty"
check "no results.json exits 2" [ "$status" -eq 2 ]
check "no results.json is named" stderr_has "results.json: is missing"
mkdir -p "$work/bad"
printf '{\n  "schema_version": 1,\n  "machine": [\n}\n' >"$work/bad/results.json"
run report "$work/bad"
check "malformed results.json exits 2" [ "$status" -eq 2 ]
check "malformed results.json names line:column" stderr_has "results.json: 4:1"
python3 - "$work/m/results.json" "$work/bad/results.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["cells"][1]["seed"] = "one"
json.dump(r, open(sys.argv[2], "w"))
PY
run report "$work/bad"
check "wrong type exits 2" [ "$status" -eq 2 ]
check "wrong type names the JSON path" stderr_has "results.json: cells[1].seed"
run report
check "report without DIR exits 2" [ "$status" -eq 2 ]
run report "$work/m" -o "$work/empty"
check "-o naming a folder exits 2" [ "$status" -eq 2 ]
check "-o naming a folder is named" stderr_has "$work/empty: is a folder"

# Escaped everywhere, offline by construction.
check "no raw injection in the page" bash -c "! grep -qF '$injection' '$report'"
check "injection shown escaped" grep -qF "$escaped" "$report"
check "no http:// or https:// in the page" bash -c "! grep -qE 'https?://' '$report'"
check "not-applicable reason shown" grep -qF "cannot model" "$report"
# Rankings (docs/report.md): each table states its rule, radiosity (a solver pass) is listed
# but not ranked at equal samples, and no mean rank averages budgets of different kinds.
check "equal-time rankings state their rule" grep -qF '<p class="rule">Equal time: the error at exactly the budget' "$report"
check "equal-sample rankings state their rule" grep -qF '<p class="rule">Equal samples: the final error' "$report"
check "radiosity is listed, not ranked, at equal samples" grep -qF "not ranked: one pass is solver pass" "$report"
check "no mean rank over all budgets" bash -c "! grep -qF 'all budgets' '$report'"

# GIBENCH_CHROMIUM names another Chromium binary (empty: none, to exercise the skip).
chromium_bin=${GIBENCH_CHROMIUM-$(command -v chromium || true)}
if [ -z "$chromium_bin" ] || [ ! -x "$chromium_bin" ]; then
  echo "browser test: $passed passed, $failed failed (without the browser part)"
  if [ "$failed" -gt 0 ]; then exit 1; fi
  echo "SKIP: chromium is not installed (scripts/setup.sh installs Debian's chromium)"
  exit 77
fi

# Headless Chromium: --no-sandbox because tests run as root; no background networking,
# component updates or sync, because a test machine reaches no outside host and Chromium
# would log every refused connection; --disable-dev-shm-usage because containers often have
# a tiny /dev/shm. --virtual-time-budget: the page unpacks its images asynchronously
# (DecompressionStream, reports/assets/hdr_image.js) before the self-test runs, and
# --dump-dom alone would dump the DOM at the load event, before the verdict exists; with a
# virtual-time budget Chromium waits until the page has no pending work (or the budget ends).
browser() {
  local profile
  profile=$(mktemp -d -p "$work")
  timeout 60 "$chromium_bin" --headless --no-sandbox --disable-gpu --disable-quic \
    --no-first-run --disable-background-networking --disable-component-update --disable-sync \
    --disable-dev-shm-usage --virtual-time-budget=30000 \
    --user-data-dir="$profile" "$@" 2>>"$work/chromium.log"
}
verdict() {  # verdict FILE [WIDTH,HEIGHT]: the self-test's line from the dumped DOM
  browser --window-size="${2:-1400,1000}" --dump-dom "file://$1#selftest" |
    grep -o '<pre id="selftest-result">SELFTEST [^<]*'
}
# The failed checks of a verdict, one a line.
failed_checks() {
  sed 's/^<pre id="selftest-result">SELFTEST [A-Z]* //' <<<"$1" | python3 -c '
import json, sys
text = sys.stdin.read().replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"")
try:
    for c in json.loads(text).get("checks", []):
        if not c["ok"]: print("  failed check:", c["name"], c["detail"])
except ValueError:
    print("  ", text[:2000])'
}

result=$(verdict "$report")
if echo "$result" | grep -q 'SELFTEST PASS'; then
  passed=$((passed + 1))
else
  failed=$((failed + 1))
  echo "FAIL: the page's self-test in Chromium"
  failed_checks "${result:-no verdict in the DOM (the script did not run to the end)}"
fi
result=$(verdict "$work/elsewhere/r.html")
check "self-test passes for the report written elsewhere" contains "$result" "SELFTEST PASS"
# A wide screen: the viewer grows with it and nothing scrolls sideways.
result=$(verdict "$report" 2560,1440)
check "self-test passes in a 2560 px window" contains "$result" "SELFTEST PASS"
contains "$result" "SELFTEST PASS" || failed_checks "$result"

# Each new control broken in a copy of the page: the self-test must fail, naming the
# control's check (docs/report.md, "Tests"). broken NAME FIND REPLACE CHECK: FIND must occur
# exactly once in the page.
broken() {
  local name=$1 find=$2 replace=$3 expect=$4 copy="$work/m/broken-$1.html"
  if ! python3 - "$report" "$copy" "$find" "$replace" <<'PY'; then
import sys
page = open(sys.argv[1], encoding="utf-8").read()
if page.count(sys.argv[3]) != 1:
    sys.exit(1)
open(sys.argv[2], "w", encoding="utf-8").write(page.replace(sys.argv[3], sys.argv[4]))
PY
    check "the $name code is where the negative check expects it" false
    return
  fi
  result=$(verdict "$copy")
  check "self-test fails with a broken $name" contains "$result" "SELFTEST FAIL"
  check "…naming the check \"$expect\"" contains "$result" "\"name\":\"$expect\",\"ok\":false"
}
broken split 'this.setSplit(this.splitInput.checked);' 'void 0;' 'the split checkbox splits A | B'
broken divider 'this.setSplitAt(q.x / canvas.width);' 'void 0;' 'dragging the divider moves it'
broken flip-key "else if (event.key === 'f') this.setFlip(true);" "else if (event.key === 'f') void 0;" 'holding f flips A and B'
broken flip-button "this.flipButton.addEventListener('pointerdown', () => this.setFlip(true));" '' 'the hold-to-flip button flips while pressed'
broken compare 'this.setCompare(Number(this.compareSelect.value));' 'void 0;' 'the compare list chooses image B'
broken error-kind 'this.setErrorKind(this.kindSelect.value);' 'void 0;' 'the error-map list shows the signed difference'
broken diverging 'diverging((v / limit + 1) / 2)' 'diverging((1 - v / limit) / 2)' 'positive differences are red, negative blue'
broken hover 'this.setHover(Math.floor(p.x), Math.floor(p.y));' 'void 0;' 'hovering names the pixel'
broken crop 'this.setCrop(this.cropRect(drag.from, to));' 'void 0;' 'dragging with the crop tool defines the crop'
broken crop-save "a.addEventListener('click', () => { a.href = canvas.toDataURL('image/png'); });" '' 'a crop saves as a PNG of its pixels'
broken zoom-key "else if (event.key === '+' || event.key === '=') this.zoomBy(2);" "else if (event.key === '+' || event.key === '=') this.setExposure(this.exposure + 0.5);" 'key + zooms in, as the + button does'
broken exposure-key "else if (event.key === 'e') this.setExposure(this.exposure + 0.5);" '' 'key e raises the exposure'
broken stale-caption "if (!e.rgb) return e.label + ': ' + (e.note || 'no image');" "if (!e.rgb) return this.viewCaption.textContent;" 'a variant that could not run says why, without the stale caption'
broken message-wrap 'const width = Math.max(x1 - x0 - 20, 40);' 'const width = 1e9;' 'its message fits the pane'
broken labels 'if (boxes.some((b) => overlaps(b, box)) || points.some((q) => overlaps(q, box))) continue;' '' 'labels around crowded points neither overlap nor cover a point'
broken stress-table 'table.stress td, table.stress th { overflow-wrap: anywhere; }' '' 'the robustness table fits the page'
broken banner 'id="stress-banner"' 'id="banner"' 'the stress banner comes first and counts known limits and new failures'

# The self-test must catch a broken page: a copy whose exposure control does nothing.
handler='this.setExposure(Number(this.exposureInput.value));'
check "the exposure handler is where the negative check expects it" grep -qF "$handler" "$report"
sed "s|$handler|void 0;|" "$report" >"$work/m/broken-exposure.html"
result=$(verdict "$work/m/broken-exposure.html")
check "self-test fails with a broken exposure handler" contains "$result" "SELFTEST FAIL"
check "…naming the exposure check" contains "$result" '"name":"exposure input changes the image","ok":false'
check "…and only the exposure checks" lacks "$result" '"name":"the key changes the image","ok":false'
# …a page whose start-up throws (caught: the verdict names the error)…
check "the start-up is where the negative check expects it" grep -qF "data = JSON.parse(" "$report"
sed 's|data = JSON.parse(|data = undefinedName(|' "$report" >"$work/m/broken-start.html"
result=$(verdict "$work/m/broken-start.html")
check "self-test fails when start-up throws" contains "$result" '"name":"no script errors","ok":false'
check "…naming the error" contains "$result" "undefinedName"
# …and a page whose script does not even parse (no verdict at all).
sed "s|'use strict';|'use strict'; }}}|" "$report" >"$work/m/broken-syntax.html"
result=$(verdict "$work/m/broken-syntax.html")
check "no verdict when the script does not parse" lacks "$result" "SELFTEST PASS"

mkdir -p "$artefacts"
rm -f "$artefacts/report.png"
browser --screenshot="$artefacts/report.png" --window-size=1400,2600 "file://$report" >/dev/null
check "screenshot saved" [ -s "$artefacts/report.png" ]
cp "$report" "$artefacts/report.html"

echo "browser test: $passed passed, $failed failed (screenshot: $artefacts/report.png)"
[ "$failed" -eq 0 ]
