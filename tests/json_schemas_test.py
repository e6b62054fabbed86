"""Checks real gibench outputs against the JSON Schemas in docs/schemas/ (docs/results-schema.md).

Usage: json_schemas_test.py SCHEMA_DIR results.json stress.json check.json

Every cell of results.json and every cells/<id>/cell.json beside it is checked against
cell.schema.json. Each schema is also shown to reject a broken copy of its real input (a
required key removed, a wrong type), so a schema that accepts anything fails the test.
"""
import copy
import glob
import json
import os
import sys

from jsonschema import Draft202012Validator


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def errors(schema, document):
    return sorted(e.message for e in Draft202012Validator(schema).iter_errors(document))


def main():
    # The stress and check outputs are optional: a matrix's alone can be checked.
    schema_dir, results_file = sys.argv[1:3]
    stress_file, check_file = (sys.argv[3:5] + [None, None])[:2]
    schemas = {name: load(os.path.join(schema_dir, name + ".schema.json"))
               for name in ("results", "cell", "stress", "check")}
    for schema in schemas.values():
        Draft202012Validator.check_schema(schema)
    failures = []

    def expect_valid(name, document, what):
        found = errors(schemas[name], document)
        if found:
            failures.append(f"{what} does not match {name}.schema.json: {found[:3]}")

    def expect_invalid(name, document, what):
        if not errors(schemas[name], document):
            failures.append(f"{name}.schema.json accepts {what}")

    results = load(results_file)
    expect_valid("results", results, results_file)
    cell_files = glob.glob(os.path.join(os.path.dirname(results_file), "cells", "*", "cell.json"))
    if not cell_files:
        failures.append("no cells/*/cell.json beside " + results_file)
    for cell in results["cells"]:
        expect_valid("cell", cell, f"{results_file} cell {cell.get('id')}")
    for cell_file in cell_files:
        expect_valid("cell", load(cell_file), cell_file)
    if stress_file:
        stress = load(stress_file)
        expect_valid("stress", stress, stress_file)
    if check_file:
        check = load(check_file)
        expect_valid("check", check, check_file)

    # Broken copies: each must be rejected.
    broken = copy.deepcopy(results)
    del broken["machine"]["code_version"]
    expect_invalid("results", broken, "results.json without machine.code_version")
    ok_cells = [c for c in results["cells"] if c["status"] == "ok"]
    if not ok_cells:
        failures.append("no ok cell in " + results_file)
    else:
        cell = copy.deepcopy(ok_cells[0])
        del cell["final_metrics"]
        expect_invalid("cell", cell, "an ok cell without final_metrics")
        cell = copy.deepcopy(ok_cells[0])
        cell["nonfinite_samples"] = 3
        expect_invalid("cell", cell, "an ok cell with NaN/Inf samples")
    peer_cells = [c for c in ok_cells if "peer" in c]
    if peer_cells:
        cell = copy.deepcopy(peer_cells[0])
        del cell["peer"]["version"]
        expect_invalid("cell", cell, "a peer's cell without the peer's version")
    cell = {k: v for k, v in results["cells"][0].items()}
    cell["status"] = "broken"
    expect_invalid("cell", cell, "a cell with an unknown status")
    if stress_file:
        broken = copy.deepcopy(stress)
        broken["cases"][0]["figure"] = "high"
        expect_invalid("stress", broken, "a stress row whose figure is text")
    if check_file:
        broken = copy.deepcopy(check)
        del broken["cases"][0]["gates"][0]["passed"]
        expect_invalid("check", broken, "a gate without its verdict")

    if failures:
        print("\n".join("FAIL: " + f for f in failures[:10]))
        if len(failures) > 10:
            print(f"... and {len(failures) - 10} more")
        return 1
    others = " and ".join(n for n, f in (("stress", stress_file), ("check", check_file)) if f)
    print(f"json schemas: results, {len(cell_files)} cell records"
          f"{', ' + others if others else ''} match; every broken copy is rejected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
