// Scenes the microbenchmarks share: the shipped scenes at a benchmark resolution, and
// cornell-box with a procedural mesh of a chosen triangle count (docs/performance.md, "The cases":
// "a procedural mesh of about 1M triangles"; BVH build time against triangle count).
#pragma once

#include <cstddef>
#include <string>

#include "common/scene.h"

namespace gibench::bench {

// scenes/<name>.json rendered at resolution × resolution (the field of view is kept).
Scene shipped_scene(const std::string& name, int resolution);

// A closed, bumpy sphere (a UV sphere whose radius is modulated by smooth bumps, so rays
// see varied slopes and the BVH is not a trivial grid) with about `triangles` triangles,
// without shading normals. The exact count is 4·R·(R − 1) for R latitude bands.
TriangleMesh procedural_blob(size_t triangles, const vec3& center, float radius);

// scenes/cornell-box.json with procedural_blob(triangles) standing on its floor, diffuse
// (albedo 0.6), at resolution × resolution.
Scene cornell_box_with_blob(size_t triangles, int resolution);

// Triangles in every shape of the scene (instances not expanded).
size_t triangle_count(const Scene& scene);

}  // namespace gibench::bench
