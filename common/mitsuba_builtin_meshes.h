// The built-in shapes of Mitsuba 3 that gibench stores as triangle meshes, in their object
// space, front side (the geometric normal (p1 − p0) × (p2 − p0), docs/scene-format.md) as in
// Mitsuba: `rectangle` is [−1, 1]² in the plane z = 0 facing +z; `cube` is [−1, 1]³ facing
// outwards; `disk` is the unit disk in z = 0 facing +z, approximated by a fan of
// kDiskSegments triangles (Mitsuba's disk is analytic: the fan's area is
// N/(2π)·sin(2π/N) ≈ 99.96% of the disk's, so an emitting disk gives that fraction of the
// power). No shading normals: each is flat, as in Mitsuba.
#pragma once

#include <glm/vec3.hpp>

#include <vector>

#include "common/math.h"

namespace gibench {

struct DoubleMesh {
  std::vector<dvec3> positions;
  std::vector<dvec3> normals;  // empty, or one per position
  std::vector<glm::uvec3> triangles;
};

inline constexpr int kDiskSegments = 128;

DoubleMesh mitsuba_rectangle_mesh();
DoubleMesh mitsuba_cube_mesh();
DoubleMesh mitsuba_disk_mesh();

}  // namespace gibench
