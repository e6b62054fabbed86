#include "common/render_frame.h"

#include <algorithm>
#include <cmath>

namespace gibench {

double WorldBounds::largest_side() const {
  if (empty()) return 0.0;
  const dvec3 side = upper - lower;
  return std::max({side.x, side.y, side.z});
}

dvec3 choose_render_origin(const dvec3& camera, const WorldBounds& scene) {
  const double camera_distance =
      std::max({std::fabs(camera.x), std::fabs(camera.y), std::fabs(camera.z)});
  return camera_distance > kCameraFarFactor * scene.largest_side() ? camera : dvec3(0.0);
}

}  // namespace gibench
