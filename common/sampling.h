// Warps from the unit square to the domains light transport integrates over, each with its
// density. Directions are in a local frame with z as the normal (see Frame in math.h).
// Every routine accepts u in [0, 1)² including the edges u = 0 and u = 1 - 2^-24, and
// never returns NaN. Checked by χ² tests in tests/test_sampling.cpp.
#pragma once

#include <algorithm>
#include <cmath>

#include "common/math.h"

namespace gibench::sampling {

// Shirley & Chiu's concentric map, "A Low Distortion Map Between Disk and Square" (1997):
// uniform on the unit disk, area density 1/π.
vec2 uniform_disk_concentric(vec2 u);

// Malley's method: project the concentric disk sample up to the hemisphere, density
// cosθ/π in solid angle (pbrt-v4 §A.5.3). cosθ ≥ 1e-4, so the pdf of a returned direction is
// never 0 (u = 0 would otherwise land exactly on the horizon).
vec3 cosine_hemisphere(vec2 u);
float cosine_hemisphere_pdf(float cos_theta);

// Uniform over the unit sphere, density 1/(4π).
vec3 uniform_sphere(vec2 u);
float uniform_sphere_pdf();

// Uniform over the spherical cap {cosθ ≥ cos_theta_max} around +z, density
// 1/(2π(1 - cos_theta_max)). Used for sampling the solid angle of a sphere light. Accurate
// for caps down to cos_theta_max = 1 - 2^-24; at cos_theta_max = 1 the cap is a delta along
// +z and the pdf is +infinity.
vec3 uniform_cone(vec2 u, float cos_theta_max);
float uniform_cone_pdf(float cos_theta_max);

// Uniform over a triangle's area, as barycentric weights (b0, b1, b2) summing to 1.
// Uses the square-root parameterisation (Osada et al. 2002, "Shape distributions", eq. 1).
vec3 uniform_triangle_barycentrics(vec2 u);

// Veach's power heuristic with β = 2 (Veach & Guibas 1995, "Optimally Combining Sampling
// Techniques for Monte Carlo Rendering", eq. 8) for one sample from each of two strategies:
// the weight of the strategy with density pdf_this. Zero when both densities are zero.
inline float power_heuristic(float pdf_this, float pdf_other) {
  const float a = pdf_this * pdf_this, b = pdf_other * pdf_other;
  return a + b > 0.0f ? a / (a + b) : 0.0f;
}

// ---- Inline definitions of the routines every diffuse bounce and light sample calls.

namespace detail {

// Smallest cosθ cosine_hemisphere returns. A concentric-disk point exactly on the rim (which
// u = 0 produces) would lie on the horizon with pdf 0; lifting it by 1e-4 keeps pdf > 0 for
// every returned direction. The lift moves only points with 1 - r² < 1e-8, which float u
// (24 bits) can reach only on the rim itself, so the distribution is unchanged, and the
// direction stays unit to float precision (r² + 1e-8 rounds to 1).
inline constexpr float kMinCosineHemisphereCos = 1e-4f;

// (cos a, sin a) for |a| ≤ π/4 by their Taylor polynomials to degree 10 and 9, evaluated by
// Horner's rule. The truncation errors, a¹²/12! ≤ 1.2e-10 and a¹¹/11! ≤ 1.8e-9, are far below
// float's 6e-8 rounding, so this matches std::cos / std::sin to about one ulp while skipping
// their general range reduction (the concentric map is on every diffuse bounce's path; the
// libm sincosf call was 3% of the path tracer's time).
inline vec2 cos_sin_quarter_turn(float a) {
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

// Shirley & Chiu 1997: map [0,1)² to [-1,1)², then each of the four triangular wedges
// between the square's diagonals to a sector of the disk, square radius to disk radius.
// Returns the disk point and its radius r (the offset's major component, up to sign).
struct ConcentricPoint {
  vec2 point;
  float radius;
};
inline ConcentricPoint concentric_point(vec2 u) {
  const vec2 offset = 2.0f * u - vec2(1.0f);
  if (offset.x == 0.0f && offset.y == 0.0f) return {vec2(0.0f), 0.0f};

  // Within a wedge the angle from the wedge's axis is a = (π/4)·(minor / major) ∈ [−π/4, π/4];
  // the wedges around ±y have θ = π/2 − a, whose cos and sin are sin a and cos a.
  if (std::fabs(offset.x) > std::fabs(offset.y)) {
    const vec2 cs = cos_sin_quarter_turn((kPi / 4.0f) * (offset.y / offset.x));
    return {offset.x * cs, offset.x};
  }
  const vec2 cs = cos_sin_quarter_turn((kPi / 4.0f) * (offset.x / offset.y));
  return {offset.y * vec2(cs.y, cs.x), offset.y};
}

}  // namespace detail

inline vec2 uniform_disk_concentric(vec2 u) {
  return detail::concentric_point(u).point;
}

inline vec3 cosine_hemisphere(vec2 u) {
  // Malley's method: a uniform disk point lifted onto the hemisphere has density cosθ/π,
  // because the disk is the hemisphere's orthographic projection (dA = cosθ dω).
  // cosθ = √(1 − r²) from the wedge's radius r rather than from the point's coordinates:
  // the same value to float precision (cos² + sin² = 1 within 1e-7 for the polynomials
  // above), and the square root no longer waits for the polynomials.
  const detail::ConcentricPoint disk = detail::concentric_point(u);
  const float cos_theta =
      std::max(safe_sqrt(1.0f - disk.radius * disk.radius), detail::kMinCosineHemisphereCos);
  return vec3(disk.point.x, disk.point.y, cos_theta);
}

inline float cosine_hemisphere_pdf(float cos_theta) {
  return cos_theta * kInvPi;
}

inline vec3 uniform_triangle_barycentrics(vec2 u) {
  // Osada et al. 2002, eq. 1: P = (1 - √u₀)A + √u₀(1 - u₁)B + √u₀u₁C. The √ makes the
  // segments parallel to BC grow linearly in length with distance from A, as area requires.
  // b1 + b2 = √u₀ is split so that each weight stays ≥ 0 under rounding.
  const float sqrt_u0 = std::sqrt(u.x);
  const float b2 = sqrt_u0 * u.y;
  const float b1 = sqrt_u0 - b2;
  return vec3(1.0f - sqrt_u0, b1, b2);
}

}  // namespace gibench::sampling
