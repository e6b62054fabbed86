#!/usr/bin/env bash
# Command-line tests of `gibench`: outputs and their records, exit codes and messages for bad
# usage and input, and that a refused or failed run leaves no output files behind.
# Usage: cli_test.sh PATH/TO/gibench SOURCE_DIR
set -uo pipefail
gibench=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=cli_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"

scenes=$source_dir/scenes

# A successful render writes EXR, PNG and a JSON record with the provenance.
run render --scene "$scenes/furnace.json" --algorithm path --spp 4 --resolution 16x8 \
  --seed 3 --set max_bounces=3 --variance --output "$work/out/f.exr"
check "render exits 0" [ "$status" -eq 0 ]

"$gibench" --version >"$work/version" 2>&1
status=$?
check "--version exits 0" [ "$status" -eq 0 ]
check "--version names the code, the libraries and Embree's ISA" python3 - "$work/version" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
for pattern in (r"^gibench [0-9a-f]{7,}", r"^Embree 3\.", r"^oneTBB ", r"^OpenImageIO ",
                r"^CPU: .*hardware threads; Embree kernels: (AVX-512|AVX/AVX2|SSE)"):
    assert re.search(pattern, text, re.M), (pattern, text)
PY
check "render writes exr" [ -s "$work/out/f.exr" ]
check "render writes png" [ -s "$work/out/f.png" ]
check "render writes json" [ -s "$work/out/f.json" ]
check "record holds settings, seed, samples, rays, version" python3 - "$work/out/f.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["algorithm"]["settings"]["max_bounces"] == 3, r["algorithm"]
assert r["algorithm"]["settings"]["russian_roulette"] is True
assert r["seed"] == 3 and r["passes"] == 4 and r["resolution"] == [16, 8]
assert r["samples_total"] == 16 * 8 * 4
assert r["stats"]["rays_cast"] > 0 and r["nonfinite_samples"] == 0 and r["status"] == "ok"
assert r["provenance"]["code_version"] not in ("", None)
assert r["time_seconds"]["render"] > 0
assert "area_light" in r["scene"]["required_features"]
PY
check "no temporary files left" [ "$(ls -A "$work/out" | wc -l)" -eq 3 ]

# A time budget renders at least one pass and records the time.
run render --scene "$scenes/furnace.json" --algorithm path --time 0.2 --output "$work/t/t.exr"
check "time budget exits 0" [ "$status" -eq 0 ]
check "time budget records kind" grep -q '"time"' "$work/t/t.json"

# One output spelling across commands: --out (and -o); --output is kept as an alias.
run render --scene "$scenes/furnace.json" --algorithm path --spp 1 --resolution 4x4 --out "$work/o1/f.exr"
check "render --out exits 0" [ "$status" -eq 0 ]
check "render --out writes the exr" [ -s "$work/o1/f.exr" ]
run render --scene "$scenes/furnace.json" --algorithm path --spp 1 --resolution 4x4 -o "$work/o2/f.exr"
check "render -o exits 0" [ "$status" -eq 0 ]
check "render -o writes the exr" [ -s "$work/o2/f.exr" ]
"$gibench" render --help >"$work/render-help" 2>&1
check "render --help names --out first" grep -q -- "-o,--out,--output" "$work/render-help"
# --help shows each option's default, and none where the default means "not given".
check "render --help shows the seed's default" grep -qE -- "--seed .*=0" "$work/render-help"
check "render --help shows no default for --spp" bash -c "! grep -qE -- '--spp [^=]*=' '$work/render-help'"
"$gibench" reference --help >"$work/reference-help" 2>&1
check "reference --help shows --spp's default" grep -qE -- "--spp .*=1024" "$work/reference-help"

# --algorithm all renders every applicable algorithm.
run render --scene "$scenes/furnace.json" --algorithm all --spp 1 --output "$work/all/f.exr"
check "all exits 0" [ "$status" -eq 0 ]
check "all writes per-algorithm files" [ -s "$work/all/f.path.exr" ]

# Bad usage and input: exit 2, one clear message, nothing written.
expect_input_error() {  # NAME MESSAGE ARGS...
  local name=$1 message=$2
  shift 2
  rm -rf "$work/bad"
  run "$@"
  check "$name: exit 2" [ "$status" -eq 2 ]
  check "$name: says '$message'" stderr_has "$message"
  check "$name: writes nothing" no_files "$work/bad"
}

