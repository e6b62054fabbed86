#!/usr/bin/env bash
# Command-line tests of `gibench check`: exit codes 0 / 1 / 2, the gate table, baselines
# written with provenance and what moved, failure maps as EXR. Small suites in a scratch
# folder with their own reference store, so the committed baselines are never touched.
# Usage: check_cli_test.sh PATH/TO/gibench SOURCE_DIR
set -uo pipefail
gibench=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=cli_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"

store=(--store "$work/store")
suite=$work/suite.json
cat >"$suite" <<JSON
{
  "format": 1, "name": "cli", "baselines": "baselines/cli.json",
  "reference": {"samples": 256, "seed": 0},
  "cases": [
    {"name": "whitted-box", "scene": "$source_dir/scenes/cornell-box.json",
     "resolution": [16, 16], "algorithm": "whitted", "seeds": [1, 2, 3], "samples": 4,
     "gates": {"bias": {}}},
    {"name": "whitted-tiny", "scene": "$source_dir/scenes/cornell-box.json",
     "resolution": [8, 8], "algorithm": "whitted", "seeds": [1, 2, 3], "samples": 2,
     "gates": {"bias": {}}}
  ]
}
JSON

# Bad input: exit 2 with the file and the JSON path.
sed 's/"bias": {}/"bais": {}/' "$suite" >"$work/typo.json"
run check --suite "$work/typo.json" --out "$work/o" "${store[@]}"
check "typo exits 2" [ "$status" -eq 2 ]
check "typo names the path" stderr_has "typo.json: cases[0].gates"
check "typo suggests the key" stderr_has "bias"
run check --suite "$work/absent.json" --out "$work/o" "${store[@]}"
check "missing suite exits 2" [ "$status" -eq 2 ]
sed -e 's/cornell-box.json/cornell-spheres.json/' -e 's/"whitted"/"radiosity"/' "$suite" \
  >"$work/unfit.json"
run check --suite "$work/unfit.json" --out "$work/o" "${store[@]}"
check "unfit algorithm exits 2" [ "$status" -eq 2 ]
check "unfit algorithm names the case" stderr_has "unfit.json: cases[0].algorithm"
check "unfit algorithm names the features" stderr_has "mirror_material"

# No baseline yet: the bias gate fails (exit 1), the table says why, the maps are written.
run check --suite "$suite" --out "$work/o1" "${store[@]}"
check "no baseline exits 1" [ "$status" -eq 1 ]
check "table has the gate" stdout_has "whitted-box   bias"
check "table asks for baselines" stdout_has "--update-baselines"
for map in image reference variance error p_value; do
  check "failure writes $map.exr" [ -s "$work/o1/whitted-box/$map.exr" ]
done
check "check.json written" [ -s "$work/o1/check.json" ]

# --update-baselines writes them with provenance and says what moved; then the check passes.
run check --suite "$suite" --out "$work/o2" --update-baselines "${store[@]}"
check "update exits 0" [ "$status" -eq 0 ]
check "update says what moved" stdout_has "whitted-box bias: new"
check "baseline file written" [ -s "$work/baselines/cli.json" ]
check "baseline has provenance" grep -q '"code_version"' "$work/baselines/cli.json"
run check --suite "$suite" --out "$work/o3" "${store[@]}"
check "check passes" [ "$status" -eq 0 ]
check "table shows pass" stdout_has "check passed"
check "no maps when passing" [ ! -e "$work/o3/whitted-box" ]
run check --suite "$suite" --out "$work/o1" "${store[@]}"
check "passing run removes earlier maps" [ ! -e "$work/o1/whitted-box" ]

# --case runs only the named cases; an unknown name is bad input (exit 2) with a suggestion,
# and so is --case with --update-baselines (the baseline file holds every case).
run check --suite "$suite" --out "$work/o5" --case whitted-box "${store[@]}"
check "--case runs the case" [ "$status" -eq 0 ]
check "--case table has the case" stdout_has "whitted-box  bias"
check "--case leaves out the others" bash -c "! grep -q whitted-tiny '$work/stdout'"
run check --suite "$suite" --out "$work/o5" --case whitted-bx "${store[@]}"
check "--case unknown exits 2" [ "$status" -eq 2 ]
check "--case unknown names the suite" stderr_has "suite.json: cases: --case 'whitted-bx'"
check "--case unknown suggests" stderr_has "did you mean 'whitted-box'"
run check --suite "$suite" --out "$work/o5" --case whitted-box --update-baselines "${store[@]}"
check "--case with --update-baselines exits 2" [ "$status" -eq 2 ]
check "--case with --update-baselines says why" stderr_has "cannot be combined with --update-baselines"

# A moved baseline (another configuration) is stale: the gate fails until updated.
sed 's/"samples": 4,/"samples": 8,/' "$suite" >"$work/suite8.json"
run check --suite "$work/suite8.json" --out "$work/o4" "${store[@]}"
check "stale baseline exits 1" [ "$status" -eq 1 ]
check "stale baseline is named" stdout_has "stale"

echo "check_cli_test: $passed passed, $failed failed"
((failed == 0))
