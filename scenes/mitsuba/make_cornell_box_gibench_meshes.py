#!/usr/bin/env python3
"""Writes the OBJ meshes of scenes/mitsuba/cornell-box-gibench.xml from scenes/cornell-box.json.

The XML scene is the JSON Cornell box written in Mitsuba 3 XML: one OBJ per material, each
holding that material's quads with exactly the JSON's vertices (the numbers are copied as
written, so both files load to the same floats). tests/test_mitsuba_xml.cpp checks that the
two load to the same scene. Run from the repository root:
    python3 scenes/mitsuba/make_cornell_box_gibench_meshes.py
"""
import json
import pathlib

root = pathlib.Path(__file__).resolve().parent
scene = json.loads((root.parent / "cornell-box.json").read_text())
groups = {}
for shape in scene["shapes"]:
    assert shape["type"] == "quad"
    groups.setdefault(shape["material"], []).append(shape["vertices"])
for material, quads in groups.items():
    lines = [f"# {material} quads of scenes/cornell-box.json "
             "(scenes/mitsuba/make_cornell_box_gibench_meshes.py)"]
    for quad in quads:
        for v in quad:
            lines.append("v " + " ".join(repr(c) if isinstance(c, float) else str(c) for c in v))
    # Each quad as the JSON loader splits it, (v0, v1, v2) and (v0, v2, v3): tinyobjloader
    # would split an "f" with four corners along its shorter diagonal instead.
    for i in range(len(quads)):
        for k in ((1, 2, 3), (1, 3, 4)):
            lines.append("f " + " ".join(str(4 * i + c) for c in k))
    (root / "meshes" / f"cornell-{material}.obj").write_text("\n".join(lines) + "\n")
