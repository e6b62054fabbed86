#!/usr/bin/env bash
# Command-line tests of pinned references (docs/references.md): `gibench reference --pin`
# (rendered and closed form, refusing to overwrite without --replace, bad input), `--verify`
# (exit 0 on a correct pin, exit 1 on a deliberately broken one: the mutation check, exit 2
# on a stale one), and a matrix measured against pins. Everything lives in a scratch folder.
# Usage: pin_cli_test.sh PATH/TO/gibench PATH/TO/pin_scale SOURCE_DIR
set -uo pipefail
gibench=$1
pin_scale=$2
source_dir=$(cd "$3" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=cli_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"

pins=$work/pins
cp "$source_dir/scenes/furnace.json" "$work/furnace.json"
cp "$source_dir/scenes/cornell-box.json" "$work/box.json"
hash_of() { sha256sum "$1" | cut -d' ' -f1; }

# A closed-form pin: exact, no noise, written with its provenance.
run reference --scene "$work/furnace.json" --resolution 8x8 --pin --closed-form --pinned-dir "$pins"
check "closed-form pin exits 0" [ "$status" -eq 0 ]
check "closed-form pin says where" stdout_has "reference pinned: $pins/furnace-8x8/reference.exr"
check "closed-form pin has no noise" stdout_has "noise (mean relative standard error): 0,"
check "pin has provenance" grep -q '"pinned": true' "$pins/furnace-8x8/provenance.json"
check "pin records the formula" grep -q '"formula": "L = Le / (1 - rho)"' \
  "$pins/furnace-8x8/provenance.json"
check "pin leaves no temporary folder" [ "$(ls -A "$pins")" = "furnace-8x8" ]

# No overwrite without --replace; the pin is untouched.
before=$(hash_of "$pins/furnace-8x8/reference.exr")
run reference --scene "$work/furnace.json" --resolution 8x8 --pin --spp 16 --pinned-dir "$pins"
check "second pin exits 2" [ "$status" -eq 2 ]
check "second pin says --replace" stderr_has "already there"
check "second pin names the folder" stderr_has "$pins/furnace-8x8"
check "refused pin is untouched" [ "$(hash_of "$pins/furnace-8x8/reference.exr")" = "$before" ]
run reference --scene "$work/furnace.json" --resolution 8x8 --pin --closed-form --replace \
  --pinned-dir "$pins"
check "--replace exits 0" [ "$status" -eq 0 ]

# Bad input for --pin: exit 2, nothing written.
run reference --scene "$work/box.json" --resolution 8x8 --pin --pinned-dir "$work/bad"
check "pin without budget exits 2" [ "$status" -eq 2 ]
check "pin without budget says what to give" stderr_has "--closed-form"
run reference --scene "$work/box.json" --resolution 8x8 --pin --closed-form --pinned-dir "$work/bad"
check "closed form of the box exits 2" [ "$status" -eq 2 ]
check "closed form names the condition" stderr_has "box.json: shapes: no closed form"
run reference --scene "$work/box.json" --pin --closed-form --spp 4 --pinned-dir "$work/bad"
check "closed form with --spp exits 2" [ "$status" -eq 2 ]
run reference --scene "$work/box.json" --replace --spp 4 --store "$work/store"
check "--replace without --pin exits 2" [ "$status" -eq 2 ]
check "bad pins write nothing" no_files "$work/bad"

# A rendered pin, made in steps with progress lines, then verified: it agrees.
run reference --scene "$work/box.json" --resolution 8x8 --pin --spp 4096 --pinned-dir "$pins"
check "rendered pin exits 0" [ "$status" -eq 0 ]
check "rendered pin reports progress" stderr_has "box-8x8 (path): done, 4096 passes in "
run reference --verify --pinned-dir "$pins" --spp 256 --seeds 4
check "verify of correct pins exits 0" [ "$status" -eq 0 ]
check "verify prints a line per pin" stdout_has "agrees   box-8x8 (path vs path, 4 seeds x 256 passes"
check "verify runs the closed form with unlimited bounces" \
  stdout_has "agrees   furnace-8x8 (closed_form vs path"
check "verify sums up" stdout_has "2 of 2 pins agree"

# The mutation check: the box's pin scaled by 0.97, hashes updated so it loads as intact.
cp -r "$pins" "$work/broken"
"$pin_scale" "$work/broken/box-8x8" 0.97
run reference --verify --pinned-dir "$work/broken" --scene "$work/box.json" --spp 256 --seeds 4
check "verify of a 3 % scaled pin exits 1" [ "$status" -eq 1 ]
check "verify says which pin disagrees" stdout_has "DISAGREES box-8x8"
check "verify sums up the failure" stdout_has "0 of 1 pins agree"

# A stale pin (the scene changed since pinning) and a corrupt one are bad input, found
# before anything renders.
sed 's/"albedo": \[0.5, 0.5, 0.5\]/"albedo": [0.6, 0.6, 0.6]/' "$source_dir/scenes/furnace.json" \
  >"$work/furnace.json"
run reference --verify --pinned-dir "$pins" --spp 16
check "verify of a stale pin exits 2" [ "$status" -eq 2 ]
check "stale pin is named as such" stderr_has "changed since it was pinned"
check "stale pin stops before rendering" [ ! -s "$work/stdout" ]
cp "$source_dir/scenes/furnace.json" "$work/furnace.json"
printf 'x' >>"$work/broken/box-8x8/reference.exr"
run reference --verify --pinned-dir "$work/broken" --spp 16
check "verify of a corrupt pin exits 2" [ "$status" -eq 2 ]
check "corrupt pin is named" stderr_has "truncated or corrupt"
run reference --verify --pinned-dir "$work/nowhere" --spp 16
check "verify of no pins exits 2" [ "$status" -eq 2 ]

# A matrix measured against the pins.
cat >"$work/matrix.json" <<JSON
{"format": 1, "scenes": ["box.json"], "resolution": [8, 8],
 "algorithms": [{"name": "path"}], "budgets": [{"samples": 4}], "seeds": [1],
 "reference": {"pinned": "pins"}}
JSON
run matrix --config "$work/matrix.json" --out "$work/m" --store "$work/store"
check "pinned matrix exits 0" [ "$status" -eq 0 ]
check "pinned matrix cell records the pin" \
  grep -q '"origin": "pinned"' "$work/m/cells/box__path__4spp__seed1/cell.json"
check "pinned matrix renders no reference" [ ! -d "$work/store/references" ]
sed 's/"pinned": "pins"/"pinned": "pins", "samples": 64/' "$work/matrix.json" >"$work/both.json"
run matrix --config "$work/both.json" --out "$work/m2" --store "$work/store"
check "both reference forms exit 2" [ "$status" -eq 2 ]
check "both reference forms name the path" stderr_has "both.json: reference.samples"

echo "pin_cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
