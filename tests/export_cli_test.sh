#!/usr/bin/env bash
# `gibench export` (docs/scene-format.md, "Exporting to Mitsuba 3"): the XML and its meshes,
# the exported file read back by `gibench render`, and for bad usage or a scene with an
# obstacle exit code 2, a message naming the problem and no file written.
# Usage: export_cli_test.sh PATH/TO/gibench SOURCE_DIR
set -uo pipefail
gibench=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=cli_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"

scenes=$source_dir/scenes

expect_input_error() {  # NAME MESSAGE ARGS...: exit 2, MESSAGE on stderr, nothing in $work/bad
  local name=$1 message=$2
  shift 2
  rm -rf "$work/bad"
  run "$@"
  check "$name: exit 2" [ "$status" -eq 2 ]
  check "$name: says '$message'" stderr_has "$message"
  check "$name: writes nothing" no_files "$work/bad"
}

run export --format mitsuba "$scenes/cornell-box.json" -o "$work/out/box.xml"
check "export exits 0" [ "$status" -eq 0 ]
check "export writes the XML" [ -s "$work/out/box.xml" ]
check "export writes one PLY per mesh" [ "$(ls "$work/out/box-meshes" | grep -c '\.ply$')" -eq 16 ]
check "export says what it wrote" stdout_has "wrote $work/out/box.xml and 16 meshes"
check "export leaves no temporary files" \
  [ "$(ls -A "$work/out" "$work/out/box-meshes" | grep -c partial)" -eq 0 ]
check "the XML declares the spp, max_depth and rr_depth defaults" python3 - "$work/out/box.xml" <<'PY'
import sys
import xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
defaults = {d.get("name"): d.get("value") for d in root.findall("default")}
assert defaults == {"spp": "64", "max_depth": "65", "rr_depth": "5"}, defaults
assert root.find("sensor/sampler/integer").get("value") == "$spp"
assert len(root.findall("shape")) == 16
PY

# Instances become a shapegroup and instances (Mitsuba reads them, and so does gibench).
run export --format mitsuba "$scenes/torus-instances.json" -o "$work/out/tori.xml"
check "torus-instances exports" [ "$status" -eq 0 ]
check "torus-instances has a shapegroup" grep -q 'type="shapegroup"' "$work/out/tori.xml"

# What was written renders: gibench reads it back.
run render --scene "$work/out/box.xml" --algorithm path --spp 1 --resolution 8x8 -o "$work/r/box.exr"
check "the exported XML renders in gibench" [ "$status" -eq 0 ]

# A second export replaces the file and says so.
run export --format mitsuba "$scenes/cornell-box.json" --out "$work/out/box.xml"
check "export over an existing file exits 0" [ "$status" -eq 0 ]
check "export says it replaced the file" stdout_has "replaced the file that was there"

# Bad usage and input.
expect_input_error "unknown format" "supported: 'mitsuba'" \
  export --format pbrt "$scenes/cornell-box.json" -o "$work/bad/x.xml"
mkdir -p "$work/fixtures"
cat >"$work/fixtures/torus.json" <<'JSON'
{"format": 1,
 "camera": {"position": [0, 0, -5], "direction": [0, 0, 1], "fov_y": 40, "resolution": [8, 8]},
 "materials": {"m": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
 "shapes": [{"type": "torus", "material": "m", "major_radius": 1, "minor_radius": 0.25}]}
JSON
expect_input_error "torus" "shapes[0]: an analytic torus" \
  export --format mitsuba "$work/fixtures/torus.json" -o "$work/bad/x.xml"
expect_input_error "two-sided emitter" "two-sided emission" \
  export --format mitsuba "$scenes/furnace.json" -o "$work/bad/x.xml"
expect_input_error "missing scene" "nowhere.json" \
  export --format mitsuba "$work/nowhere.json" -o "$work/bad/x.xml"
mkdir -p "$work/folder"
expect_input_error "output is a folder" "not a folder" \
  export --format mitsuba "$scenes/cornell-box.json" -o "$work/folder"
run export --format mitsuba "$scenes/cornell-box.json"
check "missing -o: exit 2" [ "$status" -eq 2 ]
check "missing -o: says so" stderr_has "--out is required"
run export "$scenes/cornell-box.json" -o "$work/bad/x.xml"
check "missing --format: exit 2" [ "$status" -eq 2 ]
check "missing --format: says so" stderr_has "--format is required"
check "missing --format: writes nothing" no_files "$work/bad"

echo "export_cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
