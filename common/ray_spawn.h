// Robust secondary-ray origins: move a hit point off its surface by just more than the
// floating-point error of the point itself, so that the new ray neither re-hits the surface
// it leaves nor starts on the wrong side — at any scene scale and any distance from the
// origin.
//
// This is pbrt-v4's method (Pharr, Jakob & Humphreys, "Physically Based Rendering", 4th ed.,
// §6.8.6): every computed hit point carries a conservative per-component error bound δ; the
// origin moves along the geometric normal n by d = |n|·δ (the bound's extent along n), and
// each component is then rounded one more float away from the surface. A fixed epsilon or
// a fixed number of ULPs is too large for small scenes near the origin (it skips thin
// features and biases short connections) and too small far from it.
#pragma once

#include <cmath>

#include "common/math.h"
#include "common/ray.h"

namespace gibench {

// γ_n = nε / (1 − nε), the bound on the relative error of n floating-point operations
// (Higham 2002, §3.1), with ε = 2^-24 the unit roundoff of float.
constexpr float gamma_bound(int n) {
  constexpr float kUnitRoundoff = 0x1p-24f;
  return (static_cast<float>(n) * kUnitRoundoff) / (1.0f - static_cast<float>(n) * kUnitRoundoff);
}

// Error bound of p = b0·p0 + b1·p1 + b2·p2 (barycentric interpolation): γ7 Σ|b_i p_i|
// (pbrt-v4 §6.8.4).
inline vec3 barycentric_point_error(const vec3& b, const vec3& p0, const vec3& p1, const vec3& p2) {
  return gamma_bound(7) * (glm::abs(b.x * p0) + glm::abs(b.y * p1) + glm::abs(b.z * p2));
}

// Error bound of a point re-projected onto a sphere, c + r·(p − c)/|p − c|: γ5 |p|.
inline vec3 sphere_point_error(const vec3& p) {
  return gamma_bound(5) * glm::abs(p);
}

// Error bound after an affine transform p' = M p + t of a point p with error `error`
// (pbrt-v4 §6.8.5): (1 + γ3) |M| δ + γ3 (|M| |p| + |t|).
inline vec3 transformed_point_error(const mat4& m, const vec3& p, const vec3& error) {
  const mat3 abs_linear(glm::abs(vec3(m[0])), glm::abs(vec3(m[1])), glm::abs(vec3(m[2])));
  const vec3 abs_translation = glm::abs(vec3(m[3]));
  return (1.0f + gamma_bound(3)) * (abs_linear * error) +
         gamma_bound(3) * (abs_linear * glm::abs(p) + abs_translation);
}

// p: the computed point; error: its bound; n: unit geometric normal; towards: the direction
// the new ray leaves in (only its side of the surface matters).
//
// Unlike pbrt, gibench does not intersect rays itself: Embree's ray-triangle test rounds
// relative to the magnitudes of the whole computation, so a plane at y = 0 whose hit point
// has an exact y (and a zero y-error) can still be re-hit at t ≈ 0. The bound is therefore
// made isotropic, its largest component applied along every axis.
inline vec3 offset_ray_origin(const vec3& p, const vec3& error, const vec3& n,
                              const vec3& towards) {
  const float d = glm::dot(glm::abs(n), vec3(max_component(error)));
  vec3 offset = d * n;
  if (glm::dot(towards, n) < 0.0f) offset = -offset;
  vec3 origin = p + offset;
  // Selects rather than branches: the signs of the offset's components change from hit to
  // hit (which wall, which side), so jumps on them would be mispredicted.
  for (int i = 0; i < 3; ++i) {
    const float up = next_float_up(origin[i]), down = next_float_down(origin[i]);
    origin[i] = offset[i] > 0.0f ? up : (offset[i] < 0.0f ? down : origin[i]);
  }
  return origin;
}

// Shadow rays stop this fraction short of their target: Embree does not guarantee hits
// exactly at tfar, and the target point itself lies on (or is offset from) a surface.
inline constexpr float kShadowRayShortening = 1e-4f;

// The segment from `origin` towards `target`, stopping just short of it.
inline void ray_between(const vec3& origin, const vec3& target, Ray& out) {
  out.origin = origin;
  const vec3 d = target - origin;
  const float distance = glm::length(d);
  out.direction = d * (1.0f / distance);
  out.t_min = 0.0f;
  out.t_max = distance * (1.0f - kShadowRayShortening);
}

inline Ray ray_between(const vec3& origin, const vec3& target) {
  Ray ray;
  ray_between(origin, target, ray);
  return ray;
}

}  // namespace gibench
