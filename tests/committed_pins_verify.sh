#!/usr/bin/env bash
# A short `gibench reference --verify` of every pin committed in scenes/references
# (docs/references.md, "Verifying pins"): each pin is rendered afresh by the current code and
# must agree. Sample budgets rather than time budgets, so the run is the same on any machine:
# about 4 M camera samples per Cornell pin, 4 x 256 spp per furnace (closed forms, unlimited
# bounces), 16 seeds x 4 passes per sppm pin (2 on glass-table, whose closed room makes a pass
# slower), 4 x 16 spp on the bdpt pin of door-ajar, 4 x 64 spp on glossy-plates. Then the mutation
# check on real data: the shipped caustic pin scaled by 0.97 must disagree (the unit tests
# scale a small path pin; an sppm pin needs the shipped one's photons to show 3 %).
# Usage: committed_pins_verify.sh PATH/TO/gibench PATH/TO/pin_scale SOURCE_DIR
set -uo pipefail
gibench=$1
pin_scale=$2
source_dir=$(cd "$3" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=cli_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"

pins=$source_dir/scenes/references
scenes=$source_dir/scenes
verify=(reference --verify --pinned-dir "$pins")
boxes=(--scene "$scenes/cornell-box.json" --scene "$scenes/cornell-spheres.json")
furnaces=(--scene "$scenes/furnace.json" --scene "$scenes/check/furnace-rho09.json")
start=$SECONDS

verify_pass() {  # verify_pass OPTIONS...: the pins they choose must all agree
  run "${verify[@]}" "$@"
  cat "$work/stdout"
  check "verify $* exits 0" [ "$status" -eq 0 ]
}
verify_pass --resolution 32x32 --spp 1024 "${boxes[@]}"
verify_pass --resolution 128x128 --spp 64 "${boxes[@]}"
verify_pass --spp 256 "${furnaces[@]}"
verify_pass --scene "$scenes/caustic-point.json" --spp 4
verify_pass --scene "$scenes/door-ajar.json" --spp 16
verify_pass --scene "$scenes/glass-table.json" --spp 2
verify_pass --scene "$scenes/glossy-plates.json" --spp 64

mkdir -p "$work/broken"
cp -r "$pins/caustic-point-32x32" "$work/broken/"
"$pin_scale" "$work/broken/caustic-point-32x32" 0.97
run reference --verify --pinned-dir "$work/broken" --spp 4
cat "$work/stdout"
check "the caustic pin scaled by 0.97 disagrees (exit 1)" [ "$status" -eq 1 ]
check "the scaled pin is named" stdout_has "DISAGREES caustic-point-32x32"

echo "committed_pins_verify: $passed passed, $failed failed in $((SECONDS - start)) s"
[ "$failed" -eq 0 ]
