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

#include "common/lane_math.h"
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
// (pbrt-v4 §6.8.4). One lane or four (lane_math.h).
template <class F, class V>
inline V barycentric_point_error(F b0, F b1, F b2, const V& p0, const V& p1, const V& p2) {
  using namespace lane;
  return splat<F>(gamma_bound(7)) * (abs(b0 * p0) + abs(b1 * p1) + abs(b2 * p2));
}
inline vec3 barycentric_point_error(const vec3& b, const vec3& p0, const vec3& p1, const vec3& p2) {
  return barycentric_point_error(b.x, b.y, b.z, p0, p1, p2);
}

// Error bound of a point re-projected onto a sphere, c + r·(p − c)/|p − c|: γ5 |p|.
template <class V>
inline V sphere_point_error(const V& p) {
  using namespace lane;
  return splat<decltype(p.x)>(gamma_bound(5)) * abs(p);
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
//
// One body for one lane (vec3) and four or eight (simd.h's Lanes3), lane_math.h.
template <class V>
inline V offset_ray_origin(const V& p, const V& error, const V& n, const V& towards) {
  using namespace lane;
  using F = decltype(p.x);
  const F bound = max_component(error);
  const F d = dot(abs(n), V{bound, bound, bound});
  const V along = d * n;
  const V offset = select(dot(towards, n) < splat<F>(0.0f), -along, along);
  const V origin = p + offset;
  return V{next_float_towards(origin.x, offset.x), next_float_towards(origin.y, offset.y),
           next_float_towards(origin.z, offset.z)};
}

// Shadow rays stop this fraction short of their target: Embree does not guarantee hits
// exactly at tfar, and the target point itself lies on (or is offset from) a surface.
inline constexpr float kShadowRayShortening = 1e-4f;

// The segment from `origin` towards `target`, stopping just short of it: its unit direction
// and length t_max. One lane or four (lane_math.h).
template <class V>
struct Segment {
  V direction;
  decltype(V::x) t_max;
};
template <class V>
inline Segment<V> segment_between(const V& origin, const V& target) {
  using namespace lane;
  using F = decltype(origin.x);
  const V d = target - origin;
  const F distance = sqrt(dot(d, d));  // glm::length
  return {d * (splat<F>(1.0f) / distance), distance * splat<F>(1.0f - kShadowRayShortening)};
}

inline void ray_between(const vec3& origin, const vec3& target, Ray& out) {
  const Segment<vec3> segment = segment_between(origin, target);
  out.origin = origin;
  out.direction = segment.direction;
  out.t_min = 0.0f;
  out.t_max = segment.t_max;
}

inline Ray ray_between(const vec3& origin, const vec3& target) {
  Ray ray;
  ray_between(origin, target, ray);
  return ray;
}

}  // namespace gibench
