#include "common/sampling.h"

#include <cmath>

namespace gibench::sampling {

namespace {

// Smallest cosθ cosine_hemisphere returns. A concentric-disk point exactly on the rim (which
// u = 0 produces) would lie on the horizon with pdf 0; lifting it by 1e-4 keeps pdf > 0 for
// every returned direction. The lift moves only points with 1 - r² < 1e-8, which float u
// (24 bits) can reach only on the rim itself, so the distribution is unchanged, and the
// direction stays unit to float precision (r² + 1e-8 rounds to 1).
constexpr float kMinCosineHemisphereCos = 1e-4f;

// Unit direction from cosθ and the matching sinθ (both ≥ 0 for sinθ) and azimuth φ.
vec3 spherical_direction(float sin_theta, float cos_theta, float phi) {
  return vec3(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta);
}

// (cos a, sin a) for |a| ≤ π/4 by their Taylor polynomials to degree 10 and 9, evaluated by
// Horner's rule. The truncation errors, a¹²/12! ≤ 1.2e-10 and a¹¹/11! ≤ 1.8e-9, are far below
// float's 6e-8 rounding, so this matches std::cos / std::sin to about one ulp while skipping
// their general range reduction (the concentric map is on every diffuse bounce's path; the
// libm sincosf call was 3% of the path tracer's time).
vec2 cos_sin_quarter_turn(float a) {
  const float a2 = a * a;
  const float cos_a =
      1.0f + a2 * (-1.0f / 2.0f +
                   a2 * (1.0f / 24.0f + a2 * (-1.0f / 720.0f +
                                              a2 * (1.0f / 40320.0f + a2 * (-1.0f / 3628800.0f)))));
  const float sin_a =
      a * (1.0f + a2 * (-1.0f / 6.0f +
                        a2 * (1.0f / 120.0f + a2 * (-1.0f / 5040.0f + a2 * (1.0f / 362880.0f)))));
  return vec2(cos_a, sin_a);
}

}  // namespace

vec2 uniform_disk_concentric(vec2 u) {
  // Shirley & Chiu 1997: map [0,1)² to [-1,1)², then each of the four triangular wedges
  // between the square's diagonals to a sector of the disk, square radius to disk radius.
  const vec2 offset = 2.0f * u - vec2(1.0f);
  if (offset.x == 0.0f && offset.y == 0.0f) return vec2(0.0f);

  // Within a wedge the angle from the wedge's axis is a = (π/4)·(minor / major) ∈ [−π/4, π/4];
  // the wedges around ±y have θ = π/2 − a, whose cos and sin are sin a and cos a.
  if (std::fabs(offset.x) > std::fabs(offset.y)) {
    const vec2 cs = cos_sin_quarter_turn((kPi / 4.0f) * (offset.y / offset.x));
    return offset.x * cs;
  }
  const vec2 cs = cos_sin_quarter_turn((kPi / 4.0f) * (offset.x / offset.y));
  return offset.y * vec2(cs.y, cs.x);
}

vec3 cosine_hemisphere(vec2 u) {
  // Malley's method: a uniform disk point lifted onto the hemisphere has density cosθ/π,
  // because the disk is the hemisphere's orthographic projection (dA = cosθ dω).
  const vec2 disk = uniform_disk_concentric(u);
  const float cos_theta =
      std::fmax(safe_sqrt(1.0f - disk.x * disk.x - disk.y * disk.y), kMinCosineHemisphereCos);
  return vec3(disk.x, disk.y, cos_theta);
}

float cosine_hemisphere_pdf(float cos_theta) {
  return cos_theta * kInvPi;
}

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

vec3 uniform_triangle_barycentrics(vec2 u) {
  // Osada et al. 2002, eq. 1: P = (1 - √u₀)A + √u₀(1 - u₁)B + √u₀u₁C. The √ makes the
  // segments parallel to BC grow linearly in length with distance from A, as area requires.
  // b1 + b2 = √u₀ is split so that each weight stays ≥ 0 under rounding.
  const float sqrt_u0 = std::sqrt(u.x);
  const float b2 = sqrt_u0 * u.y;
  const float b1 = sqrt_u0 - b2;
  return vec3(1.0f - sqrt_u0, b1, b2);
}

}  // namespace gibench::sampling
