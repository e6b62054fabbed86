#!/usr/bin/env python3
"""Writes the OBJ meshes of the hand-written XML twins of gibench's JSON scenes.

scenes/mitsuba/cornell-box-gibench.xml and scenes/mitsuba/glossy-plates.xml are
scenes/cornell-box.json and scenes/glossy-plates.json written in Mitsuba 3 XML. Their quads
go into one OBJ per material, each holding that material's quads with exactly the JSON's
vertices (the numbers are copied as written, so both files load to the same floats);
tests/test_mitsuba_xml.cpp checks that each pair loads to the same scene. Shapes other than
quads (glossy-plates' spheres) are written in the XML itself. Run from the repository root:
    python3 scenes/mitsuba/make_gibench_meshes.py
"""
import json
import pathlib

root = pathlib.Path(__file__).resolve().parent
# JSON scene -> prefix of its OBJ files in meshes/
SCENES = {"cornell-box": "cornell", "glossy-plates": "glossy-plates"}


def number(c):
    return repr(c) if isinstance(c, float) else str(c)


for stem, prefix in SCENES.items():
    scene = json.loads((root.parent / f"{stem}.json").read_text())
    groups = {}
    for shape in scene["shapes"]:
        if shape["type"] == "quad":
            groups.setdefault(shape["material"], []).append(shape["vertices"])
    for material, quads in groups.items():
        lines = [f"# {material} quads of scenes/{stem}.json "
                 "(scenes/mitsuba/make_gibench_meshes.py)"]
        for quad in quads:
            for v in quad:
                lines.append("v " + " ".join(number(c) for c in v))
        # Each quad as the JSON loader splits it, (v0, v1, v2) and (v0, v2, v3): tinyobjloader
        # would split an "f" with four corners along its shorter diagonal instead.
        for i in range(len(quads)):
            for k in ((1, 2, 3), (1, 3, 4)):
                lines.append("f " + " ".join(str(4 * i + c) for c in k))
        (root / "meshes" / f"{prefix}-{material}.obj").write_text("\n".join(lines) + "\n")
