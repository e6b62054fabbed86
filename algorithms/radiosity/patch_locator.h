// Which patch a ray hit: SceneView reports a world-space hit point, not a primitive id, so
// the point is looked up in a uniform grid over the radiosity surfaces (the nearest surface
// among those whose bounds cover the point's cell), then the element tree is descended to
// the leaf that contains it. The side hit is the one facing the incoming ray.
#pragma once

#include <vector>

#include "algorithms/radiosity/patch_hierarchy.h"

namespace gibench::radiosity {

struct PatchHit {
  int32_t patch = -1;  // -1: no surface near the point (counted; must not happen)
  // Where in the patch: barycentrics (b1, b2) of a triangle piece, or the fractions
  // ((z − z0)/(z1 − z0), (φ − φ0)/(φ1 − φ0)) of a sphere cell.
  vec2 local{0.0f};
};

class PatchLocator {
 public:
  explicit PatchLocator(const PatchHierarchy& hierarchy);

  // `incoming`: direction of the ray that arrived at `position`.
  PatchHit locate(const vec3& position, const vec3& incoming) const;

  size_t bytes() const;

 private:
  const PatchHierarchy& hierarchy_;
  vec3 grid_min_{0.0f}, cell_size_{1.0f};
  glm::ivec3 resolution_{1};
  std::vector<uint32_t> cell_start_;  // CSR: surfaces of cell c are cell_surfaces_[start..]
  std::vector<uint32_t> cell_surfaces_;
};

}  // namespace gibench::radiosity
