#include "common/sampling.h"

#include <algorithm>
#include <cmath>

namespace gibench::sampling {

namespace {

// Unit direction from cosθ and the matching sinθ (both ≥ 0 for sinθ) and azimuth φ.
vec3 spherical_direction(float sin_theta, float cos_theta, float phi) {
  return vec3(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta);
}

}  // namespace

vec3 uniform_sphere(vec2 u) {
  // Archimedes' hat-box theorem: z uniform on [-1, 1] gives equal area per dz. sin²θ is
  // written as (1 - z)(1 + z) = 4u(1 - u), which keeps its relative precision near the poles
  // where 1 - z² would cancel.
  const float cos_theta = 1.0f - 2.0f * u.x;
  const float sin_theta = 2.0f * safe_sqrt(u.x * (1.0f - u.x));
  return spherical_direction(sin_theta, cos_theta, kTwoPi * u.y);
}

float uniform_sphere_pdf() {
  return 1.0f / (4.0f * kPi);
}

vec3 uniform_cone(vec2 u, float cos_theta_max) {
  // The cap's area is 2π(1 - cos_theta_max) and area is linear in cosθ (hat-box theorem), so
  // 1 - cosθ is uniform on [0, 1 - cos_theta_max]. Working with 1 - cosθ instead of cosθ
  // matters for small caps (distant sphere lights): 1 - cos_theta_max is exact in float
  // (Sterbenz) and sin²θ = (1 - cosθ)(1 + cosθ) then keeps full relative precision, whereas
  // 1 - cos²θ would round to a handful of values once cos_theta_max is within 1e-6 of 1.
  const float cap_height = 1.0f - std::fmin(std::fmax(cos_theta_max, -1.0f), 1.0f);
  const float one_minus_cos = u.x * cap_height;
  const float cos_theta = 1.0f - one_minus_cos;
  const float sin_theta = safe_sqrt(one_minus_cos * (2.0f - one_minus_cos));
  return spherical_direction(sin_theta, cos_theta, kTwoPi * u.y);
}

float uniform_cone_pdf(float cos_theta_max) {
  // A cap with cos_theta_max = 1 has zero solid angle: the distribution is a delta along +z
  // and its density is infinite (never NaN).
  const float cap_height = 1.0f - std::fmin(std::fmax(cos_theta_max, -1.0f), 1.0f);
  return cap_height > 0.0f ? 1.0f / (kTwoPi * cap_height) : kInfinity;
}
}  // namespace gibench::sampling
