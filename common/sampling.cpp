#include "common/sampling.h"

#include <algorithm>
#include <cmath>

namespace gibench::sampling {

vec3 uniform_sphere(vec2 u) {
  // Archimedes' hat-box theorem: z uniform on [-1, 1] gives equal area per dz. sin²θ is
  // written as (1 - z)(1 + z) = 4u(1 - u), which keeps its relative precision near the poles
  // where 1 - z² would cancel.
  const float cos_theta = 1.0f - 2.0f * u.x;
  const float sin_theta = 2.0f * safe_sqrt(u.x * (1.0f - u.x));
  return detail::spherical_direction(sin_theta, cos_theta, kTwoPi * u.y);
}

float uniform_sphere_pdf() {
  return 1.0f / (4.0f * kPi);
}

}  // namespace gibench::sampling
