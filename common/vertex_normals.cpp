#include "common/vertex_normals.h"

#include <cmath>

namespace gibench {

namespace {

// The angle at `a` between the edges to `b` and `c`, robust near 0 and π.
double corner_angle(const dvec3& a, const dvec3& b, const dvec3& c) {
  const dvec3 e1 = b - a, e2 = c - a;
  return std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
}

}  // namespace

bool add_angle_weighted_normals(TriangleMesh& mesh) {
  std::vector<dvec3> sums(mesh.positions.size(), dvec3(0.0));
  std::vector<bool> used(mesh.positions.size(), false);
  for (const glm::uvec3& t : mesh.triangles) {
    const dvec3 p[3] = {dvec3(mesh.positions[t.x]), dvec3(mesh.positions[t.y]),
                        dvec3(mesh.positions[t.z])};
    const dvec3 cross = glm::cross(p[1] - p[0], p[2] - p[0]);
    const double length = glm::length(cross);
    for (int k = 0; k < 3; ++k) used[t[k]] = true;
    if (!(length > 0.0) || !std::isfinite(length)) continue;  // no direction to contribute
    const dvec3 face_normal = cross / length;
    for (int k = 0; k < 3; ++k)
      sums[t[k]] += corner_angle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]) * face_normal;
  }
  std::vector<vec3> normals(mesh.positions.size(), vec3(0.0f, 0.0f, 1.0f));
  for (size_t i = 0; i < sums.size(); ++i) {
    if (!used[i]) continue;
    const vec3 n(sums[i]);
    const float length = glm::length(n);
    if (!(length > 1e-6f) || !std::isfinite(length)) return false;
    normals[i] = n / length;
  }
  mesh.normals = std::move(normals);
  return true;
}

}  // namespace gibench