expect_input_error "unknown algorithm" "did you mean 'path'" \
  render --scene "$scenes/furnace.json" --algorithm pth --spp 1 --output "$work/bad/x.exr"
expect_input_error "unknown setting" "did you mean 'max_bounces'" \
  render --scene "$scenes/furnace.json" --algorithm path --spp 1 --set max_bounce=2 \
  --output "$work/bad/x.exr"
expect_input_error "setting out of range" "integer in [-1, 1000000]" \
  render --scene "$scenes/furnace.json" --algorithm path --spp 1 --set max_bounces=-2 \
  --output "$work/bad/x.exr"
expect_input_error "setting of wrong type" "expected true or false" \
  render --scene "$scenes/furnace.json" --algorithm path --spp 1 --set russian_roulette=maybe \
  --output "$work/bad/x.exr"
expect_input_error "resolution 0" "each side must be in [1, 16384]" \
  render --scene "$scenes/furnace.json" --algorithm path --spp 1 --resolution 0x10 \
  --output "$work/bad/x.exr"
expect_input_error "resolution too large" "each side must be in [1, 16384]" \
  render --scene "$scenes/furnace.json" --algorithm path --spp 1 --resolution 16385x10 \
  --output "$work/bad/x.exr"
expect_input_error "output not exr" "ending in .exr" \
  render --scene "$scenes/furnace.json" --algorithm path --spp 1 --output "$work/bad/x.png"
expect_input_error "no budget" "--spp N or --time SECONDS" \
  render --scene "$scenes/furnace.json" --algorithm path --output "$work/bad/x.exr"
expect_input_error "missing scene" "cannot" \
  render --scene "$work/nope.json" --algorithm path --spp 1 --output "$work/bad/x.exr"

printf '{\n  "format": 1,\n  "camera": {,\n}\n' >"$work/broken.json"
expect_input_error "malformed JSON" "broken.json: 3:" \
  render --scene "$work/broken.json" --algorithm path --spp 1 --output "$work/bad/x.exr"

# An algorithm that cannot model the scene refuses, naming the missing feature.
cat >"$work/caustic.json" <<'JSON'
{
  "format": 1,
  "camera": {"position": [0, 1, -3], "look_at": [0, 0, 0], "fov_y": 40, "resolution": [8, 8]},
  "materials": {"white": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]},
                "glass": {"type": "dielectric", "ior": 1.5}},
  "shapes": [
    {"type": "quad", "material": "white", "vertices": [[-2, 0, -2], [-2, 0, 2], [2, 0, 2], [2, 0, -2]]},
    {"type": "sphere", "material": "glass", "center": [0, 0.5, 0], "radius": 0.4}
  ],
  "lights": [{"type": "point", "position": [0, 3, 0], "intensity": [10, 10, 10]}]
}
JSON
expect_input_error "not applicable" "lacks delta_light_caustics" \
  render --scene "$work/caustic.json" --algorithm path --spp 1 --output "$work/bad/x.exr"
run render --scene "$work/caustic.json" --algorithm all --spp 1 --output "$work/bad/x.exr"
check "all on unmodelable scene: not applicable listed" stdout_has "path: not applicable"
# Glossy (GGX) materials: path, bdpt and mlt render them; the photon methods, Whitted and
# radiosity refuse them by name.
for algorithm in path bdpt mlt; do
  run render --scene "$scenes/glossy-plates.json" --algorithm "$algorithm" --spp 2 \
    --resolution 16x12 --output "$work/glossy/$algorithm.exr"
  check "$algorithm renders glossy-plates" [ "$status" -eq 0 ]
done
for algorithm in sppm photon whitted radiosity; do
  expect_input_error "$algorithm refuses glossy" "lacks glossy_material" \
    render --scene "$scenes/glossy-plates.json" --algorithm "$algorithm" --spp 1 \
    --output "$work/bad/x.exr"
done

# Unknown option: CLI11 usage error, exit 2.
run render --scene "$scenes/furnace.json" --algorithm path --spp 1 --output "$work/x.exr" --bogus
check "unknown option exits 2" [ "$status" -eq 2 ]

# References: built once into the store, then reused; refused when they cannot be right.
run reference --scene "$scenes/furnace.json" --spp 8 --resolution 8x8 --store "$work/store"
check "reference exits 0" [ "$status" -eq 0 ]
check "reference is built" stdout_has "reference built"
run reference --scene "$scenes/furnace.json" --spp 8 --resolution 8x8 --store "$work/store"
check "reference is reused" stdout_has "reference reused"
GIBENCH_STORE="$work/env-store" "$gibench" reference --scene "$scenes/furnace.json" --spp 4 \
  --resolution 4x4 >/dev/null 2>&1
