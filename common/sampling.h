// Warps from the unit square to the domains light transport integrates over, each with its
// density. Directions are in a local frame with z as the normal (see Frame in frame.h).
// Every routine accepts u in [0, 1)² including the edges u = 0 and u = 1 - 2^-24, and
// never returns NaN. Checked by χ² tests in tests/test_sampling.cpp.
//
// The warps on the path tracer's hot path are templates over the number type, written once
// for one lane (float, vec3) and four or eight (simd.h's F4, V3, F8, V8) with lane_math.h's
// vocabulary, so the lane kernel (algorithms/path/diffuse_vertices_lanes.cpp) runs these
// very bodies.
#pragma once

#include <algorithm>
#include <cmath>

#include "common/frame.h"
#include "common/lane_math.h"
#include "common/math.h"

namespace gibench {

// A sampled direction with its density and whether it is a sample at all (the mask `valid`:
// where the scalar code would return "no sample"), for one lane or four (lane_math.h):
// what a BSDF's or a light's direction sampling returns.
template <class F>
struct DirectionSample {
  lane::Vec3Of<F> wi;
  F pdf;
  lane::MaskOf<F> valid;
};

}  // namespace gibench

namespace gibench::sampling {

// Shirley & Chiu's concentric map, "A Low Distortion Map Between Disk and Square" (1997):
// uniform on the unit disk, area density 1/π.
inline vec2 uniform_disk_concentric(vec2 u);

// Malley's method: project the concentric disk sample up to the hemisphere, density
// cosθ/π in solid angle (pbrt-v4 §A.5.3). cosθ ≥ 1e-4, so the pdf of a returned direction is
// never 0 (u = 0 would otherwise land exactly on the horizon).
template <class F>
lane::Vec3Of<F> cosine_hemisphere(F ux, F uy);
inline vec3 cosine_hemisphere(vec2 u);
template <class F>
F cosine_hemisphere_pdf(F cos_theta);

// Uniform over the unit sphere, density 1/(4π).
vec3 uniform_sphere(vec2 u);
float uniform_sphere_pdf();

// Uniform over the spherical cap {cosθ ≥ cos_theta_max} around +z, density
// 1/(2π(1 - cos_theta_max)). Used for sampling the solid angle of a sphere light. Accurate
// for caps down to cos_theta_max = 1 - 2^-24; at cos_theta_max = 1 the cap is a delta along
// +z and the pdf is +infinity.
template <class F>
lane::Vec3Of<F> uniform_cone(F u0, F u1, F cos_theta_max);
inline vec3 uniform_cone(vec2 u, float cos_theta_max);
template <class F>
F uniform_cone_pdf(F cos_theta_max);

// Uniform over a triangle's area, as barycentric weights (b0, b1, b2) summing to 1.
// Uses the square-root parameterisation (Osada et al. 2002, "Shape distributions", eq. 1).
template <class F>
lane::Vec3Of<F> uniform_triangle_barycentrics(F u0, F u1);
inline vec3 uniform_triangle_barycentrics(vec2 u);

// Veach's power heuristic with β = 2 (Veach & Guibas 1995, "Optimally Combining Sampling
// Techniques for Monte Carlo Rendering", eq. 8) for one sample from each of two strategies:
// the weight of the strategy with density pdf_this. Zero when both densities are zero.
template <class F>
inline F power_heuristic(F pdf_this, F pdf_other) {
  using namespace lane;
  const F a = pdf_this * pdf_this, b = pdf_other * pdf_other;
  return select(a + b > splat<F>(0.0f), a / (a + b), splat<F>(0.0f));
}

// A light sample's estimate f·L·cosθ·w/p_light with the power heuristic's weight
// w = p_light² / (p_light² + p_bsdf²) (eq. 8 above) folded in: the factor
// cosθ·p_light / (p_light² + p_bsdf²), one division instead of two.
template <class F>
inline F light_sample_mis_factor(F cos_theta, F pdf_light, F pdf_bsdf) {
  return cos_theta * pdf_light / (pdf_light * pdf_light + pdf_bsdf * pdf_bsdf);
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
template <class F>
struct CosSin {
  F cos, sin;
};
template <class F>
inline CosSin<F> cos_sin_quarter_turn(F a) {
  using namespace lane;
  const F a2 = a * a;
  const F cos_a =
      splat<F>(1.0f) +
      a2 * (splat<F>(-1.0f / 2.0f) +
            a2 * (splat<F>(1.0f / 24.0f) +
                  a2 * (splat<F>(-1.0f / 720.0f) +
                        a2 * (splat<F>(1.0f / 40320.0f) + a2 * splat<F>(-1.0f / 3628800.0f)))));
  const F sin_a =
      a * (splat<F>(1.0f) +
           a2 * (splat<F>(-1.0f / 6.0f) +
                 a2 * (splat<F>(1.0f / 120.0f) +
                       a2 * (splat<F>(-1.0f / 5040.0f) + a2 * splat<F>(1.0f / 362880.0f)))));
  return {cos_a, sin_a};
}

// Shirley & Chiu 1997: map [0,1)² to [-1,1)², then each of the four triangular wedges
// between the square's diagonals to a sector of the disk, square radius to disk radius.
// Returns the disk point and its radius r (the offset's major component, up to sign).
template <class F>
struct ConcentricPoint {
  F x, y, radius;
};
template <class F>
inline ConcentricPoint<F> concentric_point(F ux, F uy) {
  using namespace lane;
  const F zero = splat<F>(0.0f);
  const F ox = splat<F>(2.0f) * ux - splat<F>(1.0f), oy = splat<F>(2.0f) * uy - splat<F>(1.0f);
  const auto centre = ox == zero && oy == zero;
  // Within a wedge the angle from the wedge's axis is a = (π/4)·(minor / major) ∈ [−π/4, π/4];
  // the wedges around ±y have θ = π/2 − a, whose cos and sin are sin a and cos a. At the
  // centre the division is 0/0, and the select below drops it.
  const auto x_major = abs(ox) > abs(oy);
  const F major = select(x_major, ox, oy), minor = select(x_major, oy, ox);
  const CosSin<F> cs = cos_sin_quarter_turn(splat<F>(kPi / 4.0f) * (minor / major));
  const F x = select(centre, zero, major * select(x_major, cs.cos, cs.sin));
  const F y = select(centre, zero, major * select(x_major, cs.sin, cs.cos));
  return {x, y, select(centre, zero, major)};
}

// Unit direction from sinθ ≥ 0, cosθ and the azimuth φ.
template <class F>
inline lane::Vec3Of<F> spherical_direction(F sin_theta, F cos_theta, F phi) {
  using namespace lane;
  return {sin_theta * cos(phi), sin_theta * sin(phi), cos_theta};
}

}  // namespace detail

inline vec2 uniform_disk_concentric(vec2 u) {
  const detail::ConcentricPoint<float> disk = detail::concentric_point(u.x, u.y);
  return vec2(disk.x, disk.y);
}

template <class F>
inline lane::Vec3Of<F> cosine_hemisphere(F ux, F uy) {
  using namespace lane;
  // Malley's method: a uniform disk point lifted onto the hemisphere has density cosθ/π,
  // because the disk is the hemisphere's orthographic projection (dA = cosθ dω).
  // cosθ = √(1 − r²) from the wedge's radius r rather than from the point's coordinates:
  // the same value to float precision (cos² + sin² = 1 within 1e-7 for the polynomials
  // above), and the square root no longer waits for the polynomials.
  const detail::ConcentricPoint<F> disk = detail::concentric_point(ux, uy);
  const F cos_theta = max(safe_sqrt(splat<F>(1.0f) - disk.radius * disk.radius),
                          splat<F>(detail::kMinCosineHemisphereCos));
  return {disk.x, disk.y, cos_theta};
}
inline vec3 cosine_hemisphere(vec2 u) {
  return cosine_hemisphere(u.x, u.y);
}

template <class F>
inline F cosine_hemisphere_pdf(F cos_theta) {
  return cos_theta * lane::splat<F>(kInvPi);
}

template <class F>
inline lane::Vec3Of<F> uniform_triangle_barycentrics(F u0, F u1) {
  using namespace lane;
  // Osada et al. 2002, eq. 1: P = (1 - √u₀)A + √u₀(1 - u₁)B + √u₀u₁C. The √ makes the
  // segments parallel to BC grow linearly in length with distance from A, as area requires.
  // b1 + b2 = √u₀ is split so that each weight stays ≥ 0 under rounding.
  const F sqrt_u0 = sqrt(u0);
  const F b2 = sqrt_u0 * u1;
  const F b1 = sqrt_u0 - b2;
  return {splat<F>(1.0f) - sqrt_u0, b1, b2};
}
inline vec3 uniform_triangle_barycentrics(vec2 u) {
  return uniform_triangle_barycentrics(u.x, u.y);
}

template <class F>
inline lane::Vec3Of<F> uniform_cone(F u0, F u1, F cos_theta_max) {
  using namespace lane;
  // The cap's area is 2π(1 - cos_theta_max) and area is linear in cosθ (hat-box theorem), so
  // 1 - cosθ is uniform on [0, 1 - cos_theta_max]. Working with 1 - cosθ instead of cosθ
  // matters for small caps (distant sphere lights): 1 - cos_theta_max is exact in float
  // (Sterbenz) and sin²θ = (1 - cosθ)(1 + cosθ) then keeps full relative precision, whereas
  // 1 - cos²θ would round to a handful of values once cos_theta_max is within 1e-6 of 1.
  const F cap_height = splat<F>(1.0f) - fmin(fmax(cos_theta_max, splat<F>(-1.0f)), splat<F>(1.0f));
  const F one_minus_cos = u0 * cap_height;
  const F cos_theta = splat<F>(1.0f) - one_minus_cos;
  const F sin_theta = safe_sqrt(one_minus_cos * (splat<F>(2.0f) - one_minus_cos));
  return detail::spherical_direction(sin_theta, cos_theta, splat<F>(kTwoPi) * u1);
}
inline vec3 uniform_cone(vec2 u, float cos_theta_max) {
  return uniform_cone(u.x, u.y, cos_theta_max);
}

template <class F>
inline F uniform_cone_pdf(F cos_theta_max) {
  using namespace lane;
  // A cap with cos_theta_max = 1 has zero solid angle: the distribution is a delta along +z
  // and its density is infinite (never NaN).
  const F cap_height = splat<F>(1.0f) - fmin(fmax(cos_theta_max, splat<F>(-1.0f)), splat<F>(1.0f));
  return select(cap_height > splat<F>(0.0f), splat<F>(1.0f) / (splat<F>(kTwoPi) * cap_height),
                splat<F>(kInfinity));
}

}  // namespace gibench::sampling
