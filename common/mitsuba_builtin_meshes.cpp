#include "common/mitsuba_builtin_meshes.h"

#include <cmath>

namespace gibench {

namespace {

// Appends the quad c0 c1 c2 c3 (counter-clockwise seen from its front) as two triangles.
void add_quad(DoubleMesh& mesh, const dvec3& c0, const dvec3& c1, const dvec3& c2,
              const dvec3& c3) {
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), {c0, c1, c2, c3});
  mesh.triangles.push_back({base, base + 1, base + 2});
  mesh.triangles.push_back({base, base + 2, base + 3});
}

}  // namespace

DoubleMesh mitsuba_rectangle_mesh() {
  DoubleMesh mesh;
  add_quad(mesh, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
  return mesh;
}

DoubleMesh mitsuba_cube_mesh() {
  DoubleMesh mesh;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      dvec3 normal(0.0), u(0.0), v(0.0);
      normal[axis] = sign;
      u[(axis + 1) % 3] = 1.0;  // u × v = +axis (cyclic order)
      v[(axis + 2) % 3] = 1.0;
      if (sign < 0.0) std::swap(u, v);  // so that u × v = normal
      add_quad(mesh, normal - u - v, normal + u - v, normal + u + v, normal - u + v);
    }
  }
  return mesh;
}

DoubleMesh mitsuba_disk_mesh() {
  DoubleMesh mesh;
  mesh.positions.push_back(dvec3(0.0));
  const double step = 2.0 * 3.14159265358979323846 / kDiskSegments;
  for (int i = 0; i < kDiskSegments; ++i)
    mesh.positions.push_back({std::cos(i * step), std::sin(i * step), 0.0});
  for (uint32_t i = 0; i < kDiskSegments; ++i)
    mesh.triangles.push_back({0u, 1u + i, 1u + (i + 1) % kDiskSegments});
  return mesh;
}

}  // namespace gibench