check "GIBENCH_STORE is honoured" [ -d "$work/env-store/references" ]
rm -rf "$work/bad"
run reference --scene "$work/caustic.json" --spp 1 --store "$work/bad"
check "unsampleable reference exits 2" [ "$status" -eq 2 ]
check "unsampleable reference says why" stderr_has "cannot sample this scene's light paths"
check "unsampleable reference writes nothing" no_files "$work/bad"
run reference --scene "$scenes/furnace.json" --external "$work/out/f.exr" --store "$work/store"
check "external reference of the wrong size exits 2" [ "$status" -eq 2 ]
check "external reference names the sizes" stderr_has "16x8"

# The matrix: killed with SIGKILL mid-run, then resumed, it gives the same cells as an
# uninterrupted run and computes none twice.
cat >"$work/matrix.json" <<JSON
{"format": 1, "name": "kill-test", "scenes": ["$scenes/furnace.json", "$scenes/cornell-box.json"],
 "resolution": [16, 16], "algorithms": [{"name": "path"}],
 "budgets": [{"samples": 8}, {"samples": 32}], "seeds": [1, 2, 3], "reference": {"samples": 64}}
JSON
run matrix --config "$work/matrix.json" --out "$work/whole" --store "$work/mstore"
[ "$status" -eq 0 ] || { echo "matrix failed:"; tail -5 "$work/stderr"; cat "$work/stdout"; }
check "matrix exits 0" [ "$status" -eq 0 ]
check "matrix writes results.json" [ -s "$work/whole/results.json" ]
"$gibench" matrix --config "$work/matrix.json" --out "$work/killed" --store "$work/mstore" \
  >/dev/null 2>"$work/killed.log" &
matrix_pid=$!
for _ in $(seq 1 200); do
  [ "$(find "$work/killed/cells" -name cell.json 2>/dev/null | wc -l)" -ge 2 ] && break
  sleep 0.05
done
kill -9 "$matrix_pid" 2>/dev/null
wait "$matrix_pid" 2>/dev/null
finished_before=$(find "$work/killed/cells" -name cell.json | wc -l)
check "killed run left valid results.json" python3 -c "import json; json.load(open('$work/killed/results.json'))"
run matrix --config "$work/matrix.json" --out "$work/killed" --store "$work/mstore"
check "rerun without --resume is refused" [ "$status" -eq 2 ]
run matrix --config "$work/matrix.json" --out "$work/killed" --store "$work/mstore" --resume
check "resume exits 0" [ "$status" -eq 0 ]
recomputed=$(grep -c '^\[' "$work/stderr" || true)
check "resume computes only the missing cells" [ "$recomputed" -eq $((12 - finished_before)) ]
check "resumed cells equal the uninterrupted run" python3 - "$work/whole/results.json" "$work/killed/results.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["complete"] and len(a["cells"]) == len(b["cells"]) == 12
for x, y in zip(a["cells"], b["cells"]):
    assert x["id"] == y["id"] and x["final_metrics"] == y["final_metrics"], (x["id"], y["id"])
PY
run matrix --config "$work/matrix.json" --out "$work/x" --shard 2/2
check "bad shard exits 2" [ "$status" -eq 2 ]
check "bad shard says what is expected" stderr_has "expected I/N"

# Listings.
run algorithms
check "algorithms exits 0" [ "$status" -eq 0 ]
check "algorithms lists path and its settings" stdout_has "max_bounces"
run algorithms --json
check "algorithms --json parses" python3 -c "import json,sys; d=json.load(open('$work/stdout')); assert d[0]['name']=='path'"
run scenes "$scenes"
check "scenes exits 0" [ "$status" -eq 0 ]
check "scenes lists cornell-box" stdout_has "cornell-box"
check "scenes names required features" stdout_has "requires: diffuse_material, area_light, triangle_mesh"
cp "$work/caustic.json" "$work/broken.json" "$work/bad_scenes/" 2>/dev/null || {
  mkdir -p "$work/bad_scenes" && cp "$work/caustic.json" "$work/broken.json" "$work/bad_scenes/"
}
run scenes "$work/bad_scenes"
check "scenes with a broken file exits 2" [ "$status" -eq 2 ]
check "scenes reports refusal" stdout_has "not path: lacks delta_light_caustics"

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
