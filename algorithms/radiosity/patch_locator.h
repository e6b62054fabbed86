// Which patch a ray hit. A ray hit names its primitive (SurfaceHit::primitive), which gives
// the surface directly; a bare point is looked up in a uniform grid over the radiosity
// surfaces (the nearest surface among those whose bounds cover the point's cell). Then the
// element tree is descended to the leaf that contains the point. The side hit is the one
// facing the incoming ray.
#pragma once

#include <vector>

#include "algorithms/radiosity/patch_hierarchy.h"
#include "common/accel.h"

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

  // `incoming`: direction of the ray that arrived at the hit.
  PatchHit locate(const SurfaceHit& hit, const vec3& incoming) const;
  // The same for a point on a surface without a hit record (the grid search).
  PatchHit locate(const vec3& position, const vec3& incoming) const;

  size_t bytes() const;

 private:
  PatchHit descend(uint32_t surface, const vec3& position, const vec3& incoming,
                   const vec3& barycentrics) const;

  const PatchHierarchy& hierarchy_;
  vec3 grid_min_{0.0f}, cell_size_{1.0f};
  glm::ivec3 resolution_{1};
  std::vector<uint32_t> cell_start_;  // CSR: surfaces of cell c are cell_surfaces_[start..]
  std::vector<uint32_t> cell_surfaces_;
};

}  // namespace gibench::radiosity
