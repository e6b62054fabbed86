#!/usr/bin/env bash
# Real outputs of a small matrix, one stress case and one check case, checked against the
# JSON Schemas in docs/schemas/ (tests/json_schemas_test.py; docs/results-schema.md).
# Usage: json_schemas_test.sh GIBENCH SOURCE_DIR
set -euo pipefail
gibench=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scenes=$source_dir/scenes

# path cannot run caustic-point: the matrix has ok and not-applicable cells.
cat >"$work/matrix.json" <<JSON
{"format": 1, "name": "schemas",
 "scenes": ["$scenes/furnace.json", "$scenes/caustic-point.json"], "resolution": [32, 32],
 "algorithms": [{"name": "path"}, {"name": "bdpt"}],
 "budgets": [{"samples": 2}], "seeds": [1],
 "reference": {"pinned": "$scenes/references"}}
JSON
"$gibench" matrix --config "$work/matrix.json" --out "$work/matrix" >"$work/matrix.log" 2>&1 ||
  { cat "$work/matrix.log"; exit 1; }
"$gibench" stress --case concentric-spheres --out "$work/stress" >"$work/stress.log" 2>&1 ||
  { cat "$work/stress.log"; exit 1; }
"$gibench" check --case path-furnace --out "$work/check" >"$work/check.log" 2>&1 ||
  { cat "$work/check.log"; exit 1; }
python3 "$source_dir/tests/json_schemas_test.py" "$source_dir/docs/schemas" \
  "$work/matrix/results.json" "$work/stress/stress.json" "$work/check/check.json"
